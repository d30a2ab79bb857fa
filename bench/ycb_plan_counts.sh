#!/usr/bin/env bash
# grasp-plan over every YCB mesh in ../shared/meshes for 3 and 4 fingers with the default
# budget and --top 50: a markdown table of the distinct collision-free equilibrium grasps
# returned (each re-checked as placed), candidates ranked, frictionless-stable candidates,
# and wall time. Usage: bench/ycb_plan_counts.sh [GRASP_PLAN] [MESH_DIR]
set -euo pipefail
plan=${1:-build/apps/grasp-plan}
dir=${2:-../shared/meshes}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| mesh | 3 fingers: grasps | ranked | stable | s | 4 fingers: grasps | ranked | stable | s |"
echo "|---|---|---|---|---|---|---|---|---|"
for mesh in "$dir"/ycb_*.obj; do
  row="| $(basename "$mesh" .obj)"
  for f in 3 4; do
    start=$(date +%s.%N)
    "$plan" "$mesh" --fingers "$f" --top 50 -q -o "$tmp/p.json" >/dev/null 2>"$tmp/err" || true
    end=$(date +%s.%N)
    row="$row | $(jq -r '"\(.grasps | length) | \(.stats.candidates_ranked) | \(.stats.candidates_stable)"' "$tmp/p.json") | $(printf '%.2f' "$(echo "$end - $start" | bc)")"
  done
  echo "$row |"
done
