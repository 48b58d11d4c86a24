#!/usr/bin/env bash
# UVR set-up on Debian 12: installs every package the build and the tests need (by name, only
# those missing), configures and builds in ./build, then renders the bundled tornado to a PNG.
# Run from the checkout as root (or a user with sudo). Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  # compilers and build tools (clang-format: the style check of the C++ sources)
  g++ cmake ninja-build clang-format
  # ParaView 5.11 and the VTK 9.2 inside it, with Python
  paraview paraview-dev python3-paraview python3-dev python3-numpy
  # what find_package(ParaView) needs beyond paraview-dev
  qtbase5-dev libqt5opengl5-dev qttools5-dev libqt5svg5-dev
  mpi-default-bin mpi-default-dev libopenmpi-dev
  libglew-dev libtiff-dev liblz4-dev libdouble-conversion-dev libutfcpp-dev
  libeigen3-dev libboost-dev libfreetype-dev libjpeg-dev libpng-dev zlib1g-dev
  libx11-dev libxt-dev libxext-dev libxrender-dev libxfixes-dev libxft-dev libxss-dev libxcomposite-dev
  libsm-dev libice-dev libfontconfig-dev libexpat1-dev liblzma-dev libxml2-dev
  # TetGen (AGPL-3.0) and CGAL (GPL-3.0+), with CGAL's number types
  libtet1.5-dev libcgal-dev libgmp-dev libmpfr-dev
  # headless OpenGL: Xvfb with Mesa's llvmpipe
  libosmesa6-dev libgl1-mesa-dri xvfb xauth
  # pyvista's environment (uvr.pyvista): a venv over Debian's Python, with its matplotlib and Pillow
  python3-venv python3-pip python3-matplotlib python3-pil
)

missing=()
for package in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  as_root=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: run as root (or install sudo)" >&2; exit 1; }
    as_root=(sudo)
  fi
  "${as_root[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

BUILD_DIR=${UVR_BUILD_DIR:-build}
# pyvista 0.44.2 over ParaView's vtkmodules, in a virtual environment that sees Debian's packages
# (Debian's own Python is left as it is): what uvr.pyvista and its test run in. Without a package
# index the rest of UVR still builds and tests; only python.TestPyVista is then not configured.
PYVISTA_VENV="$BUILD_DIR/pyvista-venv"
if [ ! -x "$PYVISTA_VENV/bin/python" ] || ! "$PYVISTA_VENV/bin/python" -c "import pyvista" 2>/dev/null; then
  mkdir -p "$BUILD_DIR"
  if /usr/bin/python3 -m venv --system-site-packages "$PYVISTA_VENV" &&
     "$PYVISTA_VENV/bin/pip" install -q --no-deps pyvista==0.44.2 scooby pooch typing_extensions; then
    echo "setup: pyvista installed in $PYVISTA_VENV"
  else
    echo "setup: warning: pyvista could not be installed (no package index?): python.TestPyVista is skipped" >&2
    rm -rf "$PYVISTA_VENV"
  fi
fi
# /usr/bin/python3 is the interpreter ParaView's VTK was built for; another python3 may come first on PATH.
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3
cmake --build "$BUILD_DIR"

if [ "${UVR_SETUP_SKIP_RENDER:-0}" != 1 ]; then
  "$BUILD_DIR/bin/uvr-render" -o "$BUILD_DIR/tornado.png"
fi
