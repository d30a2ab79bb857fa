#!/usr/bin/env bash
# `pip install .` as a Python user runs it (issue 34): offline, with Debian's pip, setuptools
# and wheel, into a fresh venv made with --system-site-packages (Debian's numpy). The
# installed package imports from the venv, not from the build tree; it plans the bundled
# mesh to the JSON grasp-plan writes (stage seconds apart); `pip uninstall` removes it.
# GRASP_BUILD_DIR points setup.py at the suite's configured build tree, so the extension is
# not compiled a second time (a fresh `pip install .` compiles its own tree: docs/python.md).
# Usage: pip_install_test.sh SOURCE_DIR BUILD_DIR GRASP_PLAN
set -u
# shellcheck source=tests/apps/cli_harness.sh
source "$1/tests/apps/cli_harness.sh"
src=$1
build=$2
bin=$3
/usr/bin/python3 -m venv --system-site-packages "$tmp/venv" || { echo "FAIL venv"; exit 1; }
py=$tmp/venv/bin/python
if GRASP_BUILD_DIR=$build "$py" -m pip install --no-build-isolation --no-index --no-cache-dir -q "$src" \
     >"$tmp/pip.log" 2>&1; then
  ok
else
  fail "pip install: $(tail -5 "$tmp/pip.log")"
fi
# From a directory outside the source and build trees, without PYTHONPATH.
cd "$tmp" || exit 1
where=$(env -u PYTHONPATH "$py" -c 'import grasp_planner, os; print(os.path.dirname(grasp_planner._core.__file__))')
case "$where" in
  "$tmp/venv/lib/"*/site-packages/grasp_planner) ok ;;
  *) fail "imported from $where, not the venv" ;;
esac
mesh=$src/meshes/ycb_006_mustard_bottle.obj
[ "$(run "$mesh" --top 3 --threads 2 -o "$tmp/cli.json")" -eq 0 ] && ok || fail "grasp-plan: $(cat "$tmp/err")"
env -u PYTHONPATH "$py" - "$mesh" "$tmp/py.json" <<'PY' >"$tmp/py.log" 2>&1 || fail "python plan: $(cat "$tmp/py.log")"
import sys
import grasp_planner as gp
plan = gp.plan(gp.load_mesh(sys.argv[1]), gp.Hand(), top=3, threads=2)
plan.save(sys.argv[2])
PY
strip='del(.stats.seconds)'
if [ -s "$tmp/py.json" ] && [ "$(jq -S "$strip" "$tmp/py.json")" = "$(jq -S "$strip" "$tmp/cli.json")" ] \
   && jq -e '.status == "success" and (.grasps | length) == 3' "$tmp/py.json" >/dev/null; then
  ok
else
  fail "the installed package's plan differs from grasp-plan's"
fi
if "$py" -m pip uninstall -y -q grasp-planner >"$tmp/pip.log" 2>&1 \
   && ! env -u PYTHONPATH "$py" -c 'import grasp_planner' 2>/dev/null \
   && [ -z "$(find "$tmp/venv" -name 'grasp_planner*' -print -quit)" ]; then
  ok
else
  fail "pip uninstall left it: $(cat "$tmp/pip.log") $(find "$tmp/venv" -name 'grasp_planner*')"
fi
finish
