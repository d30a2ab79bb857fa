#!/usr/bin/env bash
# CI's smoke bench: grasp-bench on three meshes with a small budget and the baseline, checking
# the output's shape and values (not times, which the shared machines make noisy). With 1000
# candidates the apple (convex) has grasps but none stable without friction: no_stable_grasp.
# Usage: bench/grasp_bench_smoke.sh   (from the project root, after scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '%s\n' ycb_006_mustard_bottle.obj ycb_013_apple.obj ycb_024_bowl.obj >"$out/list.txt"
cp meshes/ycb_006_mustard_bottle.obj "$out/"
cp ../shared/meshes/ycb_013_apple.obj ../shared/meshes/ycb_024_bowl.obj "$out/"
build/apps/grasp-bench "$out/list.txt" --candidates 1000 --top 3 --baseline --quiet \
  --out "$out/smoke.csv" --json "$out/smoke.json"
columns=$(head -n 1 "$out/smoke.csv" | tr ',' '\n' | wc -l)
jq -e --argjson columns "$columns" '
  .complete and (.rows | length) == 3 and ([.rows[] | keys | length] | unique) == [$columns]
  and ([.rows[].status] == ["success", "no_stable_grasp", "success"])
  and ([.rows[] | .triangles > 10000 and .grasps == 3
        and .equilibrium_kept == 1000 and .candidates_generated >= .equilibrium_kept
        and .stable_with_or_without_friction <= .equilibrium_kept
        and .sites_usable <= .sites_sampled and (.best_ranking_value | type) == "number"
        and ([.load_seconds, .bvh_seconds, .prepare_seconds, .sites_seconds, .generate_seconds,
              .rank_seconds, .analyse_seconds, .plan_seconds, .total_seconds] | all(. > 0))
        and .peak_rss_mib > 5 and .peak_rss_mib < 1024] | all)
  and .summary.meshes == 3 and .summary.totals.total_over_load_and_bvh > 0' "$out/smoke.json" >/dev/null \
  || { echo "grasp-bench smoke: unexpected output:" >&2; jq -c '.rows[] | {file, status, message}' "$out/smoke.json" >&2; exit 1; }
echo "grasp-bench smoke: 3 meshes, $columns columns, as expected"
