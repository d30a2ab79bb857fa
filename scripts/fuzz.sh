#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, ASan and UBSan in build-fuzz/, and
# runs each for FUZZ_SECONDS (default 60) on a copy of its seed corpus (tests/fuzz/corpus/).
# Any finding (crash, sanitizer report, leak, timeout, a NaN in an output) fails the run;
# the input that caused it is kept in build-fuzz/findings/. docs/bad-inputs.md has figures.
# Usage: scripts/fuzz.sh [TARGET ...]   (default: all three)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --fuzz
seconds=${FUZZ_SECONDS:-60}
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_grasp_json fuzz_hand_json fuzz_mesh_import)
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DGRASP_FUZZ=ON -DGRASP_BUILD_TESTS=OFF -DGRASP_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]}"
rm -rf build-fuzz/findings && mkdir -p build-fuzz/findings
export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$(pwd)/tests/lsan.supp"
for target in "${targets[@]}"; do
  corpus_name=${target#fuzz_}
  work=$(mktemp -d)
  cp -r "tests/fuzz/corpus/$corpus_name/." "$work/"
  echo "== $target: $seconds s from $(find "$work" -type f | wc -l) seed inputs"
  # -timeout: an input taking over 10 s is a hang; -max_len: meshes up to 16 KB.
  if ! "build-fuzz/tests/fuzz/$target" "$work" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=16384 -print_final_stats=1 -artifact_prefix="build-fuzz/findings/$target-" \
      >"build-fuzz/$target.log" 2>&1; then
    tail -n 40 "build-fuzz/$target.log"
    echo "fuzz: $target found a problem; the input is in build-fuzz/findings/" >&2
    rm -rf "$work"
    exit 1
  fi
  grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb" "build-fuzz/$target.log" || true
  echo "   corpus grew to $(find "$work" -type f | wc -l) inputs"
  rm -rf "$work"
done
