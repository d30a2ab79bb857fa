#!/usr/bin/env bash
# CLI contract of grasp-stability: exit codes, streams, one-line messages.
# Usage: grasp_stability_cli_test.sh BINARY SOURCE_DIR
set -u
# shellcheck source=tests/apps/cli_harness.sh
source "$(dirname "$0")/cli_harness.sh"
bin=$1
src=$2

check() {  # check NAME EXPECTED_CODE STDERR_PATTERN STDOUT_EMPTY(yes|no) -- ARGS...
  local name=$1 code=$2 pattern=$3 empty=$4
  shift 5
  "$bin" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
  local got=$?
  local ok=1
  [ "$got" -eq "$code" ] || { echo "FAIL $name: exit $got, expected $code"; ok=0; }
  if [ -n "$pattern" ] && ! grep -qE -- "$pattern" "$tmp/err"; then
    echo "FAIL $name: stderr lacks /$pattern/:"; cat "$tmp/err"; ok=0
  fi
  if [ "$empty" = yes ] && [ -s "$tmp/out" ]; then echo "FAIL $name: stdout not empty"; ok=0; fi
  if [ "$empty" = yes ] && [ "$(wc -l <"$tmp/err")" -ne 1 ]; then
    echo "FAIL $name: expected a one-line message, got:"; cat "$tmp/err"; ok=0
  fi
  if [ $ok -eq 1 ]; then ok; else failed=$((failed + 1)); fi
}

ex=$src/examples/grasps
check "summary" 0 "" no -- "$ex/seed_grasp_II.json"
grep -q "verdict: stable with or without friction" "$tmp/out" || { echo "FAIL summary verdict"; failed=$((failed + 1)); }
check "json" 0 "" no -- "$ex/seed_grasp_II.json" --json
grep -qE '"ranking_value": 3\.(5|49999)' "$tmp/out" || { echo "FAIL json ranking value"; cat "$tmp/out" | head -40; failed=$((failed + 1)); }
grep -qiE 'nan|inf' "$tmp/out" && { echo "FAIL json has nan/inf"; failed=$((failed + 1)); }
check "help" 0 "" no -- --help

printf '{"contacts": [' >"$tmp/truncated.json"
printf '\x00\x01\x02garbage' >"$tmp/binary.json"
: >"$tmp/empty.json"
# A valid two-finger pinch; each bad case below changes one thing in it.
cat >"$tmp/base.json" <<'JSON'
{"contacts": [
 {"position": [0.03, 0, 0], "normal": [1, 0, 0], "principal_direction": [0, 0, 1],
  "curvatures": [0, 33], "fingertip_radius": 0.01, "stiffness": [1000, 800, 800], "force": [-5, 0, 0]},
 {"position": [-0.03, 0, 0], "normal": [-1, 0, 0], "principal_direction": [0, 0, 1],
  "curvatures": [0, 33], "fingertip_radius": 0.01, "stiffness": [1000, 800, 800], "force": [5, 0, 0]}]}
JSON
variant() {  # variant NAME SED_EXPRESSION: a copy of base.json with the first match changed
  sed "0,/$2/s//$3/" "$tmp/base.json" >"$tmp/$1.json"
  cmp -s "$tmp/base.json" "$tmp/$1.json" && { echo "FAIL fixture $1 unchanged"; failed=$((failed + 1)); }
}
variant extra '"fingertip_radius": 0.01,' '"fingertip_radius": 0.01, "colour": "red",'
variant nonunit '"normal": \[1, 0, 0\]' '"normal": [0.9, 0, 0]'
variant negative '"stiffness": \[1000, 800, 800\]' '"stiffness": [1000, -800, 800]'
variant conform '"fingertip_radius": 0.01' '"fingertip_curvature": 0'
variant type '"force": \[-5, 0, 0\]' '"force": [-5, 0, "x"]'
variant pulling '"force": \[-5, 0, 0\]' '"force": [5, 0, 0]'
variant nontangent '"principal_direction": \[0, 0, 1\]' '"principal_direction": [1, 0, 0]'
variant zerok '"stiffness": \[1000, 800, 800\]' '"stiffness": [0, 0, 0]'
variant tangential '"force": \[-5, 0, 0\]' '"force": [-5, 0, 1]'
variant unbalanced '"force": \[-5, 0, 0\]' '"force": [-9, 0, 0]'
variant nonormal '"normal": \[1, 0, 0\], ' ''
variant bothk '"stiffness": \[1000, 800, 800\]' '"stiffness": [1000, 800, 800], "stiffness_matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]'
variant notpd '"stiffness": \[1000, 800, 800\]' '"stiffness_matrix": [[1000, 0, 0], [0, 800, 900], [0, 900, 800]]'
variant asym '"stiffness": \[1000, 800, 800\]' '"stiffness_matrix": [[1000, 5, 0], [0, 800, 0], [0, 0, 800]]'
variant matrixrows '"stiffness": \[1000, 800, 800\]' '"stiffness_matrix": [[1000, 0, 0], [0, 800, 0]]'
variant loadkey '{"contacts"' '{"external_load": {"force": [0, 0, -1], "at": [0, 0, 0]}, "contacts"'
variant loadpoint '{"contacts"' '{"external_load": {"force": [0, 0, -1]}, "contacts"'
variant negmu '{"contacts"' '{"friction": -0.5, "contacts"'
head -3 "$tmp/base.json" | sed 's/},$/}]}/' >"$tmp/single.json"
printf '{"contacts": [{"position": [0, 0, 1e999]}]}' >"$tmp/overflow.json"
check "base fixture" 0 "" no -- "$tmp/base.json"
mkdir "$tmp/dir.json"

check "missing file" 2 "nope.json: cannot open" yes -- "$tmp/nope.json"
check "directory" 2 "is a directory" yes -- "$tmp/dir.json"
check "truncated" 2 "not valid JSON" yes -- "$tmp/truncated.json"
check "binary" 2 "not valid JSON" yes -- "$tmp/binary.json"
check "empty" 2 "not valid JSON" yes -- "$tmp/empty.json"
check "extra field" 2 "contacts\[0\]\.colour: unknown field" yes -- "$tmp/extra.json"
check "non-unit normal" 2 "contacts\[0\]\.normal .* is not unit length" yes -- "$tmp/nonunit.json"
check "negative stiffness" 2 "contacts\[0\]\.stiffness .* negative" yes -- "$tmp/negative.json"
check "kappa + kappa_f = 0" 2 "contacts\[0\]\.curvatures\[0\] .* sum to zero" yes -- "$tmp/conform.json"
check "pulling finger" 2 "contacts\[0\]\.force .* pulls the object" yes -- "$tmp/pulling.json"
check "wrong type" 2 "contacts\[0\]\.force\[2\]: expected a number, got string" yes -- "$tmp/type.json"
check "one contact" 2 "at least 2 contacts; got 1" yes -- "$tmp/single.json"
check "non-finite" 2 "not valid JSON \(number overflow parsing '1e999'\)" yes -- "$tmp/overflow.json"
check "missing field" 2 "contacts\[0\]: missing field \"normal\"" yes -- "$tmp/nonormal.json"
check "stiffness and stiffness_matrix" 2 "contacts\[0\]: give stiffness or stiffness_matrix, not both" yes -- "$tmp/bothk.json"
check "stiffness_matrix not PD" 2 "contacts\[0\]\.stiffness_matrix is not positive definite" yes -- "$tmp/notpd.json"
check "stiffness_matrix not symmetric" 2 "contacts\[0\]\.stiffness_matrix is not symmetric" yes -- "$tmp/asym.json"
check "stiffness_matrix rows" 2 "contacts\[0\]\.stiffness_matrix: expected a 3x3 matrix" yes -- "$tmp/matrixrows.json"
check "external_load unknown field" 2 "external_load\.at: unknown field" yes -- "$tmp/loadkey.json"
check "external_load point missing" 2 "external_load: missing field \"point\"" yes -- "$tmp/loadpoint.json"
check "negative friction" 2 "friction: must be >= 0" yes -- "$tmp/negmu.json"
check "non-tangent direction" 2 "contacts\[0\]\.principal_direction .* is not tangent" yes -- "$tmp/nontangent.json"
# Accepted, with what the model can say: a zero spring (its limit), a tangential force (the
# frictionless model is undefined, the frictional one analysed), a grasp out of equilibrium
# (a warning: the Hessians are no stability test there). Never a NaN or an infinity.
check "zero stiffness" 0 "" no -- "$tmp/zerok.json"
if grep -qiE "nan|inf" "$tmp/out"; then echo "FAIL zero stiffness: nan or inf in the output"; failed=$((failed + 1)); else ok; fi
check "tangential force" 0 "not in equilibrium" no -- "$tmp/tangential.json"
if grep -q "not defined: the frictionless model needs normal contact forces" "$tmp/out"; then ok; else
  echo "FAIL tangential force: no 'not defined' line"; failed=$((failed + 1)); fi
check "far from equilibrium" 0 "warning: the grasp is not in equilibrium" no -- "$tmp/unbalanced.json"
if grep -q "(NOT in equilibrium)" "$tmp/out"; then ok; else echo "FAIL unbalanced: no NOT in equilibrium"; failed=$((failed + 1)); fi
# A weight carried by friction (issue 13): in equilibrium only with the load; the grip holds
# 2 mu g / W = 1.92 times it, and W / (2 mu) = 4.17 N of grip would do.
check "loaded pinch" 0 "" no -- "$ex/loaded_pinch_coupled.json" --json
if jq -e '.equilibrium_residual.in_equilibrium and (.load_capacity.frictional.max_load_factor - 1.92 | fabs < 1e-6)
          and (.load_capacity.frictional.grip_force_needed - 4.1666667 | fabs < 1e-6) and .external_load.force[2] == -5
          and .frictional.stable' "$tmp/out" >/dev/null; then ok; else
  echo "FAIL loaded pinch: $(jq -c '{e: .equilibrium_residual, l: .load_capacity}' "$tmp/out")"; failed=$((failed + 1)); fi
jq 'del(.external_load)' "$ex/loaded_pinch_coupled.json" >"$tmp/unloaded.json"
check "pinch without its load" 0 "not in equilibrium" no -- "$tmp/unloaded.json"
check "unknown flag" 2 "--frobnicate" yes -- "$ex/seed_grasp_II.json" --frobnicate
check "bad length" 2 "characteristic-length" yes -- "$ex/seed_grasp_II.json" --characteristic-length -1
check "no argument" 2 "GRASP is required" yes --

# Without a reference_point the analysis says which point it used (issue 11: the same
# grasp gave 14.4 instead of 74.1 N/m, silently).
jq 'del(.reference_point)' "$ex/seed_grasp_II.json" >"$tmp/no_ref.json"
if "$bin" --json "$tmp/no_ref.json" >"$tmp/out" 2>"$tmp/err" && grep -q "has no reference_point" "$tmp/err" \
   && jq -e '.warnings[0] | test("no reference_point")' "$tmp/out" >/dev/null; then
  passed=$((passed + 1))
else
  echo "FAIL no reference_point: $(cat "$tmp/err")"
  failed=$((failed + 1))
fi
finish
