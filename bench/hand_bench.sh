#!/usr/bin/env bash
# The hands run of BENCHMARKS.md ("Real hands"): grasp-plan over the 36 YCB scans for each
# bundled hand, and in the same run the fingertip-only plan of the same mesh (ideal
# fingertips with the hand's finger count and tip radius), both with --top 20. Writes one
# plan JSON per (mesh, hand) to OUT_DIR (default build/hand-bench) and prints the summary of
# bench/hand_bench_summary.py.
# Usage: bench/hand_bench.sh [OUT_DIR]   (from the project root, after scripts/build.sh)
# Environment: HANDS="allegro_right ..." runs only those hands; FRICTION=MU gives both
# plans of each mesh that friction coefficient (grasp-plan --friction) in place of the hand
# file's; TOP=K plans --top K instead of 20 (issue 32's throughput is at --top 100); TABLE=1
# plans both on a table under the mesh as it rests: a YCB scan's frame is the turntable's, z up
# (each object was scanned standing on it), so the table is the plane z = the lowest vertex's z
# less 1 nm (so that no vertex lies on the plane itself). PLAN=BINARY runs another grasp-plan
# (a build of an earlier commit, for a before/after pair).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/hand-bench}
mkdir -p "$out"
plan=${PLAN:-build/apps/grasp-plan}
for mesh in ../shared/meshes/ycb_*.obj; do
  name=$(basename "$mesh" .obj)
  table=()
  [ -n "${TABLE:-}" ] && table=(--table "$(awk '$1 == "v" && (min == "" || $4 < min) { min = $4 } END { printf "%.17g", min - 1e-9 }' "$mesh")")
  for hand in ${HANDS:-allegro_right barrett_bh282 robotiq_3f franka_hand}; do
    fingers=$(jq '.fingers | length' "hands/$hand/hand.json")
    radius=$(jq '.fingers[0].sphere.radius // ((.fingers[0].pad.extent | min) / 4)' "hands/$hand/hand.json")
    friction=${FRICTION:-$(jq '.friction // empty' "hands/$hand/hand.json")}
    # exit 3 (no stable grasp) is an outcome here, not a failure
    $plan "$mesh" --hand "hands/$hand/hand.json" ${FRICTION:+--friction "$FRICTION"} --top "${TOP:-20}" --threads 2 "${table[@]}" \
      -o "$out/${name}__$hand.json" >/dev/null || true
    $plan "$mesh" --fingers "$fingers" --tip-radius "$radius" ${friction:+--friction "$friction"} --top "${TOP:-20}" --threads 2 "${table[@]}" \
      -o "$out/${name}__$hand.tips.json" >/dev/null || true
  done
done
/usr/bin/env python3 bench/hand_bench_summary.py "$out"
