#!/usr/bin/env bash
# The C++ examples the docs show, built as a consumer builds them: the package installed from
# BUILD_DIR into a temporary prefix, each marked ```cpp block of the FILES compiled against it
# with find_package(grasp_planner) and run (tests/docs/run_doc_examples.py --cpp-prefix).
# Usage: doc_examples_cpp.sh BUILD_DIR SOURCE_DIR PYTHON FILE.md...
set -eu
build=$1
src=$2
python=$3
shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
"$python" "$src/tests/docs/run_doc_examples.py" --source "$src" --build "$build" --cpp-prefix "$tmp/prefix" "$@"
