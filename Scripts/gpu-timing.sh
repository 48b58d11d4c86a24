#!/usr/bin/env bash
# The OpenGL backend on a hardware GPU, timed beside VTK's projected tetrahedra and UVR's CPU
# backend: builds UVR against the VTK this machine has (UVR_USE_PARAVIEW=OFF) and runs
#   uvr-bench --datasets wavelet60 --mappers pt uvr-gl uvr-gl-st uvr --size 512 --views 5 --no-psnr
# then prints the GL_RENDERER the mapper saw, so the table can go into the README with the card.
#
# Needs, offline: cmake >= 3.16, ninja or make, a C++17 compiler, TetGen and CGAL headers
# (libtet1.5-dev, libcgal-dev on Debian), and a VTK >= 9.1 with its CMake package (VTK_DIR) and
# Python wrapping, built with an OpenGL that reaches the GPU (off-screen: EGL, VTK_OPENGL_HAS_EGL
# ON; or GLX with a display), with the python3 that imports it. It checks each and says what is
# missing. On the 2-core development machine (llvmpipe, against ParaView's VTK) it built in about
# a minute and timed in about two.
# Usage: VTK_DIR=/path/to/lib/cmake/vtk-9.x bash Scripts/gpu-timing.sh [build folder]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build-gpu}"
PYTHON="${PYTHON:-python3}"

missing=()
command -v cmake > /dev/null || missing+=("cmake")
command -v c++ > /dev/null || missing+=("a C++17 compiler (c++)")
[ -n "${VTK_DIR:-}" ] || missing+=("VTK_DIR (the folder of VTK's vtk-config.cmake)")
"$PYTHON" -c "import vtkmodules.vtkRenderingOpenGL2" 2> /dev/null || missing+=("$PYTHON with VTK's vtkmodules")
if [ ${#missing[@]} -gt 0 ]; then
  printf 'gpu-timing: missing: %s\n' "${missing[@]}" >&2
  exit 1
fi
command -v nvidia-smi > /dev/null && nvidia-smi --query-gpu=name,driver_version --format=csv,noheader || true

generator=()
command -v ninja > /dev/null && generator=(-G Ninja)
cmake -S . -B "$BUILD" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DUVR_USE_PARAVIEW=OFF \
  -DVTK_DIR="$VTK_DIR" -DUVR_PYTHON_EXECUTABLE="$(command -v "$PYTHON")" -DBUILD_TESTING=OFF
cmake --build "$BUILD" -j "$(nproc)"

export PYTHONPATH="$(cd "$BUILD" && pwd)/python${PYTHONPATH:+:$PYTHONPATH}"
"$PYTHON" -m uvr bench --datasets wavelet60 --mappers pt uvr-gl uvr-gl-st uvr --size 512 --views 5 --no-psnr \
  --data "$PWD/Testing/Data"
"$PYTHON" - << 'PY'
import uvr
from uvr import scene
grid = scene.wavelet(8)
mapper = scene.make_mapper("uvr-gl")
window = scene.Window(grid, mapper, scene.standard_property(grid, name="RTData"), array="RTData")
window.render(scene.standard_camera(grid.GetBounds()))
print("GL_RENDERER seen by the mapper:", mapper.GetOpenGLRenderer())
PY
