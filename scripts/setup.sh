#!/usr/bin/env bash
# Installs every Debian 12 package this project needs to build, test and draw figures.
# Idempotent: packages already present are left alone. Must run as root.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang-format
  file               # cpack -G DEB: dpkg-shlibdeps finds the run-time packages with it
  libmujoco-dev libqhull-dev   # self-model physics (its CMake package names qhull headers)
  libode-dev         # simulated robot physics
  libsvm-dev         # transferability regression
  libtbb-dev         # threads
  libeigen3-dev      # linear algebra of the Gaussian-process regressor (src/regression)
  libopenmpi-dev openmpi-bin   # cluster campaigns
  nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libegl-dev libegl1 libegl-mesa0 libgl-dev libopengl-dev libgl1-mesa-dri   # offscreen rendering (EGL, Mesa; CMake's FindOpenGL wants GLVND's libOpenGL)
  ffmpeg             # video and picture files of rendered trials
  python3 python3-matplotlib python3-scipy   # figures, statistics cross-checks
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest   # the Python module, its tests
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages are installed."
  exit 0
fi

cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: these packages are missing: ${missing[*]}" >&2
  echo "setup: run this script as root, or run yourself:  apt-get update && $cmd" >&2
  exit 1
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
$cmd
