#!/usr/bin/env bash
# CLI contract of grasp-plan: the table and the JSON, grasps fed back to grasp-stability give
# the same numbers, determinism across threads, exit codes, and no output file on error.
# Usage: grasp_plan_cli_test.sh GRASP_PLAN GRASP_STABILITY SOURCE_DIR SUBDIVIDE_MESH
set -u
# shellcheck source=tests/apps/cli_harness.sh
source "$(dirname "$0")/cli_harness.sh"
plan=$1
stability=$2
src=$3
subdivide=$4
mesh=$src/meshes/ycb_006_mustard_bottle.obj
bin=$plan

# The main job: a ranked table on stdout, the whole plan in the JSON file.
if [ "$(run "$mesh" --top 5 --candidates 3000 -o "$tmp/plan.json")" -eq 0 ] && grep -q "^1 " "$tmp/out" \
   && grep -q "^5 " "$tmp/out" && ! grep -q "^6 " "$tmp/out" \
   && jq -e '.status == "success" and (.grasps | length) == 5 and .mesh.triangles == 16380
             and (.hand.fingers == 3) and (.stats.candidates_ranked > 0) and (.reference_point | length) == 3
             and ([.grasps[].ranking_value] | . == (sort | reverse))' "$tmp/plan.json" >/dev/null; then
  ok
else
  fail "main job: $(cat "$tmp/err")"
fi

# Every reported grasp, fed back to grasp-stability, gives the same numbers.
for k in 0 4; do
  jq ".grasps[$k] | {reference_point, characteristic_length, contacts, max_normal_force}" "$tmp/plan.json" >"$tmp/g$k.json"
  if "$stability" --json "$tmp/g$k.json" >"$tmp/s$k.json" 2>"$tmp/err" \
     && jq -e --slurpfile s "$tmp/s$k.json" \
        ".grasps[$k] as \$g | \$s[0] as \$t | (\$g.frictionless.hessian == \$t.frictionless.hessian)
         and (\$g.frictionless.ranking_value == \$t.frictionless.ranking_value)
         and (\$g.frictional.ranking_value == \$t.frictional.ranking_value) and (\$g.verdict == \$t.verdict)
         and (\$g.frictionless.force_range == \$t.frictionless.force_range)
         and \$t.equilibrium_residual.in_equilibrium" "$tmp/plan.json" >/dev/null; then
    ok
  else
    fail "grasp $k fed back: $(cat "$tmp/err")"
  fi
done

# With friction: frictional grasps (forces inside the cones) with the Ferrari-Canny eps, and
# a frictional grasp fed back gives the same H^r.
if [ "$(run "$mesh" --friction 0.5 --top 3 --candidates 2000 -o "$tmp/fr.json")" -eq 0 ] \
   && grep -q "frictional grasps" "$tmp/out" \
   && jq -e '(.frictional_grasps | length) == 3 and .hand.friction == 0.5
             and ([.frictional_grasps[] | .frictionless.defined] | all | not)
             and ([.grasps[], .frictional_grasps[] | .ferrari_canny_epsilon >= 0] | all)
             and .stats.frictional_candidates_ranked > 0' "$tmp/fr.json" >/dev/null; then
  jq '.frictional_grasps[0] | {reference_point, characteristic_length, contacts}' "$tmp/fr.json" >"$tmp/gf.json"
  if "$stability" --json "$tmp/gf.json" >"$tmp/sf.json" 2>"$tmp/err" \
     && jq -e --slurpfile s "$tmp/sf.json" '.frictional_grasps[0].frictional.hessian == $s[0].frictional.hessian
        and .frictional_grasps[0].ranking_value == $s[0].frictional.ranking_value' "$tmp/fr.json" >/dev/null; then
    ok
  else
    fail "frictional grasp fed back: $(cat "$tmp/err")"
  fi
else
  fail "friction: $(cat "$tmp/err")"
fi

# Byte-identical for 1 and 2 threads and across runs, apart from the timings.
strip() { jq 'del(.stats.seconds)' "$1"; }
run "$mesh" --fingers 4 --top 5 --candidates 2000 --friction 0.5 --threads 1 -o "$tmp/t1.json" >/dev/null
run "$mesh" --fingers 4 --top 5 --candidates 2000 --friction 0.5 --threads 2 -o "$tmp/t2.json" >/dev/null
run "$mesh" --fingers 4 --top 5 --candidates 2000 --friction 0.5 --threads 2 -o "$tmp/t3.json" >/dev/null
if [ -s "$tmp/t1.json" ] && jq -e "(.grasps | length) == 5 and (.frictional_grasps | length) == 5" "$tmp/t1.json" >/dev/null && cmp -s <(strip "$tmp/t1.json") <(strip "$tmp/t2.json") \
   && cmp -s <(strip "$tmp/t2.json") <(strip "$tmp/t3.json"); then ok; else fail "determinism"; fi

# CSV: a header and one row per grasp of both lists, with ε and the place in the
# recommended order as the JSON of the same plan has them.
if [ "$(run "$mesh" --top 3 --candidates 2000 --format csv -o "$tmp/plan.csv")" -eq 0 ] \
   && [ "$(wc -l <"$tmp/plan.csv")" -eq 4 ] && head -1 "$tmp/plan.csv" | grep -q "^list,rank,family,ranking_value"; then
  ok
else
  fail "csv"
fi
if [ "$(run "$mesh" --top 3 --candidates 2000 --friction 0.5 --format csv -o "$tmp/fplan.csv")" -eq 0 ] \
   && [ "$(run "$mesh" --top 3 --candidates 2000 --friction 0.5 -o "$tmp/fplan.json")" -eq 0 ] \
   && [ "$(wc -l <"$tmp/fplan.csv")" -eq $((1 + $(jq '(.grasps | length) + (.frictional_grasps | length)' "$tmp/fplan.json"))) ] \
   && diff <(tail -n +2 "$tmp/fplan.csv" | awk -F, '$11 != "" {print $11, $1, $2}' | sort -n) \
           <(jq -r '.recommended | to_entries[] | "\(.key + 1) \(.value.list) \(.value.rank)"' "$tmp/fplan.json") >/dev/null \
   && diff <(tail -n +2 "$tmp/fplan.csv" | awk -F, '{printf "%.6g\n", $8}') \
           <(jq -r '(.grasps + .frictional_grasps)[] | .ferrari_canny_epsilon' "$tmp/fplan.json" | awk '{printf "%.6g\n", $1}') >/dev/null; then
  ok
else
  fail "csv with friction: $(head -3 "$tmp/fplan.csv" | cut -c1-200)"
fi

# A hand file, overridden by a flag.
printf '{"fingers": 4, "tip_radius": 0.008, "link_radius": 0.005, "min_spacing": 0.02, "grip_force": 3}\n' >"$tmp/hand.json"
if [ "$(run "$mesh" --hand "$tmp/hand.json" --force 2 --top 2 --candidates 2000 -o "$tmp/h.json")" -eq 0 ] \
   && jq -e '.hand.fingers == 4 and .hand.tip_radius == 0.008 and .hand.grip_force == 2
             and (.grasps[0].contacts | length) == 4' "$tmp/h.json" >/dev/null; then
  ok
else
  fail "hand file: $(cat "$tmp/err")"
fi

# --export-scene: a binary glTF 2 file (magic "glTF", version 2) with the object and the grasps.
if [ "$(run "$mesh" --top 2 --candidates 2000 --export-scene "$tmp/scene.glb")" -eq 0 ] \
   && [ "$(head -c 4 "$tmp/scene.glb")" = "glTF" ] && [ "$(od -An -tu4 -j4 -N4 "$tmp/scene.glb" | tr -d ' ')" = 2 ] \
   && grep -qa '"grasp1"' "$tmp/scene.glb" && grep -qa '"grasp2"' "$tmp/scene.glb" && grep -qa '"object"' "$tmp/scene.glb"; then
  ok
else
  fail "export scene: $(cat "$tmp/err")"
fi
# With friction and a table, and a file in millimetres: both lists, the table, each grasp's
# normals and forces as their own nodes, and the scene in the file's unit (the root says so).
awk '/^v / { printf "v %.6f %.6f %.6f\n", $2 * 1000, $3 * 1000, $4 * 1000; next } { print }' "$mesh" >"$tmp/mm.obj"
if [ "$(run "$tmp/mm.obj" --units mm --friction 0.5 --table -0.0032 --top 2 --candidates 2000 \
        --export-scene "$tmp/scene-mm.glb")" -eq 0 ]; then
  json_len=$(od -An -tu4 -j12 -N4 "$tmp/scene-mm.glb" | tr -d ' ')
  dd if="$tmp/scene-mm.glb" bs=1 skip=20 count="$json_len" status=none >"$tmp/scene-mm.json"
  if jq -e '[.nodes[].name] as $n | ($n | index("scene (units of 0.001000 m)")) != null
            and ([ "table", "table_plane", "grasp1_normals", "grasp1_forces", "grasp2_fingers", "frictional1",
                   "frictional1_forces" ] - $n) == []
            and .accessors[0].max[2] > 150 and .accessors[0].max[2] < 200' "$tmp/scene-mm.json" >/dev/null; then
    ok
  else
    fail "export scene in mm with friction and a table: $(jq -c '[.nodes[].name]' "$tmp/scene-mm.json" | head -c 400)"
  fi
else
  fail "export scene in mm: $(cat "$tmp/err")"
fi
# Robust metrics (issue 15): per grasp of both lists, the request echoed, the counts consistent.
if [ "$(run "$mesh" --friction 0.5 --top 2 --candidates 2000 --robust-samples 6 -o "$tmp/robust.json")" -eq 0 ] \
   && jq -e '.request.robustness.samples == 6 and .request.robustness.position_sigma == 0.005
             and ([(.grasps + .frictional_grasps)[] | .robustness
                   | .samples == 6 and .stable <= .in_equilibrium and .in_equilibrium <= 6
                     and .stable_fraction == .stable / 6 and .ferrari_canny_q10 <= .ferrari_canny_mean] | all)
             and (.stats.seconds.robustness > 0)' "$tmp/robust.json" >/dev/null; then
  ok
else
  fail "robust metrics: $(cat "$tmp/err") $(jq -c '.grasps[0].robustness' "$tmp/robust.json")"
fi
# The object's weight (issue 13): the plan says what it carried, each frictional grasp holds
# it, and a grasp fed back with its external_load and friction is in equilibrium with it.
if [ "$(run "$mesh" --friction 0.5 --mass 0.3 --top 2 --candidates 2000 -o "$tmp/load.json")" -eq 0 ] \
   && jq -e '(.load.mass == 0.3) and (.load.force[2] + 0.3 * 9.81 | fabs < 1e-12) and .request.mass == 0.3
             and (.frictional_grasps | length) == 2
             and ([.frictional_grasps[] | .holds.holds_the_weight and .holds.max_mass >= 0.3] | all)
             and ([.frictional_grasps[] | .equilibrium_residual.in_equilibrium] | all)' "$tmp/load.json" >/dev/null; then
  jq '.frictional_grasps[0] | {reference_point, characteristic_length, contacts, external_load, friction}' "$tmp/load.json" >"$tmp/gl.json"
  if "$stability" --json "$tmp/gl.json" >"$tmp/sl.json" 2>"$tmp/err" \
     && jq -e --slurpfile s "$tmp/sl.json" '.frictional_grasps[0].frictional.hessian == $s[0].frictional.hessian
        and $s[0].equilibrium_residual.in_equilibrium and $s[0].load_capacity.frictional.max_load_factor >= 1' \
        "$tmp/load.json" >/dev/null; then
    ok
  else
    fail "loaded grasp fed back: $(cat "$tmp/err")"
  fi
else
  fail "mass: $(cat "$tmp/err") $(jq -c '{load, s: .stats.frictional_candidates_rejected}' "$tmp/load.json" 2>/dev/null)"
fi
for bad in "--mass -1|request.mass = -1" "--mass 1 --density 500|excludes" "--gravity 0 0 -9.81|--gravity needs --mass" \
           "--mass 1 --gravity 0 0 0|request.gravity"; do
  # shellcheck disable=SC2086
  if [ "$(run "$mesh" ${bad%%|*} -o "$tmp/bad-load.json")" -eq 2 ] && grep -q -- "${bad#*|}" "$tmp/err" \
     && [ ! -e "$tmp/bad-load.json" ] && [ ! -s "$tmp/out" ]; then
    ok
  else
    fail "bad load flags ${bad%%|*}: $(cat "$tmp/err")"
  fi
done

# The grip-force scan stops where a finger reaches the hand's largest force (issue 37): at
# hand_limit_scale the largest normal force, recomputed from the contacts (-f . n times the
# scale; no weight), is max_grip_force (20 N), and every stable range and optimum lies within.
if jq -e '[.grasps[] | .max_normal_force as $max | .frictionless.force_range as $r
           | ([.contacts[] | -(.force[0]*.normal[0] + .force[1]*.normal[1] + .force[2]*.normal[2])] | max) as $peak
           | ($max == 20) and (($peak * $r.hand_limit_scale - $max) | fabs < 1e-9)
             and ([$r.stable_ranges[] | .upper != null and .upper <= $r.hand_limit + 1e-9] | all)
             and ($r.optimal_grip_force == null or $r.optimal_grip_force <= $r.hand_limit + 1e-9)] | all' \
     "$tmp/plan.json" >/dev/null; then
  ok
else
  fail "force ranges within the hand: $(jq -c '.grasps[0].frictionless.force_range | del(.stable_ranges)' "$tmp/plan.json")"
fi

# A URDF hand's scan stops at its joints' effort limits: the Franka hand's fingers are prismatic
# with effort 100 N (its URDF); at hand_limit_scale the larger planned joint force, scaled, is
# 100 N, and the optimum lies within (the issue saw "best grip" 10 342 N).
if [ "$(run "$src/../shared/meshes/ycb_009_gelatin_box.obj" --hand "$src/hands/franka_hand/hand.json" --friction 0.5 \
        --top 3 -o "$tmp/franka.json")" -eq 0 ] \
   && jq -e '[.frictional_grasps[] | .frictional.force_range as $r | ([.joint_torques[] | fabs] | max) as $tau
              | (($r.hand_limit_scale * $tau - 100) | fabs < 1e-6) and $r.optimal_grip_force <= $r.hand_limit + 1e-9]
             | length == 3 and all' "$tmp/franka.json" >/dev/null; then
  ok
else
  fail "Franka scan within its efforts: $(jq -c '[.frictional_grasps[] | .frictional.force_range | del(.stable_ranges)]' "$tmp/franka.json" 2>&1)"
fi

# A hand's largest finger force (issue 34). A 1000-tonne mustard bottle with the default 5 N
# grip is no stable grasp, naming the weight and the least finger force a contact set needed,
# not a success whose grasps push with 1e7 N.
if [ "$(run "$mesh" --friction 0.5 --mass 1e6 --top 2 --candidates 2000 -o "$tmp/heavy.json")" -eq 3 ] \
   && jq -e '.status == "no_stable_grasp" and (.grasps + .frictional_grasps | length) == 0 and .recommended == []
      and (.message | test("^no grasp holds the weight, 9.81e\\+06 N \\(1e\\+06 kg\\), within the hand.s limits: [0-9]+ contact sets need more than its max_grip_force \\(20 N\\) at a finger \\(the least of them [0-9.e+]+ N\\)$"))
      and .stats.frictional_candidates_rejected.over_max_grip_force > 0 and .hand.max_grip_force == 20' "$tmp/heavy.json" >/dev/null
then
  ok
else
  fail "a weight beyond the hand: $(jq -c '{status, message, hand: .hand.max_grip_force}' "$tmp/heavy.json" 2>&1)"
fi
# Within a lower limit every contact of every reported grasp presses at most that hard (the
# normal force recomputed from each contact's force and normal, -f . n), and the limit bites:
# without it some contact presses harder.
max_normal='[(.grasps + .frictional_grasps)[] | .contacts[] | -(.force[0]*.normal[0] + .force[1]*.normal[1] + .force[2]*.normal[2])] | max'
if [ "$(run "$mesh" --friction 0.5 --mass 0.3 --top 5 --candidates 2000 --max-grip-force 6 -o "$tmp/limited.json")" -eq 0 ] \
   && jq -e "(.hand.max_grip_force == 6) and (.stats.frictional_candidates_rejected.over_max_grip_force > 0)
             and (.recommended | length) > 0 and ($max_normal) <= 6 + 1e-9" "$tmp/limited.json" >/dev/null \
   && [ "$(run "$mesh" --friction 0.5 --mass 0.3 --top 5 --candidates 2000 -o "$tmp/unlimited.json")" -eq 0 ] \
   && jq -e "($max_normal) > 6" "$tmp/unlimited.json" >/dev/null; then
  ok
else
  fail "--max-grip-force 6: $(cat "$tmp/err") $(jq -c "{s: .status, m: ($max_normal)}" "$tmp/limited.json" 2>&1)"
fi
if [ "$(run "$mesh" --max-grip-force 2 -o "$tmp/weak.json")" -eq 2 ] && [ ! -e "$tmp/weak.json" ] \
   && grep -q "hand.max_grip_force = 2: must be a finite force (N) of at least grip_force (5 N)" "$tmp/err"; then
  ok
else
  fail "--max-grip-force below the grip: $(cat "$tmp/err")"
fi

# --report: the HTML page, self-contained (its browser test is tests/apps/report_browser_test.sh).
if [ "$(run "$mesh" --top 2 --candidates 2000 --friction 0.5 --report "$tmp/plan.html")" -eq 0 ] \
   && grep -q '<script type="application/json" id="grasp-report-data">{"mesh":{"indices":"' "$tmp/plan.html" \
   && grep -q "default-src 'none'" "$tmp/plan.html" && [ "$(stat -c %s "$tmp/plan.html")" -lt 2500000 ]; then
  ok
else
  fail "report: $(cat "$tmp/err")"
fi
if [ "$(run "$mesh" --export-scene "$tmp/scene.gltf")" -eq 2 ] && grep -q "writes .glb" "$tmp/err" && [ ! -e "$tmp/scene.gltf" ]; then
  ok
else
  fail "export scene, unsupported extension"
fi

# The bundled example hand: its table (3.5 mm below z = 0) keeps every fingertip above it,
# and does not cut the bundled mesh (no vertex below it).
if [ "$(run "$mesh" --hand "$src/examples/hands/three_finger.json" --top 3 --candidates 2000 -o "$tmp/t.json")" -eq 0 ] \
   && jq -e '.hand.table.offset == -0.0035 and .hand.friction == 0.5
             and ([.grasps[].fingertip_centers[][2]] | min) >= -0.0035 + 0.01 - 1e-9' "$tmp/t.json" >/dev/null \
   && awk -v z="$(jq .hand.table.offset "$tmp/t.json")" '$1 == "v" && $4 < z {n++} END {exit n > 0}' "$mesh"; then
  ok
else
  fail "example hand with a table: $(cat "$tmp/err")"
fi

# Bad input: exit 2, one line naming the problem, nothing on stdout, no output file.
printf '{"fingers": 3, "tip_radus": 0.01}\n' >"$tmp/typo.json"
printf '{"fingers": "three"}\n' >"$tmp/type.json"
printf 'not a mesh\n' >"$tmp/garbage.obj"
for c in "$tmp/absent.obj|absent.obj" \
         "$tmp|is a directory" \
         "$tmp/garbage.obj|garbage.obj" \
         "$mesh --fingers 7|hand.fingers = 7" \
         "$mesh --tip-radius -0.01|hand.tip_radius" \
         "$mesh --stiffness 1000 500|give k_n k_1 k_2 (3 values) or one value for all three, not 2" \
         "$mesh --friction -1|hand.friction" \
         "$mesh --top 0|request.top_k = 0" \
         "$mesh --robust-samples -2|request.robustness.samples = -2" \
         "$mesh --robust-samples 5 --robust-friction-sigma -0.1|request.robustness.friction_sigma" \
         "$mesh --hand $tmp/typo.json|typo.json: tip_radus: unknown field" \
         "$mesh --hand $tmp/type.json|type.json: fingers: expected a number" \
         "$mesh --no-such-flag|no-such-flag" \
         "$mesh --units furlong|furlong" \
         "$mesh --units mm --scale 2|excludes" \
         "$mesh --scale 0|scale 0 must be positive" \
         "$mesh --export-scene $tmp/missing-dir/s.glb|does not exist" \
         "$mesh --export-scene $tmp|is a directory"; do
  rm -f "$tmp/bad.json"
  # shellcheck disable=SC2086
  code=$(run ${c%%|*} -o "$tmp/bad.json")
  if [ "$code" -eq 2 ] && [ ! -s "$tmp/out" ] && [ ! -e "$tmp/bad.json" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] \
     && grep -q -- "${c#*|}" "$tmp/err"; then
    ok
  else
    fail "bad input '${c%%|*}': exit $code, $(cat "$tmp/err")"
  fi
done

# A file the user may not read: exit 2 naming it. Root reads anything, so as root the tool
# runs as nobody (setpriv, util-linux).
cp "$mesh" "$tmp/locked.obj"
chmod 000 "$tmp/locked.obj"
chmod 711 "$tmp"
as_user=()
[ "$(id -u)" -eq 0 ] && as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups)
"${as_user[@]}" "$plan" "$tmp/locked.obj" -q >"$tmp/out" 2>"$tmp/err" </dev/null
code=$?
if [ "$code" -eq 2 ] && grep -q "locked.obj: cannot open for reading (permissions?)" "$tmp/err" && [ ! -s "$tmp/out" ]; then
  ok
else
  fail "unreadable file: exit $code, $(cat "$tmp/err")"
fi

# An output into a directory that does not exist is refused before planning.
if [ "$(run "$mesh" -o "$tmp/missing-dir/plan.json")" -eq 2 ] && grep -q "missing-dir does not exist" "$tmp/err" \
   && [ ! -s "$tmp/out" ]; then
  ok
else
  fail "output in a missing directory: $(cat "$tmp/err")"
fi

# --time-limit covers the whole run: on a 262k-triangle mesh (whose collision model alone
# takes longer than the limit to build) it stops at the limit plus its grace of 0.5 s + 10 %,
# with exit 3 and the stage it was in, and the plan written.
"$subdivide" "$mesh" "$tmp/large.ply" 2 >/dev/null
start=$(date +%s%N)
code=$(run "$tmp/large.ply" --time-limit 0.1 -o "$tmp/limited.json")
elapsed_ms=$((($(date +%s%N) - start) / 1000000))
if [ "$code" -eq 3 ] && [ "$elapsed_ms" -lt 1500 ] && grep -q "time limit (0.1 s) reached while" "$tmp/err" \
   && jq -e '.status == "time_limit" and .stats.time_limit_reached and (.message | test("time limit"))' \
        "$tmp/limited.json" >/dev/null; then
  ok
else
  fail "time limit on a large mesh: exit $code after $elapsed_ms ms: $(cat "$tmp/err")"
fi

# SIGINT mid-run (on the large mesh, while it prepares): the old output stays as it was and
# no temporary file is left beside it.
echo '{"old": true}' >"$tmp/keep-int.json"
# (env --default-signal: a background job of a script starts with SIGINT ignored.)
env --default-signal=INT "$plan" "$tmp/large.ply" -q -o "$tmp/keep-int.json" >/dev/null 2>&1 &
pid=$!
sleep 0.5
kill -INT "$pid"
wait "$pid"
code=$?
if [ "$code" -eq 130 ] && [ "$(cat "$tmp/keep-int.json")" = '{"old": true}' ] \
   && [ -z "$(find "$tmp" -name '.keep-int.json.tmp.*')" ]; then
  ok
else
  fail "SIGINT mid-run: exit $code, $(cat "$tmp/keep-int.json" | head -c 80)"
fi

# No grasp: exit 3 with the reason, and the plan still written (status no_grasp).
if [ "$(run "$mesh" --span 0.03 -o "$tmp/none.json")" -eq 3 ] && grep -q "no equilibrium grasp found" "$tmp/err" \
   && jq -e '.status == "no_grasp" and (.grasps | length) == 0' "$tmp/none.json" >/dev/null; then
  ok
else
  fail "no grasp: $(cat "$tmp/err")"
fi

# An existing output survives a failed run untouched.
echo '{"old": true}' >"$tmp/keep.json"
run "$mesh" --fingers 9 -o "$tmp/keep.json" >/dev/null
if [ "$(cat "$tmp/keep.json")" = '{"old": true}' ] && [ -z "$(ls -A "$tmp" | grep '\.tmp\.')" ]; then ok; else fail "old output kept"; fi

# --help documents every option and the exit codes.
if [ "$(run --help)" -eq 0 ] && grep -q -- "--time-limit" "$tmp/out" && grep -q -- "--export-scene" "$tmp/out" \
   && grep -q "Exit codes" "$tmp/out"; then ok; else fail "help"; fi

# Issue 11, ranking hygiene and what a newcomer tripped over.
# Unstable is not success: 2 frictionless fingers on the mustard bottle get exit 3 and
# status no_stable_grasp, with the (unstable) grasps written and the reason given.
if [ "$(run "$mesh" --fingers 2 --top 3 -o "$tmp/two.json")" -eq 3 ] && grep -q "no reported grasp is stable" "$tmp/err" \
   && jq -e '.status == "no_stable_grasp" and (.grasps | length) == 3 and (.recommended | length) == 0' \
        "$tmp/two.json" >/dev/null; then
  ok
else
  fail "two frictionless fingers: $(cat "$tmp/err")"
fi
# The table's recommended order is the JSON's, all of it (not cut at --top): with friction
# it names both lists.
if [ "$(run "$mesh" --friction 0.5 --top 3 --candidates 2000 -o "$tmp/rec.json")" -ne 2 ] \
   && [ "$(grep '^recommended order' "$tmp/out" | tr ',' '\n' | grep -c '#')" -eq "$(jq '.recommended | length' "$tmp/rec.json")" ] \
   && [ "$(jq '.recommended | length' "$tmp/rec.json")" -gt 3 ] \
   && grep '^recommended order' "$tmp/out" | grep -q "frictional #1"; then
  ok
else
  fail "recommended order in the table: $(grep '^recommended' "$tmp/out"), $(jq -c .recommended "$tmp/rec.json")"
fi
# The recommended order names stable grasps; approach directions point into the object.
if jq -e '(.recommended | length) > 0 and .recommended[0] == {"list": "grasps", "rank": 1}
          and ([.grasps[] | . as $g | range(0; $g.contacts | length) as $i
                | ($g.approach_directions[$i] as $a | $g.contacts[$i].normal as $n
                   | ($a[0] * $n[0] + $a[1] * $n[1] + $a[2] * $n[2]) < -0.7)] | all)
          and .request.min_separation == 0.01' "$tmp/plan.json" >/dev/null; then
  ok
else
  fail "recommended order and approach directions"
fi
# A tip radius in millimetres is named with its unit, not as a derived field.
if [ "$(run "$mesh" --tip-radius 10)" -eq 2 ] && grep -q "hand.tip_radius = 10" "$tmp/err" \
   && grep -q "metres" "$tmp/err" && ! grep -q "min_spacing" "$tmp/err"; then
  ok
else
  fail "--tip-radius 10: $(cat "$tmp/err")"
fi
# The same tip given or left out is the same hand (min_spacing 2.2 r = 0.022 both ways).
run "$mesh" --tip-radius 0.01 --top 1 --candidates 500 -o "$tmp/tip.json" >/dev/null
if jq -e '.hand.min_spacing == 0.022 and .hand.link_radius == 0.007' "$tmp/tip.json" >/dev/null \
   && jq -e '.hand.min_spacing == 0.022' "$tmp/plan.json" >/dev/null; then ok; else fail "tip radius rule"; fi
# A hand file's small tip with a flag's link radius: the flags apply before the one check.
printf '{"tip_radius": 0.005}\n' >"$tmp/small.json"
if [ "$(run "$mesh" --hand "$tmp/small.json" --link-radius 0.003 --top 1 --candidates 500 -o "$tmp/small-plan.json")" -ne 2 ] \
   && jq -e '.hand.tip_radius == 0.005 and .hand.link_radius == 0.003 and .hand.min_spacing == 0.011' \
        "$tmp/small-plan.json" >/dev/null; then
  ok
else
  fail "hand file + --link-radius: $(cat "$tmp/err")"
fi
# A table above the object is named; one through it is a warning; its normal can be given.
if [ "$(run "$mesh" --table 0.5 --top 1)" -eq 3 ] && grep -q "below the table (normal \[0 0 1\], offset 0.5 m)" "$tmp/err" \
   && grep -q "lies above the whole object" "$tmp/err"; then ok; else fail "table above: $(cat "$tmp/err")"; fi
if [ "$(run "$mesh" --table 0.05 --top 1 --candidates 500)" -ne 2 ] && grep -q "cuts the object" "$tmp/err"; then
  ok
else
  fail "table through: $(cat "$tmp/err")"
fi
if [ "$(run "$mesh" --table 0.2 --table-normal 0 0 -2 --top 1 --candidates 500 -o "$tmp/down.json")" -ne 2 ] \
   && jq -e '.hand.table.normal == [0, 0, -1] and .hand.table.offset == 0.2' "$tmp/down.json" >/dev/null \
   && [ "$(run "$mesh" --table-normal 0 1 0)" -eq 2 ]; then
  ok
else
  fail "--table-normal: $(cat "$tmp/err")"
fi
# An object far too large names both ways to give units, and the units that fit.
if [ "$(run "$src/../shared/meshes/ref_spot.obj" --top 1 --candidates 200)" -ne 2 ] \
   && grep -q -- "--units or --scale" "$tmp/err" && grep -q "cm (25.9 mm across)" "$tmp/err" \
   && ! grep -q "load it with units mm" "$tmp/err"; then
  ok
else
  fail "large object: $(cat "$tmp/err")"
fi
# The mesh's warnings are in the JSON too (mesh.warnings), the loader's and the validation's,
# each as on stderr.
if [ "$(run "$src/../shared/meshes/ref_spot.obj" --top 1 --candidates 200 -o "$tmp/spot.json")" -ne 2 ] \
   && jq -e '.mesh.warnings | any(test("--units or --scale"))' "$tmp/spot.json" >/dev/null \
   && [ "$(run "$src/../shared/meshes/ref_stanford_bunny.obj" --top 1 --candidates 500 -o "$tmp/bunny.json")" -ne 2 ] \
   && [ "$(jq '.mesh.warnings | length' "$tmp/bunny.json")" -gt 0 ] \
   && jq -r '.mesh.warnings[]' "$tmp/bunny.json" | while read -r w; do grep -qF -- "$w" "$tmp/err" || exit 1; done; then
  ok
else
  fail "mesh.warnings: $(jq -c .mesh.warnings "$tmp/spot.json" "$tmp/bunny.json" 2>&1)"
fi
# An open mesh's reference point is called what it is.
if [ "$(run "$src/../shared/meshes/ref_stanford_bunny.obj" --top 1 --candidates 500)" -ne 2 ] \
   && grep -q "reference point (surface centroid" "$tmp/out" && ! grep -q "volume centroid" "$tmp/out"; then
  ok
else
  fail "open mesh label: $(head -3 "$tmp/out")"
fi

# A real hand (docs/hands.md): palm pose, joints, torques, pre-grasp per grasp; the grasp
# fed back to grasp-stability gives its numbers; world poses with --object-pose; the posed
# hand in the exported scene.
printf '{"rotation": [0,-1,0, 1,0,0, 0,0,1], "translation": [0.5, 0, 0.8]}' >"$tmp/pose.json"
if [ "$(run "$mesh" --hand "$src/hands/barrett_bh282/hand.json" --top 2 --candidates 3000 -o "$tmp/hand.json" \
        --object-pose "$tmp/pose.json" --export-scene "$tmp/hand.obj")" -ne 2 ] \
   && jq -e '(.grasps | length) > 0 and (.grasps[0].hand_pose.rotation | length) == 9
             and (.grasps[0].joint_positions | length) == 8 and (.grasps[0].joint_torques | length) == 8
             and (.grasps[0].finger_links | length) == 3 and (.grasps[0].pregrasp_joint_positions | length) == 8
             and .hand.palm_link == "bh_base_link" and .object_pose.translation == [0.5, 0, 0.8]
             and (.grasps[0].world.hand_pose.translation[2] - (.grasps[0].hand_pose.translation[2] + 0.8) | fabs) < 1e-12' \
        "$tmp/hand.json" >/dev/null \
   && grep -q "^g grasp1_bh_finger_13_link" "$tmp/hand.obj"; then
  ok
else
  fail "URDF hand: $(cat "$tmp/err")"
fi
jq ".grasps[0] | {reference_point, characteristic_length, contacts}" "$tmp/hand.json" >"$tmp/hg.json"
if "$stability" --json "$tmp/hg.json" >"$tmp/hs.json" 2>"$tmp/err" \
   && jq -e --slurpfile s "$tmp/hs.json" '.grasps[0].frictionless.ranking_value == $s[0].frictionless.ranking_value' \
        "$tmp/hand.json" >/dev/null; then
  ok
else
  fail "URDF hand grasp fed back: $(cat "$tmp/err")"
fi
# Flags that a URDF hand does not take, a bad pose file, a hand file naming a missing link:
# exit 2, the flag, file or field named, no output.
if [ "$(run "$mesh" --hand "$src/hands/franka_hand/hand.json" --fingers 3 -o "$tmp/x.json")" -eq 2 ] \
   && grep -q -- "--fingers does not apply to a URDF hand" "$tmp/err" && [ ! -e "$tmp/x.json" ]; then
  ok
else
  fail "--fingers with a URDF hand: $(cat "$tmp/err")"
fi
# --object-pose takes the rotation as 9 numbers or as 3 rows of 3: the same plan.
printf '{"rotation": [[0,-1,0], [1,0,0], [0,0,1]], "translation": [0.5, 0, 0.8]}' >"$tmp/rows.json"
if [ "$(run "$mesh" --hand "$src/hands/barrett_bh282/hand.json" --top 2 --candidates 3000 -o "$tmp/rows-plan.json" \
        --object-pose "$tmp/rows.json")" -ne 2 ] \
   && diff <(jq -S 'del(..|.seconds?)' "$tmp/hand.json") <(jq -S 'del(..|.seconds?)' "$tmp/rows-plan.json") >/dev/null; then
  ok
else
  fail "--object-pose with 3 rows of 3: $(cat "$tmp/err")"
fi
printf '{"rotation": [1,0,0, 0,1,0, 0,0,2], "translation": [0, 0, 0]}' >"$tmp/badpose.json"
if [ "$(run "$mesh" --hand "$src/hands/franka_hand/hand.json" --object-pose "$tmp/badpose.json" -o "$tmp/x.json")" -eq 2 ] \
   && grep -q "badpose.json: rotation: is not a rotation" "$tmp/err" && [ ! -e "$tmp/x.json" ]; then
  ok
else
  fail "bad --object-pose: $(cat "$tmp/err")"
fi
mkdir -p "$tmp/badhand" && cp -r "$src/hands/franka_hand/franka_hand.urdf" "$src/hands/franka_hand/meshes" "$tmp/badhand/"
jq '.palm_link = "no_such_link"' "$src/hands/franka_hand/hand.json" >"$tmp/badhand/hand.json"
if [ "$(run "$mesh" --hand "$tmp/badhand/hand.json" -o "$tmp/x.json")" -eq 2 ] \
   && grep -q "palm_link = 'no_such_link': no such link" "$tmp/err" && [ ! -e "$tmp/x.json" ]; then
  ok
else
  fail "bad hand file: $(cat "$tmp/err")"
fi

finish
