#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, ASan and UBSan in build-fuzz/, and
# runs each for FUZZ_SECONDS (default 60) on a copy of its seed corpus (tests/fuzz/corpus/).
# Any finding (crash, sanitizer report, leak, timeout, a NaN in an output) fails the run;
# the input that caused it is kept in build-fuzz/findings/. docs/bad-inputs.md has figures.
# Usage: scripts/fuzz.sh [--long] [TARGET ...]   (default: all five)
#   --long: a campaign: each target in turn (one core each, so other work can go on) for
#   FUZZ_SECONDS (default 1800), on a corpus kept between campaigns in
#   build-fuzz/corpus-long/TARGET (started from the seed corpus); each target's figures are
#   appended to build-fuzz/campaigns.log. Without it, the short run CI makes: side by side,
#   60 s each, on a throwaway copy of the seeds.
set -euo pipefail
cd "$(dirname "$0")/.."
long=0
if [ "${1:-}" = "--long" ]; then long=1; shift; fi
scripts/install-deps.sh --fuzz
if [ $long -eq 1 ]; then seconds=${FUZZ_SECONDS:-1800}; else seconds=${FUZZ_SECONDS:-60}; fi
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_grasp_json fuzz_hand_json fuzz_mesh_import fuzz_plan_json fuzz_urdf_hand)
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DGRASP_FUZZ=ON -DGRASP_BUILD_TESTS=OFF -DGRASP_BUILD_BENCHMARKS=OFF -DGRASP_PYTHON=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]}"
rm -rf build-fuzz/findings && mkdir -p build-fuzz/findings
export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$(pwd)/tests/lsan.supp"
# The targets run side by side (each fuzzer is one process), so the wall time is about
# FUZZ_SECONDS however many there are.
run_target() {  # run_target TARGET: exit status of the fuzzer, log in build-fuzz/TARGET.log
  local target=$1 work
  if [ $long -eq 1 ]; then
    work="build-fuzz/corpus-long/$target"
    mkdir -p "$work"
  else
    work=$(mktemp -d)
  fi
  cp -r "tests/fuzz/corpus/${target#fuzz_}/." "$work/"
  # -timeout: an input taking over 10 s is a hang; -max_len: meshes up to 16 KB, a hand
  # file and its URDF up to 32 KB (the Allegro hand's are 21 KB), a plan up to 64 KB (the
  # seeds, one or two grasps per list, are 9-29 KB).
  local status=0 max_len=16384
  [ "$target" = fuzz_urdf_hand ] && max_len=32768
  [ "$target" = fuzz_plan_json ] && max_len=65536
  "build-fuzz/tests/fuzz/$target" "$work" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len="$max_len" -print_final_stats=1 -artifact_prefix="build-fuzz/findings/$target-" \
    >"build-fuzz/$target.log" 2>&1 || status=$?
  echo "$(find "$work" -type f | wc -l)" >"build-fuzz/$target.corpus"
  [ $long -eq 1 ] || rm -rf "$work"
  return $status
}
if [ $long -eq 1 ]; then
  failed=0
  for target in "${targets[@]}"; do
    echo "== $target: $seconds s (campaign), corpus build-fuzz/corpus-long/$target"
    status=0
    run_target "$target" || status=$?
    {
      echo "$(date -u +%FT%TZ) $target $seconds s status $status"
      grep -E '^#[0-9]+' "build-fuzz/$target.log" | tail -n 1
      grep -E 'stat::number_of_executed_units|stat::peak_rss_mb' "build-fuzz/$target.log"
      echo "corpus: $(cat "build-fuzz/$target.corpus") inputs"
    } | tee -a build-fuzz/campaigns.log
    if [ $status -ne 0 ]; then
      tail -n 40 "build-fuzz/$target.log"
      echo "fuzz: $target found a problem; the input is in build-fuzz/findings/" >&2
      failed=1
    fi
  done
  exit $failed
fi
pids=()
for target in "${targets[@]}"; do
  echo "== $target: $seconds s from $(find "tests/fuzz/corpus/${target#fuzz_}" -type f | wc -l) seed inputs"
  run_target "$target" &
  pids+=($!)
done
failed=0
for i in "${!targets[@]}"; do
  target=${targets[$i]}
  if wait "${pids[$i]}"; then
    echo "$target: $(grep -E '^#[0-9]+.*DONE' "build-fuzz/$target.log" | tail -n 1)"
    echo "   $(grep stat::number_of_executed_units "build-fuzz/$target.log" | tail -n 1); corpus grew to $(cat "build-fuzz/$target.corpus") inputs"
  else
    tail -n 40 "build-fuzz/$target.log"
    echo "fuzz: $target found a problem; the input is in build-fuzz/findings/" >&2
    failed=1
  fi
done
exit $failed
