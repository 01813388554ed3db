#!/usr/bin/env bash
# Installs the Debian 12 packages brickvox builds, tests and runs with (idempotent; needs root or sudo).
# clang + libclang-rt-14-dev (libFuzzer and the sanitizer runtimes; only a Recommends of clang) build fuzz/.
set -euo pipefail
pkgs=(
  build-essential cmake pkg-config git ca-certificates
  libgtest-dev libbenchmark-dev
  libvulkan-dev mesa-vulkan-drivers vulkan-tools vulkan-validationlayers
  glslang-tools glslang-dev spirv-tools
  libglm-dev libtinygltf-dev libopenvdb-dev libboost-iostreams-dev zlib1g-dev libosd-dev
  libstb-dev libembree-dev libglfw3-dev
  xvfb xauth imagemagick
  clang libclang-rt-14-dev
)
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "all ${#pkgs[@]} packages already installed"
  exit 0
fi
echo "installing: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq "${missing[@]}"
