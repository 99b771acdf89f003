#!/bin/sh
# Installs every Debian 12 package libibl needs to build, test and run, then builds it.
# Idempotent; run as root. Usage: scripts/setup.sh [build-dir]   (default: build)
set -eu
cd "$(dirname "$0")/.."

PACKAGES="
  cmake ninja-build g++ pkg-config
  libopenimageio-dev openimageio-tools libopenexr-dev
  libglm-dev nlohmann-json3-dev libssl-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  libgtest-dev
  libassimp-dev assimp-testmodels
  libepoxy-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libglfw3-dev
  libvtk9-dev python3-vtk9
  freecad freecad-python3
  blender-data pfstools pfstmo
  xvfb
"

# shellcheck disable=SC2086
scripts/install_missing.sh $PACKAGES

BUILD_DIR="${1:-build}"
BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE" \
      -DPython3_EXECUTABLE=/usr/bin/python3 ${IBL_CMAKE_ARGS:-}
cmake --build "$BUILD_DIR" --parallel "$(nproc)"

# The FreeCAD workbench (plugins/freecad) where FreeCAD looks for a user's workbenches, and the
# built ibl module where FreeCAD's Python finds it (its GUI empties PYTHONPATH): a .pth file in
# the system Python's site folder, which FreeCAD embeds.
MOD_DIR="${XDG_DATA_HOME:-$HOME/.local/share}/FreeCAD/Mod"
mkdir -p "$MOD_DIR"
ln -sfn "$(pwd)/plugins/freecad" "$MOD_DIR/IBL"
SITE_DIR="$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')"
mkdir -p "$SITE_DIR"
echo "$(cd "$BUILD_DIR" && pwd)/python" > "$SITE_DIR/libibl-build.pth"
