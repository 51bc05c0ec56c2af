#!/usr/bin/env bash
# Installs every Debian 12 package Kinevo needs to build, run and test.
# Idempotent: packages already present are left alone. Run as root (or with sudo).
set -euo pipefail

packages=(
  # toolchain (clang and libclang-rt-14-dev also give tests/fuzz libFuzzer, ASan and UBSan)
  build-essential cmake ninja-build pkg-config clang libclang-rt-14-dev clang-format
  # window, math, glTF, images; Xlib + XShm (+ Xrandr for glfw3native.h): a CPU Vulkan
  # device presents through MIT-SHM
  libglfw3-dev libx11-dev libxext-dev libxrandr-dev libglm-dev libtinygltf-dev libopenimageio-dev
  # OpenImageIO's CMake config insists on /usr/bin/iconvert, which ships in the tools package
  openimageio-tools
  # Vulkan: loader, headers, shader compiler, software driver (lavapipe), tools
  libvulkan-dev vulkan-validationlayers glslc mesa-vulkan-drivers vulkan-tools
  # Dear ImGui 1.86 (its GLFW/Vulkan backends ship as sources in the doc folder)
  libimgui-dev
  # linear algebra, FFT, JSON
  libeigen3-dev libkissfft-dev nlohmann-json3-dev
  # tests and benchmarks, and the peers benchmarks compare against
  libgtest-dev libgmock-dev libbenchmark-dev libga-dev libfftw3-dev libfann-dev libassimp-dev
  # running the editor without a display
  xvfb xauth
  # glTF validator and three.js (npm packages, tests only) run on Node.js (its package brings npm)
  nodejs
  # the interop test stage imports the exports in Blender 3.4 (background mode); its glTF
  # importer needs numpy, which Debian's blender only recommends
  blender python3-numpy
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages present"
else
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Test tools from the npm registry (test use only): the Khronos glTF validator
# and three.js (the interop stage's GLTFLoader), pinned by
# tests/tools/package-lock.json.
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -f "$here/../tests/tools/node_modules/gltf-validator/index.js" ] ||
   [ ! -f "$here/../tests/tools/node_modules/three/package.json" ]; then
  echo "install-deps: npm ci in tests/tools (gltf-validator, three)"
  npm ci --prefix "$here/../tests/tools" --no-audit --no-fund --loglevel=error
fi
