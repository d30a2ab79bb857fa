#!/usr/bin/env bash
# Quick start 1: install what is missing, build, and run the main job on a bundled mesh:
# the ten best three-finger grasps of the YCB mustard bottle, written to build/demo-plan.json.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/apps/grasp-plan meshes/ycb_006_mustard_bottle.obj --output build/demo-plan.json
echo "Wrote build/demo-plan.json (every grasp, both stiffness models, stats; see docs/grasp-plan.md)."
