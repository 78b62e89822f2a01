#!/usr/bin/env bash
# Installs the Debian 12 packages wrinkle needs to build, run and test. Does nothing when all are there.
# Usage: tools/setup-debian12.sh   (as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake pkg-config ninja-build
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-validationlayers-dev vulkan-tools
  glslang-dev glslang-tools spirv-tools
  libglm-dev libtinygltf-dev nlohmann-json3-dev libmeshoptimizer-dev libpng-dev libjpeg62-turbo-dev libopenimageio-dev openimageio-tools
  libcli11-dev libfmt-dev libgtest-dev
  libglfw3-dev libimgui-dev libxcb1-dev libxcb-shm0-dev xvfb x11-apps xdotool netpbm python3-openimageio python3-numpy
  chromium
  python3  # test inputs (tests/data/*/make_*.py, tests/support/pack_glb.py) and e2e checks
  clang-14 libclang-rt-14-dev  # the fuzz preset: libFuzzer, ASan and UBSan runtimes (tests/fuzz)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node.js runs the npm test oracles. A machine may already have a Node.js that bundles npm (not
# Debian's packages); only a missing command is installed, from Debian.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} Debian packages are installed"
  exit 0
fi

echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
sudo_cmd=""
if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -qq
$sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
