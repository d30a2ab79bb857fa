#!/usr/bin/env bash
# CLI contract of grasp-sim: the simulation block per grasp, the same output for 1 and 2
# threads, exit code 2 with a one-line message naming the field for bad input, no output file then.
# Usage: grasp_sim_cli_test.sh GRASP_PLAN GRASP_SIM SHARED_MESHES
set -u
# shellcheck source=tests/apps/cli_harness.sh
source "$(dirname "$0")/cli_harness.sh"
plan_bin=$1
bin=$2
meshes=$3

"$plan_bin" "$meshes/ycb_025_mug.obj" --top 3 -q -o "$tmp/plan.json" >/dev/null 2>&1 || fail "grasp-plan"
fast=(--top 2 --random-trials 1 --hold-time 0.5)
[ "$(run "$tmp/plan.json" "${fast[@]}" --threads 1 -o "$tmp/one.json")" = 0 ] && ok || { fail "1 thread: $(cat "$tmp/err")"; }
[ "$(run "$tmp/plan.json" "${fast[@]}" --threads 2 -o "$tmp/two.json")" = 0 ] && ok || { fail "2 threads: $(cat "$tmp/err")"; }
sims() { jq -c '[.grasps[] | .simulation | select(. != null) | del(.seconds)]' "$1"; }
[ "$(sims "$tmp/one.json")" = "$(sims "$tmp/two.json")" ] && ok || fail "1 and 2 threads differ"
[ "$(jq '[.grasps[] | select(.simulation != null)] | length' "$tmp/one.json")" = 2 ] && ok || fail "not 2 grasps simulated"
[ "$(jq '[.grasps[0].simulation | .trials, (.per_perturbation | length)] | @csv' -r "$tmp/one.json")" = "7,7" ] && ok ||
  fail "trials: $(jq -c '.grasps[0].simulation' "$tmp/one.json")"
[ "$(jq -r '.grasps[0].simulation.engine' "$tmp/one.json")" = "bullet-3.24-double" ] && ok || fail "engine"
[ "$(jq '.grasps[0].simulation.friction' "$tmp/one.json")" = null ] && ok || fail "frictionless list not frictionless"
grep -qE '^grasps +1 ' "$tmp/out" && ok || fail "no table line: $(cat "$tmp/out")"
# The defaults as used: a tip a tenth of the object's mass (at most 20 g), a step that resolves its servo.
jq -e '.grasps[0].simulation | (.tip_mass > 0 and .tip_mass <= 0.02 and .timestep > 0 and .timestep <= 0.001)' \
  "$tmp/one.json" >/dev/null && ok || fail "tip_mass/timestep: $(jq -c '.grasps[0].simulation' "$tmp/one.json")"
grep -qiE 'nan|inf' "$tmp/one.json" && fail "nan or inf in the output" || ok
# --lists: one list only (here the frictional one of a plan with friction; the other keeps no simulation).
"$plan_bin" "$meshes/ycb_025_mug.obj" --top 1 --friction 0.5 -q -o "$tmp/fplan.json" >/dev/null 2>&1 || fail "grasp-plan --friction"
[ "$(run "$tmp/fplan.json" "${fast[@]}" --lists frictional_grasps --tip-mass 0.004 --timestep 0.0005 -o "$tmp/f.json")" = 0 ] &&
  ok || fail "--lists: $(cat "$tmp/err")"
jq -e '(.grasps | map(select(.simulation != null)) | length) == 0 and .frictional_grasps[0].simulation.friction == 0.5
       and .frictional_grasps[0].simulation.tip_mass == 0.004 and .frictional_grasps[0].simulation.timestep == 0.0005' \
  "$tmp/f.json" >/dev/null && ok || fail "--lists frictional_grasps: $(jq -c '[.grasps[0].simulation, .frictional_grasps[0].simulation]' "$tmp/f.json")"

# --placement-sigma: reported as used; 0 by default.
jq -e '.grasps[0].simulation.placement_sigma == 0' "$tmp/one.json" >/dev/null && ok || fail "placement_sigma default"
[ "$(run "$tmp/plan.json" --top 1 --random-trials 0 --hold-time 0.5 --placement-sigma 0.003 -o "$tmp/p.json")" = 0 ] &&
  jq -e '.grasps[0].simulation.placement_sigma == 0.003' "$tmp/p.json" >/dev/null && ok ||
  fail "--placement-sigma: $(cat "$tmp/err")"

bad() {  # bad NAME PATTERN ARGS...: exit 2, one line on stderr matching PATTERN, no output file
  local name=$1 pattern=$2
  shift 2
  rm -f "$tmp/bad_out.json"
  local code
  code=$(run "$@" -o "$tmp/bad_out.json")
  if [ "$code" = 2 ] && grep -qE -- "$pattern" "$tmp/err" && [ "$(wc -l <"$tmp/err")" -eq 1 ] && [ ! -e "$tmp/bad_out.json" ]; then
    ok
  else
    fail "$name: exit $code, stderr: $(cat "$tmp/err")"
  fi
}
bad "missing plan" "nothing.json" "$tmp/nothing.json"
printf '{"grasps": [' >"$tmp/truncated.json"
bad "truncated plan" "truncated.json" "$tmp/truncated.json"
jq 'del(.mesh.file)' "$tmp/plan.json" >"$tmp/nofile.json"
bad "no mesh file" "mesh.file" "$tmp/nofile.json"
jq '.mesh.file = "'"$tmp"'/absent.obj"' "$tmp/plan.json" >"$tmp/absent.json"
bad "absent mesh" "absent.obj" "$tmp/absent.json"
jq '.grasps[1].contacts[0].force |= map(-.)' "$tmp/plan.json" >"$tmp/pull.json"
bad "pulling finger" "grasps\[1\]\.contacts" "$tmp/pull.json" --top 2
bad "negative mass" "--mass: -1: must be > 0 kg " "$tmp/plan.json" --mass -1
bad "zero hold time" "--hold-time: 0: must be > 0 s " "$tmp/plan.json" --hold-time 0
bad "mass not a number" "--mass: nan: not a finite number " "$tmp/plan.json" --mass nan
bad "unknown list" "lists" "$tmp/plan.json" --lists some
bad "unresolved servo" "timestep" "$tmp/plan.json" --timestep 0.05
# The bound in words, not CLI11's range of two 300-digit numbers.
bad "negative placement error" "--placement-sigma: -0.001: must be >= 0 m " "$tmp/plan.json" --placement-sigma -0.001
[ "$(run --help)" = 0 ] && ok || fail "help"
finish
