#!/usr/bin/env bash
# The HTML report in a real browser (headless Chromium, software WebGL): the page draws the
# object, lists every grasp, shows each one's fingertips (or posed hand), normals and forces
# when its row is clicked, moves the object along the weakest mode, and fetches nothing. The
# page's own self-check (#selftest, apps/report/viewer.js) writes what it saw into the DOM,
# which Chromium dumps; this script compares it with the plan. A broken page must fail it.
# Usage: report_browser_test.sh GRASP_PLAN GRASP_REPORT SOURCE_DIR
set -u
# shellcheck source=tests/apps/cli_harness.sh
source "$(dirname "$0")/cli_harness.sh"
plan=$1
report=$2
src=$3
meshes=$src/../shared/meshes
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || { echo "FAIL no chromium (scripts/install-deps.sh installs it)"; exit 1; }

# selftest HTML [HASH]: the page's self-check JSON, from the DOM after it ran.
selftest() {
  HOME=$tmp timeout 120 "$browser" --headless=new --no-sandbox --disable-gpu --use-angle=swiftshader \
    --enable-unsafe-swiftshader --no-first-run --disable-extensions --disable-background-networking \
    --window-size=1200,800 --virtual-time-budget=8000 --dump-dom "file://$1#selftest${2:-}" 2>/dev/null |
    sed -n 's/.*<pre id="selftest"[^>]*>\([^<]*\)<\/pre>.*/\1/p' | sed 's/&quot;/"/g; s/&amp;/\&/g'
}
# check_report HTML PLAN_JSON LABEL: the self-check agrees with the plan.
check_report() {
  local st
  st=$(selftest "$1")
  echo "$st" >"$tmp/selftest.json"
  if jq -e --slurpfile p "$2" '
      .ok == true and .errors == [] and .webgl == true and .resources == [] and .drawn_fraction > 0.02
      and .rows == ($p[0].grasps + $p[0].frictional_grasps | length) and .rows > 0
      and .triangles == $p[0].mesh.triangles and .mode_moves == true and .mode_motion > 0.01 and .mode_motion < 0.3
      and (.table == ($p[0].hand.table != null))
      and .second_row_changes_image == true and .second_row_changes_values == true
      and ([.grasp_checks[] | .fingertips == .contacts and .normals == .contacts and .forces == .contacts] | all)
      and ([.grasp_checks[] | .links > 0] | all) == ($p[0].hand.urdf != null)
      and (.summary_text | contains("[object") | not) and (.summary_text | contains("robustness (curvature_sigma "))
      and .joints_shown == $p[0].hand.joint_order' "$tmp/selftest.json" >/dev/null; then
    ok
  else
    fail "$3: $(head -c 600 "$tmp/selftest.json")"
  fi
}

# Ideal fingertips with friction on a table: both lists, the table drawn.
bin=$plan
[ "$(run "$src/meshes/ycb_006_mustard_bottle.obj" --friction 0.5 --top 10 --table -0.0032 -o "$tmp/plan.json" \
     --report "$tmp/plan.html")" -eq 0 ] && ok || fail "grasp-plan --report: $(cat "$tmp/err")"
check_report "$tmp/plan.html" "$tmp/plan.json" "mustard, 3 fingers, friction, table"
# Size: a 16k-triangle mesh with 10 grasps per list, well under 5 MB.
size=$(stat -c %s "$tmp/plan.html")
[ "$size" -lt 2500000 ] && ok || fail "report size $size bytes"
# Self-contained: no element loads anything (scripts and styles are inline), and the page's
# content security policy forbids every fetch.
if ! grep -Eiq '<(script|link|img|iframe)[^>]* (src|href)=' "$tmp/plan.html" \
   && grep -q "default-src 'none'" "$tmp/plan.html"; then ok; else fail "external references"; fi
# grasp-report on the saved plan writes the same page.
bin=$report
[ "$(run "$tmp/plan.json" --out "$tmp/again.html")" -eq 0 ] && cmp -s "$tmp/plan.html" "$tmp/again.html" \
  && ok || fail "grasp-report: $(cat "$tmp/err")"

# A URDF hand: the posed hand's links are drawn for each grasp (and grasp-report finds the
# hand file from the plan).
bin=$plan
[ "$(run "$meshes/ycb_009_gelatin_box.obj" --hand "$src/hands/franka_hand/hand.json" --top 3 -o "$tmp/hand.json" \
     --report "$tmp/hand.html")" -eq 0 ] && ok || fail "grasp-plan --report with a hand: $(cat "$tmp/err")"
check_report "$tmp/hand.html" "$tmp/hand.json" "gelatin box, Franka hand"
bin=$report
[ "$(run "$tmp/hand.json" --out "$tmp/hand-again.html")" -eq 0 ] && cmp -s "$tmp/hand.html" "$tmp/hand-again.html" \
  && ok || fail "grasp-report with a hand: $(cat "$tmp/err")"
# The Allegro's 16 joints shown in its fingers' order (index, middle, ring, thumb; each root
# to tip: joint_0.0 ... joint_15.0), not as JSON sorts them (joint_1.0, joint_10.0, ...).
bin=$plan
[ "$(run "$src/meshes/ycb_006_mustard_bottle.obj" --hand "$src/hands/allegro_right/hand.json" --top 2 \
     -o "$tmp/allegro.json" --report "$tmp/allegro.html")" -eq 0 ] && ok || fail "Allegro report: $(cat "$tmp/err")"
[ "$(jq -c '.hand.joint_order' "$tmp/allegro.json")" = "$(jq -nc '[range(16) | "joint_\(.).0"]')" ] && ok ||
  fail "Allegro joint order: $(jq -c '.hand.joint_order' "$tmp/allegro.json")"
check_report "$tmp/allegro.html" "$tmp/allegro.json" "mustard, Allegro"

# A broken page fails the check: corrupt the embedded mesh, or drop the viewer.
sed 's/"positions":"\([A-Za-z0-9+/]\{8\}\)/"positions":"!!!!\1/' "$tmp/plan.html" >"$tmp/broken.html"
st=$(selftest "$tmp/broken.html")
if [ -n "$st" ] && echo "$st" | jq -e '.ok == false and (.errors | length) > 0' >/dev/null; then ok; else fail "broken data passed: $st"; fi
awk '/^<script>\/\/ The grasp report.s viewer/ {skip = 1} skip && /<\/script>/ {skip = 0; next} !skip' \
  "$tmp/plan.html" >"$tmp/noviewer.html"
st=$(selftest "$tmp/noviewer.html")
[ "$st" = "pending" ] && ok || fail "page without its viewer passed: $st"

# Bad input: one line on stderr, exit 2, no file.
bin=$report
[ "$(run "$tmp/nope.json" --out "$tmp/x.html")" -eq 2 ] && grep -q "nope.json" "$tmp/err" && [ ! -e "$tmp/x.html" ] \
  && ok || fail "missing plan"
echo '{"status": "success"}' >"$tmp/notplan.json"
[ "$(run "$tmp/notplan.json" --out "$tmp/x.html")" -eq 2 ] && grep -q "not a plan: missing field" "$tmp/err" \
  && [ ! -e "$tmp/x.html" ] && ok || fail "not a plan: $(cat "$tmp/err")"
jq '.mesh.file = "gone.obj"' "$tmp/plan.json" >"$tmp/nomesh.json"
[ "$(run "$tmp/nomesh.json" --out "$tmp/x.html")" -eq 2 ] && grep -q "gone.obj: no such file" "$tmp/err" \
  && [ ! -e "$tmp/x.html" ] && ok || fail "missing mesh: $(cat "$tmp/err")"
bin=$plan
[ "$(run "$src/meshes/ycb_006_mustard_bottle.obj" --report "$tmp/missing/plan.html")" -eq 2 ] \
  && grep -q "does not exist" "$tmp/err" && ok || fail "--report into a missing directory: $(cat "$tmp/err")"
finish
