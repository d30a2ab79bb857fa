# Sourced by the CLI test scripts: a temporary directory, pass/fail counters, and a runner.
# Set `bin` to the binary under test before calling run; end the script with finish.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
ok() { passed=$((passed + 1)); }
fail() { echo "FAIL $1"; failed=$((failed + 1)); }
# run ARGS...: runs $bin with stdout in $tmp/out and stderr in $tmp/err; prints the exit code.
run() { "$bin" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null; echo $?; }
# stable_rows RESULTS.json: grasp-bench's rows without stage times and peak memory (the
# columns that vary from run to run), for comparing runs.
stable_rows() { jq -c '[.rows[] | with_entries(select(.key | test("_seconds$|^peak_rss_mib$") | not))]' "$1"; }
finish() {
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
