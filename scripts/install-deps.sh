#!/usr/bin/env bash
# Installs the Debian 12 packages MarkerLab builds with, only those that are missing.
set -euo pipefail
packages=(cmake ninja-build g++ pkg-config libeigen3-dev libopenmesh-dev nlohmann-json3-dev
          libgtest-dev libgmock-dev libbenchmark-dev
          # the desktop front end (Qt 6 + VTK) and its tests under a virtual X server
          qt6-base-dev libqt6opengl6-dev qt6-charts-dev qt6-svg-dev libvtk9-dev
          xvfb xauth libgl1-mesa-dri poppler-utils
          # the fuzz stage of .ci/run: clang, and libFuzzer with the sanitizer runtimes
          # (libclang_rt.fuzzer-x86_64.a is in libclang-rt-14-dev, only a recommendation of
          # clang-14, which --no-install-recommends leaves out)
          clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
