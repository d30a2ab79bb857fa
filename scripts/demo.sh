#!/usr/bin/env bash
# Quick start 1: install what is missing, build, and run the main job on a bundled input.
# Until the planner lands, the main job is the stability analysis of the seed's Grasp II.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/apps/grasp-stability examples/grasps/seed_grasp_II.json
