#!/usr/bin/env bash
# Re-measures figures the docs quote, with the date and the machine, each beside the doc and
# the words that quote it (issue 37, "one source for every quoted figure"). The examples the
# docs show as output are checked by the suite instead (ctest doc_examples); this script is
# for figures that are measurements (times, memory, maxima), which no test can pin.
# Not yet every such figure: the ones it covers are listed below; BENCHMARKS.md's own
# sections give the command for each of theirs.
# Usage: bench/doc_figures.sh [BUILD_DIR]   (default build/; run on a quiet machine)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
plan="$build/apps/grasp-plan"
shared=../shared/meshes
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "date: $(date -u +%FT%TZ)"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo

# docs/grasp-plan.md, "The force distribution": the largest normal tilt over the top 10.
for mesh in ycb_006_mustard_bottle ycb_003_cracker_box; do
  "$plan" "$shared/$mesh.obj" -q -o "$tmp/$mesh.json" >/dev/null
  printf 'docs/grasp-plan.md "normal_tilt_deg ... at most": %s %.2f deg\n' "$mesh" \
    "$(jq '[.grasps[].normal_tilt_deg[]] | max' "$tmp/$mesh.json")"
done

# docs/bad-inputs.md (1M-triangle memory and --time-limit), docs/grasp-plan.md (the prepare
# stage at 1M triangles), docs/grasp-bench.md (KiB per triangle): the bundled bottle
# subdivided 3 times.
"$build/tests/subdivide-mesh" meshes/ycb_006_mustard_bottle.obj "$tmp/big.obj" 3 >/dev/null
triangles=$(grep -c '^f ' "$tmp/big.obj")
/usr/bin/time -v "$plan" "$tmp/big.obj" -q -o "$tmp/big.json" >/dev/null 2>"$tmp/time"
rss_kib=$(awk -F: '/Maximum resident/ {gsub(/ /, "", $2); print $2}' "$tmp/time")
wall=$(awk '/Elapsed \(wall clock\)/ {print $NF}' "$tmp/time")
echo "docs/bad-inputs.md \"a 1M-triangle mesh: memory\": $triangles triangles, peak $((rss_kib / 1024)) MiB," \
  "$(awk -v k="$rss_kib" -v t="$triangles" 'BEGIN {printf "%.2f", k / t}') KiB per triangle (also docs/grasp-bench.md)"
echo "docs/bad-inputs.md \"without it the run takes\": $wall (m:ss)"
printf 'docs/grasp-plan.md "the prepare stage, which takes": %.2f s\n' "$(jq .stats.seconds.prepare "$tmp/big.json")"
/usr/bin/time -v "$plan" "$tmp/big.obj" -q --time-limit 1 -o "$tmp/big1.json" >/dev/null 2>"$tmp/time1" || true
echo "docs/bad-inputs.md \"--time-limit 1 ... ends after\": $(awk '/Elapsed \(wall clock\)/ {print $NF}' "$tmp/time1") (m:ss)"

# README.md, grasp-sim's example: the seconds column of the mug's first two grasps.
"$plan" "$shared/ycb_025_mug.obj" -q -o "$tmp/mug.json" >/dev/null
"$build/apps/grasp-sim" "$tmp/mug.json" --mass 0.05 --top 2 | awk '$1 == "grasps" {print "README.md grasp-sim example: rank " $2 ", " $4 ", " $5 " s"}'

# docs/hands.md, step 2 and "Limits": the hands run of BENCHMARKS.md (bench/hand_bench.sh, the
# 36 YCB scans with each bundled hand and the fingertip-only plan beside it; about 4 minutes).
PLAN="$plan" bench/hand_bench.sh "$tmp/hands" >/dev/null 2>&1
/usr/bin/env python3 - "$tmp/hands" <<'PY'
import glob, json, os, statistics, sys
out = sys.argv[1]
for hand in ["allegro_right", "barrett_bh282", "robotiq_3f", "franka_hand"]:
    plans = sorted(glob.glob(os.path.join(out, "*__%s.json" % hand)))
    ten = sets = unreachable = 0
    generate, ratios = [], []
    for path in plans:
        plan = json.load(open(path))
        tips = json.load(open(path[:-len(".json")] + ".tips.json"))
        ten += len(plan["recommended"]) >= 10
        sets += plan["stats"].get("hand_proposals", {}).get("sets", 0)
        for key in ("candidates_rejected", "frictional_candidates_rejected"):  # both lists
            unreachable += plan["stats"].get(key, {}).get("hand_unreachable", 0)
        generate.append(plan["stats"]["seconds"]["generate"])
        ratios.append(plan["stats"]["seconds"]["total"] / tips["stats"]["seconds"]["total"])
    print('docs/hands.md "Limits" and step 2: %s: %d of %d meshes with >= 10 recommended, %d palm_pose sets, '
          '%d posings unreachable, generate stage median %.2f s, plan / fingertip-only median %.2fx'
          % (hand, ten, len(plans), sets, unreachable, statistics.median(generate), statistics.median(ratios)))
PY
