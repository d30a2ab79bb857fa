#!/usr/bin/env bash
# Configures and builds the project in build/ (Release unless BUILD_TYPE is set): every
# target, the tests, benchmarks and Python package included (set explicitly, so that a
# build/ that scripts/demo.sh configured without them gets them back).
# Usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" -DGRASP_BUILD_TESTS=ON \
  -DGRASP_BUILD_BENCHMARKS=ON -DGRASP_PYTHON=ON "$@" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
