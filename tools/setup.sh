#!/usr/bin/env bash
# Installs from Debian's packages whatever the build, tests and demo need, then configures and builds.
# Usage: tools/setup.sh [BUILD_DIR]   (run as root on Debian 12; a no-op install when all is present)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"

packages=(
  cmake g++ pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslang-dev glslang-tools spirv-tools
  libglfw3-dev libglm-dev
  libopenvdb-dev libnanovdb-dev libboost-dev libimath-dev libtbb-dev libblosc-dev zlib1g-dev
  libtinygltf-dev libimgui-dev nlohmann-json3-dev libstb-dev
  libgtest-dev xvfb xauth
  clang libclang-rt-14-dev
  python3 python3-matplotlib
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)"
