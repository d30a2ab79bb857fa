#!/usr/bin/env bash
# ThreadSanitizer (clang 14) over the tests of concurrent use: host threads (std::thread)
# planning at once on shared and on separate objects and hands, each with OpenMP inside, and
# a plan cancelled from another thread (concurrent_plans_test), link meshes collided from two threads (clearance_test), and
# the object's tools built in parallel (object_model_test). OpenMP is clang's libomp with
# Archer (LLVM's OMPT tool that tells TSan about OpenMP's barriers, locks and tasks); without
# it TSan reports libomp's own synchronisation as races. No suppression file: any report fails
# the run. Builds in build-tsan/ (-O1, line tables).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --fuzz  # clang-14, its sanitizer runtimes, libomp-14-dev (Archer)
targets=(concurrent_plans_test clearance_test object_model_test)
cmake -S . -B build-tsan -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DGRASP_BUILD_BENCHMARKS=OFF -DGRASP_PYTHON=OFF >/dev/null
cmake --build build-tsan -j "$(nproc)" --target "${targets[@]}"
archer=/usr/lib/llvm-14/lib/libarcher.so
[ -f "$archer" ] || { echo "test-tsan: $archer is missing (libomp-14-dev)" >&2; exit 1; }
export OMP_TOOL_LIBRARIES=$archer ARCHER_OPTIONS=verbose=1
# ignore_noninstrumented_modules: Archer's documented setting; accesses inside the uninstrumented
# libraries (libomp itself, FCL, assimp, libstdc++) are not checked, ours are.
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 ignore_noninstrumented_modules=1"
for t in "${targets[@]}"; do
  echo "== $t under ThreadSanitizer"
  "build-tsan/tests/$t"
done
