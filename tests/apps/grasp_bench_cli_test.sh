#!/usr/bin/env bash
# CLI contract of grasp-bench: one row per mesh (a failing mesh too), CSV and JSON that agree
# with each other and with grasp-plan, determinism, resume after a kill, shards that merge
# into the whole, interrupts, timeouts, and refusals.
# Usage: grasp_bench_cli_test.sh GRASP_BENCH GRASP_PLAN SOURCE_DIR SHARED_MESHES
set -u
# shellcheck source=tests/apps/cli_harness.sh
source "$(dirname "$0")/cli_harness.sh"
bench=$1
plan=$2
src=$3
shared=$4
bin=$bench

# A small dataset: five meshes (one in a subdirectory), an unreadable one, and files that
# are not meshes.
data=$tmp/data
mkdir -p "$data/sub"
cp "$src/meshes/ycb_006_mustard_bottle.obj" "$data/"
for m in ycb_058_golf_ball ycb_014_lemon ycb_077_rubiks_cube; do cp "$shared/$m.obj" "$data/"; done
cp "$shared/ycb_005_tomato_soup_can.obj" "$data/sub/"
printf 'v 0 0 0\nv 1 0\nf 1 2 3\n' >"$data/broken.obj"
echo "not a mesh" >"$data/README.txt"
opts=(--candidates 400 --top 3 --seed 7 --threads 1 -q)

# The whole run: a row per mesh, the broken one an error row, in path order.
if [ "$(run "$data" "${opts[@]}" --out "$tmp/all.csv" --json "$tmp/all.json")" -eq 0 ] \
   && [ "$(wc -l <"$tmp/all.csv")" -eq 7 ] \
   && jq -e '.complete and (.rows | length) == 6 and ([.rows[].index] == [0,1,2,3,4,5])
             and ([.rows[].file] == ["broken.obj","sub/ycb_005_tomato_soup_can.obj","ycb_006_mustard_bottle.obj",
                                     "ycb_014_lemon.obj","ycb_058_golf_ball.obj","ycb_077_rubiks_cube.obj"])
             and (.rows[0].status == "load_error") and (.rows[0].message | test("broken.obj"))
             and ([.rows[1:][] | .equilibrium_kept == 400 and .peak_rss_mib > 1
                   and .total_seconds > 0 and .grasps == 3] | all)
             and ([.rows[1:][] | .status] == ["success","success","no_stable_grasp","no_stable_grasp","success"])
             and .summary.meshes == 6 and .summary.status.load_error == 1
             and (.summary.failed | length) == 1' "$tmp/all.json" >/dev/null; then
  ok
else
  fail "whole run: $(cat "$tmp/err")"
fi

# The CSV holds exactly the JSON's values: merged (parsed) back, it gives the same rows.
if [ "$(run merge "$tmp/all.csv" --out "$tmp/again.csv" --json "$tmp/again.json")" -eq 0 ] \
   && [ "$(jq -c .rows "$tmp/again.json")" = "$(jq -c .rows "$tmp/all.json")" ] \
   && cmp -s "$tmp/all.csv" "$tmp/again.csv"; then
  ok
else
  fail "CSV against JSON: $(cat "$tmp/err")"
fi

# The numbers agree with grasp-plan on the same mesh with the same options.
bin=$plan
if [ "$(run "$data/ycb_006_mustard_bottle.obj" --candidates 400 --top 3 --seed 7 --threads 1 -q -o "$tmp/plan.json")" -eq 0 ] \
   && jq -e --slurpfile p "$tmp/plan.json" '.rows[2] as $r | $p[0] as $q
        | $r.triangles == $q.mesh.triangles and $r.watertight == $q.mesh.watertight
          and $r.candidates_generated == $q.stats.proposals and $r.equilibrium_kept == $q.stats.candidates_ranked
          and $r.stable_with_or_without_friction == $q.stats.candidates_stable
          and $r.sites_usable == $q.stats.sites_usable
          and $r.rejected_no_equilibrium_within_tilt == $q.stats.candidates_rejected.no_equilibrium_within_tilt
          and $r.best_ranking_value == $q.grasps[0].ranking_value and $r.grasps == ($q.grasps | length)' \
        "$tmp/all.json" >/dev/null; then
  ok
else
  fail "agreement with grasp-plan: $(cat "$tmp/err")"
fi
bin=$bench

# Deterministic: the same rows apart from timings, again and with two meshes at a time.
if [ "$(run "$data" "${opts[@]}" --out "$tmp/again2.csv" --json "$tmp/again2.json" --jobs 2)" -eq 0 ] \
   && [ "$(stable_rows "$tmp/again2.json")" = "$(stable_rows "$tmp/all.json")" ]; then
  ok
else
  fail "determinism: $(cat "$tmp/err")"
fi

# An existing results file is not overwritten without --resume or --overwrite.
cp "$tmp/all.csv" "$tmp/keep.csv"
if [ "$(run "$data" "${opts[@]}" --out "$tmp/keep.csv")" -eq 2 ] && grep -q "keep.csv: exists; pass --resume" "$tmp/err" \
   && cmp -s "$tmp/all.csv" "$tmp/keep.csv"; then
  ok
else
  fail "refuses to overwrite: $(cat "$tmp/err")"
fi

# Resume after a kill that cut the last row in half: nothing lost, nothing twice.
head -n 3 "$tmp/all.csv" >"$tmp/cut.csv"
sed -n 4p "$tmp/all.csv" | head -c 40 >>"$tmp/cut.csv"
if [ "$(run "$data" "${opts[@]}" --out "$tmp/cut.csv" --json "$tmp/cut.json" --resume)" -eq 0 ] \
   && [ "$(stable_rows "$tmp/cut.json")" = "$(stable_rows "$tmp/all.json")" ] \
   && [ "$(wc -l <"$tmp/cut.csv")" -eq 7 ] \
   && [ "$(head -n 3 "$tmp/cut.csv")" = "$(head -n 3 "$tmp/all.csv")" ]; then
  ok
else
  fail "resume after a torn row: $(cat "$tmp/err")"
fi

# A real kill -9 mid-run, then --resume: the file is valid at every moment and the result
# is the whole run.
"$bench" "$data" "${opts[@]}" --out "$tmp/killed.csv" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 200); do
  [ -f "$tmp/killed.csv" ] && [ "$(wc -l <"$tmp/killed.csv")" -ge 3 ] && break
  sleep 0.05
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
rows_at_kill=$(($(wc -l <"$tmp/killed.csv") - 1))
if [ "$(run merge "$tmp/killed.csv" --out "$tmp/killed-check.csv")" -eq 0 ] && [ "$rows_at_kill" -lt 6 ] \
   && [ "$(run "$data" "${opts[@]}" --out "$tmp/killed.csv" --json "$tmp/killed.json" --resume)" -eq 0 ] \
   && [ "$(stable_rows "$tmp/killed.json")" = "$(stable_rows "$tmp/all.json")" ]; then
  ok
else
  fail "resume after kill -9 ($rows_at_kill rows at the kill): $(cat "$tmp/err")"
fi

# SIGINT: exit 130, the finished rows kept, and --resume completes the run.
"$bench" "$data" "${opts[@]}" --out "$tmp/int.csv" >/dev/null 2>"$tmp/int.err" &
pid=$!
for _ in $(seq 200); do
  [ -f "$tmp/int.csv" ] && [ "$(wc -l <"$tmp/int.csv")" -ge 3 ] && break
  sleep 0.05
done
kill -INT "$pid"
wait "$pid"
code=$?
if [ "$code" -eq 130 ] && grep -q "with --resume to continue" "$tmp/int.err" \
   && [ "$(run merge "$tmp/int.csv" --out "$tmp/int-check.csv")" -eq 0 ] \
   && [ "$(run "$data" "${opts[@]}" --out "$tmp/int.csv" --json "$tmp/int.json" --resume)" -eq 0 ] \
   && [ "$(stable_rows "$tmp/int.json")" = "$(stable_rows "$tmp/all.json")" ]; then
  ok
else
  fail "SIGINT (exit $code): $(cat "$tmp/int.err" "$tmp/err")"
fi

# Shards merge into the whole; overlapping shards and other settings are refused.
run "$data" "${opts[@]}" --shard 1/2 --out "$tmp/s1.csv" >/dev/null
run "$data" "${opts[@]}" --shard 2/2 --out "$tmp/s2.csv" >/dev/null
if [ "$(wc -l <"$tmp/s1.csv")" -eq 4 ] && [ "$(wc -l <"$tmp/s2.csv")" -eq 4 ] \
   && [ "$(run merge "$tmp/s2.csv" "$tmp/s1.csv" --out "$tmp/merged.csv" --json "$tmp/merged.json")" -eq 0 ] \
   && [ "$(stable_rows "$tmp/merged.json")" = "$(stable_rows "$tmp/all.json")" ] \
   && jq -e '.complete' "$tmp/merged.json" >/dev/null; then
  ok
else
  fail "shards merged: $(cat "$tmp/err")"
fi
if [ "$(run merge "$tmp/s1.csv" "$tmp/all.csv" --out "$tmp/dup.csv")" -eq 2 ] && grep -q "shards overlap" "$tmp/err" \
   && [ ! -e "$tmp/dup.csv" ]; then
  ok
else
  fail "merge refuses overlapping shards: $(cat "$tmp/err")"
fi
run "$data" --candidates 400 --top 3 --seed 8 --threads 1 -q --shard 2/2 --out "$tmp/s2-seed8.csv" >/dev/null
if [ "$(run merge "$tmp/s1.csv" "$tmp/s2-seed8.csv" --out "$tmp/mixed.csv")" -eq 2 ] && grep -q "settings" "$tmp/err" \
   && [ ! -e "$tmp/mixed.csv" ]; then
  ok
else
  fail "merge refuses other settings: $(cat "$tmp/err")"
fi
# A missing shard merges with a warning and complete: false.
if [ "$(run merge "$tmp/s1.csv" --out "$tmp/half.csv" --json "$tmp/half.json")" -eq 0 ] \
   && grep -q "3 of 6 meshes have no row" "$tmp/err" && jq -e '.complete == false' "$tmp/half.json" >/dev/null; then
  ok
else
  fail "merge of one shard: $(cat "$tmp/err")"
fi

# Resuming with other settings is refused, the file untouched.
cp "$tmp/s1.csv" "$tmp/s1-keep.csv"
if [ "$(run "$data" --candidates 401 --top 3 --seed 7 --threads 1 -q --shard 1/2 --out "$tmp/s1.csv" --resume)" -eq 2 ] \
   && grep -q "has settings" "$tmp/err" && cmp -s "$tmp/s1.csv" "$tmp/s1-keep.csv"; then
  ok
else
  fail "resume with other settings: $(cat "$tmp/err")"
fi

# A list file, and the mesh timeout: every mesh a "timeout" row.
printf '# two meshes\nycb_014_lemon.obj\nsub/ycb_005_tomato_soup_can.obj\n' >"$data/list.txt"
if [ "$(run "$data/list.txt" "${opts[@]}" --mesh-timeout 0.001 --out "$tmp/timeout.csv" --json "$tmp/timeout.json")" -eq 0 ] \
   && jq -e '([.rows[].file] == ["ycb_014_lemon.obj","sub/ycb_005_tomato_soup_can.obj"])
             and ([.rows[].status] == ["timeout","timeout"])' "$tmp/timeout.json" >/dev/null; then
  ok
else
  fail "list file and timeout: $(cat "$tmp/err")"
fi

# Bad input: exit 2 with one line naming the problem, no results file.
check_bad() {  # expected-substring args...
  local want=$1
  shift
  rm -f "$tmp/bad.csv"
  if [ "$(run "$@" --out "$tmp/bad.csv")" -eq 2 ] && grep -q -- "$want" "$tmp/err" && [ "$(wc -l <"$tmp/err")" -eq 1 ] \
     && [ ! -e "$tmp/bad.csv" ]; then
    ok
  else
    fail "bad input '$*': $(cat "$tmp/err")"
  fi
}
check_bad "no such file" "$tmp/nowhere"
mkdir -p "$tmp/empty"
check_bad "no mesh file" "$tmp/empty"
check_bad "expected K/N" "$data" --shard 3/2
check_bad "fingers" "$data" --fingers 0
check_bad "jobs" "$data" --jobs 0
check_bad "DATASET is required"
check_bad "missing-dir does not exist" "$data" --json "$tmp/missing-dir/r.json"
if [ "$(run "$data" --out "$tmp/missing-dir/r.csv")" -eq 2 ] && grep -q "missing-dir does not exist" "$tmp/err"; then
  ok
else
  fail "--out in a missing directory: $(cat "$tmp/err")"
fi

# On a terminal (script(1) gives one): a progress bar with the time left on stderr; with a
# pipe, none.
if command -v script >/dev/null; then
  script -qec "'$bench' '$data' --candidates 400 --top 3 --threads 1 --out '$tmp/tty.csv'" /dev/null >"$tmp/tty.out" 2>&1
  if grep -q "grasp-bench \[#" "$tmp/tty.out" && grep -q "left" "$tmp/tty.out" && grep -q "6/6 100%" "$tmp/tty.out"; then
    ok
  else
    fail "progress bar on a terminal: $(tr '\r' '\n' <"$tmp/tty.out" | tail -5)"
  fi
else
  fail "script(1) (bsdutils) is missing: cannot test the progress bar"
fi
if [ "$(run "$data" --candidates 400 --top 3 --threads 1 --out "$tmp/pipe.csv")" -eq 0 ] && ! grep -q "grasp-bench \[" "$tmp/err"; then
  ok
else
  fail "no progress bar on a pipe: $(cat "$tmp/err")"
fi

if [ "$(run --help)" -eq 0 ] && grep -q -- "--resume" "$tmp/out" && grep -q -- "--shard" "$tmp/out" \
   && grep -q -- "--tip-radius" "$tmp/out" && grep -q "merge" "$tmp/out"; then
  ok
else
  fail "--help"
fi
# --simulate (issue 15): the trials of each list's first grasp, a settings id of its own; an
# open mesh is simulated with a sim_message saying its inertia is an estimate, and a flat one
# (no grasp) has a row with nothing simulated.
simdata=$tmp/simdata
mkdir -p "$simdata"
cp "$shared/ycb_077_rubiks_cube.obj" "$simdata/"
head -n "$(( $(wc -l <"$shared/ycb_077_rubiks_cube.obj") - 40 ))" "$shared/ycb_077_rubiks_cube.obj" >"$simdata/open_cube.obj"
printf 'v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0.1 0.1 0\nf 1 2 3\nf 2 4 3\n' >"$simdata/flat.obj"
if [ "$(run "$simdata" "${opts[@]}" --friction 0.5 --simulate 1 --out "$tmp/sim.csv" --json "$tmp/sim.json")" -eq 0 ] \
   && jq -e --slurpfile plain "$tmp/all.json" '
        (.rows | length) == 3 and .rows[0].file == "flat.obj" and .rows[0].sim_grasps == 0
        and .rows[0].grasps == 0 and .rows[0].sim_frictional_grasps == null
        and .rows[1].file == "open_cube.obj" and (.rows[1].sim_message | test("not watertight"))
        and .rows[1].sim_grasps == 1
        and (.rows[2] | .sim_grasps == 1 and .sim_frictional_grasps == 1 and .sim_grasps_held <= 1
             and .sim_trials_held >= 0 and .sim_trials_held <= 1 and .sim_frictional_trials_held >= 0
             and .sim_seconds > 0 and .sim_message == "")
        and .rows[2].settings != $plain[0].rows[0].settings' "$tmp/sim.json" >/dev/null; then
  ok
else
  fail "--simulate: $(cat "$tmp/err") $(jq -c '.rows[] | {file, sim_grasps, sim_message}' "$tmp/sim.json" 2>&1)"
fi

# A dataset run's OpenMP wait policy: idle threads sleep (grasp-bench starts itself again with
# OMP_WAIT_POLICY=passive; libgomp's spin count 0) unless the user chose a policy, which stays.
if OMP_DISPLAY_ENV=verbose "$bench" --help >/dev/null 2>"$tmp/err"; grep -q "GOMP_SPINCOUNT" "$tmp/err"; then
  if [ "$(grep "GOMP_SPINCOUNT" "$tmp/err" | tail -1)" = "  GOMP_SPINCOUNT = '0'" ] \
     && OMP_WAIT_POLICY=active OMP_DISPLAY_ENV=verbose "$bench" --help >/dev/null 2>"$tmp/err2" \
     && [ "$(grep -c "GOMP_SPINCOUNT" "$tmp/err2")" -eq 1 ] && grep -q "OMP_WAIT_POLICY = 'ACTIVE'" "$tmp/err2"; then
    ok
  else
    fail "OpenMP wait policy: $(grep -hE "WAIT_POLICY|SPINCOUNT" "$tmp/err" "$tmp/err2" | tr '\n' ' ')"
  fi
else
  echo "note: not libgomp (no GOMP_SPINCOUNT in OMP_DISPLAY_ENV): the wait policy check is libgomp's"
fi
finish
