#!/usr/bin/env bash
# The whole UVR test suite: set-up (install, build) if needed, ctest on the build, then the
# C++ kernels and their unit tests rebuilt with AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."

UVR_SETUP_SKIP_RENDER=1 bash Scripts/setup.sh
(cd build && ctest --output-on-failure -j2)

# Sanitizers: the modules and the kernels' unit tests (Python wrapping off: the interpreter is not
# built with ASan).
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DUVR_ENABLE_SANITIZERS=ON -DUVR_WRAP_PYTHON=OFF
cmake --build build-asan
(cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j2 -L unit)
