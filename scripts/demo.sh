#!/usr/bin/env bash
# Quick start 1: install what is missing, build, and run the main job on a bundled mesh:
# the ten best three-finger grasps of the YCB mustard bottle, written to build/demo-plan.json.
# Installs only the tools' packages (install-deps.sh --tools) and builds only grasp-plan, in
# build/ without the tests, benchmarks and Python package; scripts/test.sh turns them on in
# the same build/ (scripts/build.sh) and installs the rest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --tools
cmake -S . -B "${BUILD_DIR:-build}" -DCMAKE_BUILD_TYPE=Release -DGRASP_BUILD_TESTS=OFF -DGRASP_BUILD_BENCHMARKS=OFF \
  -DGRASP_PYTHON=OFF >/dev/null
cmake --build "${BUILD_DIR:-build}" -j "$(nproc)" --target grasp-plan
"${BUILD_DIR:-build}"/apps/grasp-plan meshes/ycb_006_mustard_bottle.obj --output "${BUILD_DIR:-build}"/demo-plan.json
echo "Wrote ${BUILD_DIR:-build}/demo-plan.json (every grasp, both stiffness models, stats; see docs/grasp-plan.md)."
