#!/usr/bin/env bash
# CLI contract of grasp-inspect: reports, warnings on stderr, exit code 2 for bad input.
# Usage: grasp_inspect_cli_test.sh BINARY MESH_DIR
set -u
bin=$1
meshes=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0
fail() { echo "FAIL $1"; failed=$((failed + 1)); }
run() { "$bin" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null; echo $?; }

[ "$(run "$meshes/ycb_025_mug.obj")" -eq 0 ] && grep -q "watertight: yes" "$tmp/out" && [ ! -s "$tmp/err" ] \
  && passed=$((passed + 1)) || fail "mug report"
[ "$(run "$meshes/ycb_025_mug.obj" --json)" -eq 0 ] && grep -q '"watertight": true' "$tmp/out" \
  && grep -q '"volume": 0.000138' "$tmp/out" && passed=$((passed + 1)) || fail "mug json"
[ "$(run "$meshes/ref_stanford_bunny.obj")" -eq 0 ] && grep -q "warning: open mesh: 223 boundary edges" "$tmp/err" \
  && grep -q "volume: undefined" "$tmp/out" && passed=$((passed + 1)) || fail "bunny warning"
[ "$(run "$meshes/ycb_025_mug.obj" --units cm)" -eq 0 ] && grep -q "scale to metres 0.01" "$tmp/out" \
  && passed=$((passed + 1)) || fail "units cm"
[ "$(run "$meshes/ycb_025_mug.obj" --scale 1000)" -eq 0 ] && grep -q "load it with units mm" "$tmp/err" \
  && passed=$((passed + 1)) || fail "size warning"

printf 'solid x\n facet normal 0 0 1\n' >"$tmp/broken.stl"
printf 'v 0 0 0\nv 1 0 0\nl 1 2\n' >"$tmp/lines.obj"
: >"$tmp/empty.ply"
for c in "nope.obj|no such file" "$tmp|is a directory" "$tmp/broken.stl|broken.stl: " "$tmp/lines.obj|no triangles" \
         "$tmp/empty.ply|is empty"; do
  target=${c%%|*}
  pattern=${c#*|}
  [ "$target" = nope.obj ] && target=$tmp/nope.obj
  if [ "$(run "$target")" -eq 2 ] && grep -q -- "$pattern" "$tmp/err" && [ ! -s "$tmp/out" ]; then
    passed=$((passed + 1))
  else
    fail "bad file $target: $(cat "$tmp/err")"
  fi
done
for args in "--units km" "--units mm --scale 2" "--scale -1" "--frobnicate"; do
  # shellcheck disable=SC2086
  if [ "$(run "$meshes/ycb_025_mug.obj" $args)" -eq 2 ] && [ ! -s "$tmp/out" ]; then passed=$((passed + 1)); else fail "flags $args"; fi
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
