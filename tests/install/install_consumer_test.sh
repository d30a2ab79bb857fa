#!/usr/bin/env bash
# Installs the package from BUILD_DIR into a temporary prefix, builds tests/install/consumer
# against it with find_package(grasp_planner), and runs it.
# Usage: install_consumer_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
test -f "$tmp/prefix/lib/cmake/grasp_planner/grasp_plannerConfig.cmake"
test -f "$tmp/prefix/include/grasp_planner/planner/grasp_planner.h"
test -f "$tmp/prefix/include/grasp_planner/apps/plan_json.h"
test ! -e "$tmp/prefix/include/planner"  # nothing at the top level of include/
cmake -S "$src/tests/install/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >"$tmp/configure.log"
cmake --build "$tmp/consumer" >"$tmp/build.log"
"$tmp/consumer/consumer"
