#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/ and
# runs it; any finding fails the run. Optimised: at -O0 Eigen makes the numerical-Hessian
# oracles take minutes instead of seconds. -O1 with line tables only (-g1) still gives
# file:line in every report; against -O2 -g it cut the whole of .ci/run from 15.5 to
# 11.4 minutes on the 2-core machine (clean clone, 2026-12-13).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
BUILD_DIR=build-asan BUILD_TYPE=RelWithDebInfo scripts/build.sh \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DGRASP_BUILD_BENCHMARKS=OFF -DGRASP_PYTHON=OFF -DGRASP_WERROR=ON
# doc_examples runs the docs' commands on the tools, as scripts/test.sh already does; it tests
# the docs, not the code, so it is left out here.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$(pwd)/tests/lsan.supp" \
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -E 'install_consumer|report_browser|doc_examples|robotiq_3f|slurm_cluster|OutputIsTheSameForOneAndTwoThreads|TheFirstGraspsDoNotDependOnTopK|FiguresDependOnNeitherThreadsNorTopK|RollingMatchesIntegratedPureRolling|HostThreadsSharingOneUrdfHandAndObject|FindsFiftyGraspsOnYcbMeshes'
# Left out, all covered by the Release run of scripts/test.sh:
# - install_consumer links an uninstrumented consumer against these instrumented libraries;
# - report_browser is a browser's test of the page (grasp_plan_cli writes a report under
#   the sanitizers, so the writer is still checked here);
# - slurm_cluster tests the job script and the scheduler's faults; the grasp-bench it runs is
#   checked under the sanitizers by grasp_bench_cli (resume after kill -9 and SIGINT, shards);
# - three kinds of test whose question is not memory: OutputIsTheSameForOneAndTwoThreads
#   (determinism; scripts/test-tsan.sh runs the threads under ThreadSanitizer), the top-k
#   prefix property (of the plans and of their robustness samples), and the two
#   RollingMatchesIntegratedPureRolling oracles (about 100 s here, thousands of evaluations
#   of the same H^r code the other stability tests run under the sanitizers);
# - the Robotiq gripper's grasp re-check took 308 s here against 15 s in Release (its many
#   failed reaches), a third of this run; the other three hands' re-checks run the same
#   posing code (pads: the Franka hand; couplings: the Barrett hand).
# - two more whose question is not memory, the slowest left (issue 34; the 2026-12-24 CI run:
#   58 and 32 s of a 434 s ctest): HostThreadsSharingOneUrdfHandAndObject asks that host
#   threads sharing a URDF hand get the sequential results (scripts/test-tsan.sh runs it under
#   ThreadSanitizer; the other ConcurrentPlansTest cases and every URDF hand test run here),
#   and FindsFiftyGraspsOnYcbMeshes asks how many grasps three YCB scans yield (the same
#   planning the other GraspPlannerTest cases run here on YCB scans).
