#!/usr/bin/env bash
# Installs the Debian 12 packages this project builds with, skipping those present.
# Usage: scripts/install-deps.sh [--tools | --fuzz]
#   --tools: only what the libraries and the command-line tools build with (scripts/demo.sh:
#            no test, benchmark, Python, browser, MuJoCo or Slurm packages)
#   --fuzz:  everything, and clang and libFuzzer (scripts/fuzz.sh)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev          # Eigen 3.4: linear algebra (stability, geometry)
  libfcl-dev libccd-dev  # FCL 0.7 + libccd: collision checks (geometry, planner)
  libassimp-dev          # assimp 5.2: mesh import (geometry)
  libtinyobjloader-dev   # tinyobjloader 2.0: OBJ import in-process (geometry/obj_import.h)
  liburdfdom-dev         # urdfdom 3.0: URDF hands (planner/articulated_hand.cc)
  nlohmann-json3-dev     # JSON input and output (apps)
  libcli11-dev           # command-line flags (apps)
  libbullet-dev          # Bullet 3.24, double: the physics trials (stability/grasp_trial.h, grasp-sim)
)
[ "${1:-}" = "--tools" ] || packages+=(
  libtinyxml2-dev        # tinyxml2: the tests' own URDF walk (tests/planner/urdf_hand_test.cc)
  libgtest-dev libgmock-dev  # GoogleTest (tests)
  libbenchmark-dev       # Google Benchmark (bench)
  jq                     # JSON checks in the command-line tests (tests/apps/*.sh)
  python3-dev pybind11-dev python3-numpy  # the Python package grasp_planner (python/)
  python3-venv python3-pip python3-setuptools python3-wheel  # its `pip install .` (pyproject.toml, setup.py)
  python3-pytest         # its tests (python/tests)
  python3-open3d         # its Open3D example and test (python/examples/plan_open3d.py)
  chromium               # the HTML report's browser test (tests/apps/report_browser_test.sh)
  libmujoco-dev libbullet-extras-dev  # the other engines of the trials' engine choice (bench/engine_concavity.cc)
  slurm-wlm munge        # a one-node Slurm cluster for grasp-bench's job array (tests/apps/slurm_cluster_test.sh)
)
# OpenMP comes with g++ (libgomp), part of build-essential.
if [ "${1:-}" = "--fuzz" ]; then
  packages+=(
    clang-14               # the libFuzzer targets (tests/fuzz) are built with clang
    libclang-rt-14-dev     # libFuzzer and clang's sanitizer runtimes
    libomp-14-dev          # OpenMP for clang (the planner library)
  )
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "install-deps: installing ${missing[*]}" >&2
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
