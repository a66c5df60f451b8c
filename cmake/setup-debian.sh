#!/usr/bin/env bash
# Installs the Debian 12 packages glint needs to build, test and run its examples.
# Idempotent: packages already present are left alone, and apt is only asked when one is missing.
# Uses sudo when not run as root.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config
  # Vulkan: loader and headers, lavapipe, the validation layer, volk, shader tools
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers libvulkan-volk-dev
  glslang-tools spirv-tools
  # libraries
  libglm-dev catch2 libopenimageio-dev libcli11-dev
  # interactive viewer and its test: a window, a UI, an X server and a screenshot tool
  libglfw3-dev libimgui-dev xvfb x11-apps
  # sanitizers and fuzzing (clang's libFuzzer runtime)
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#packages[@]} packages are installed"
  exit 0
fi

sudo=()
if [[ $(id -u) -ne 0 ]]; then
  sudo=(sudo)
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
