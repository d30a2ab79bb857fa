#!/usr/bin/env bash
# CLI contract of grasp-inspect: reports, warnings on stderr, exit code 2 for bad input.
# Usage: grasp_inspect_cli_test.sh BINARY MESH_DIR
set -u
# shellcheck source=tests/apps/cli_harness.sh
source "$(dirname "$0")/cli_harness.sh"
bin=$1
meshes=$2

[ "$(run "$meshes/ycb_025_mug.obj")" -eq 0 ] && grep -q "watertight: yes" "$tmp/out" && [ ! -s "$tmp/err" ] \
  && ok || fail "mug report"
[ "$(run "$meshes/ycb_025_mug.obj" --json)" -eq 0 ] && grep -q '"watertight": true' "$tmp/out" \
  && grep -q '"volume": 0.000138' "$tmp/out" && ok || fail "mug json"
[ "$(run "$meshes/ref_stanford_bunny.obj")" -eq 0 ] && grep -q "warning: open mesh: 223 boundary edges" "$tmp/err" \
  && grep -q "volume: undefined" "$tmp/out" && ok || fail "bunny warning"
[ "$(run "$meshes/ycb_025_mug.obj" --units cm)" -eq 0 ] && grep -q "scale to metres 0.01" "$tmp/out" \
  && ok || fail "units cm"
[ "$(run "$meshes/ycb_025_mug.obj" --scale 1000)" -eq 0 ] && grep -q "units that give a graspable size: " "$tmp/err" \
  && ok || fail "size warning"

# --curvature-at: one row per point in order, with a header; the side of the can faces out
# with k1 ≈ 1/r around it; a point above the lid projects onto the (ringed) lid, facing up.
printf 'x,y,z\n0.05,0.084,0.05\n\n-0.009,0.084,0.2\n' >"$tmp/points.csv"
if [ "$(run "$meshes/ycb_005_tomato_soup_can.obj" --curvature-at "$tmp/points.csv")" -eq 0 ] \
   && [ "$(head -1 "$tmp/out")" = "x,y,z,nx,ny,nz,k1,k2,d1x,d1y,d1z,near_crease" ] && [ "$(wc -l <"$tmp/out")" -eq 3 ] \
   && awk -F, 'NR == 2 { exit !($4 > 0.95 && $7 > 20 && $7 < 40 && $12 == 0) }' "$tmp/out" \
   && awk -F, 'NR == 3 { exit !($6 > 0.5) }' "$tmp/out"; then  # faces up: the lid is ringed
  ok
else
  fail "curvature-at: $(cat "$tmp/out" "$tmp/err")"
fi
printf '0.1,0.2\n' >"$tmp/short.csv"
printf '0.1,0.2,nan\n' >"$tmp/nan.csv"
for c in "short.csv|short.csv:1: expected three finite numbers" "nan.csv|nan.csv:1: expected three finite numbers" \
         "absent.csv|absent.csv: cannot open"; do
  if [ "$(run "$meshes/ycb_005_tomato_soup_can.obj" --curvature-at "$tmp/${c%%|*}")" -eq 2 ] && grep -q -- "${c#*|}" "$tmp/err" \
     && [ ! -s "$tmp/out" ]; then ok; else fail "points ${c%%|*}: $(cat "$tmp/err")"; fi
done

printf 'v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n' >"$tmp/nan.obj"
printf 'v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$tmp/overflow.obj"
printf 'solid x\n facet normal 0 0 1\n' >"$tmp/broken.stl"
printf 'v 0 0 0\nv 1 0 0\nl 1 2\n' >"$tmp/lines.obj"
: >"$tmp/empty.ply"
for c in "nope.obj|no such file" "$tmp|is a directory" "$tmp/broken.stl|broken.stl: " "$tmp/lines.obj|no triangles" \
         "$tmp/empty.ply|is empty" "$tmp/nan.obj|vertex 0 has a non-finite coordinate" \
         "$tmp/overflow.obj|vertex 0 has a non-finite coordinate"; do
  target=${c%%|*}
  pattern=${c#*|}
  [ "$target" = nope.obj ] && target=$tmp/nope.obj
  if [ "$(run "$target")" -eq 2 ] && grep -q -- "$pattern" "$tmp/err" && [ ! -s "$tmp/out" ]; then
    ok
  else
    fail "bad file $target: $(cat "$tmp/err")"
  fi
done
for args in "--units km" "--units mm --scale 2" "--scale -1" "--frobnicate"; do
  # shellcheck disable=SC2086
  if [ "$(run "$meshes/ycb_025_mug.obj" $args)" -eq 2 ] && [ ! -s "$tmp/out" ]; then ok; else fail "flags $args"; fi
done
finish
