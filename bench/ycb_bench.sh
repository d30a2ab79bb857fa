#!/usr/bin/env bash
# The full YCB run of BENCHMARKS.md: grasp-bench over the 36 YCB scans in ../shared/meshes
# for 3 and 4 fingers with the default hand and budget, each mesh also timed against its
# baseline (assimp load + FCL BVH build, --baseline), and the 3-finger run on 1 and on 2
# threads. Prints each run's summary; results in OUT_DIR (default build/ycb-bench).
# Usage: bench/ycb_bench.sh [OUT_DIR]   (from the project root, after scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/ycb-bench}
mkdir -p "$out"
for fingers in 3 4; do
  for threads in 2 1; do
    [ "$fingers" -eq 4 ] && [ "$threads" -eq 1 ] && continue
    name=f${fingers}_t${threads}
    echo "== $fingers fingers, $threads thread(s)"
    build/apps/grasp-bench ../shared/meshes --include 'ycb_*' --fingers "$fingers" --threads "$threads" --baseline \
      --out "$out/$name.csv" --json "$out/$name.json" --overwrite
  done
done
