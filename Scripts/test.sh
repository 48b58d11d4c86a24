#!/usr/bin/env bash
# The whole UVR test suite: set-up (install, build) if needed, ctest on the build, then the
# C++ kernels and their unit tests rebuilt with AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."

UVR_SETUP_SKIP_RENDER=1 bash Scripts/setup.sh
(cd build && ctest --output-on-failure -j2)

# Sanitizers: the kernels' unit tests and the CPU renderers' test (Python wrapping off: the
# interpreter is not built with ASan). This build is also the one without OpenGL
# (UVR_ENABLE_OPENGL=OFF: UVR::Rendering alone, no mapper, no plugin), so it shows that the CPU
# renderers build and run without it.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DUVR_ENABLE_SANITIZERS=ON -DUVR_WRAP_PYTHON=OFF -DUVR_ENABLE_OPENGL=OFF
cmake --build build-asan
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j2 -L unit)
