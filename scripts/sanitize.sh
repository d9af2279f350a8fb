#!/usr/bin/env bash
# Builds the library and the tests with AddressSanitizer and UndefinedBehaviorSanitizer into
# build-asan/ and runs every test there (except the install test, which links the
# instrumented library into an uninstrumented project). Packages as scripts/setup.sh.
# Not here: the Python module (an ASan-instrumented extension cannot be loaded into
# Debian's uninstrumented python3, so it is not built and the tests labelled python are
# left out) and the Slurm test (label slurm: the daemons and the farm run the tool as
# test.sh already does, and they are no instrumented code of ours).
set -euo pipefail
cd "$(dirname "$0")/.."
MOCAP_BUILD_DIR=build-asan MOCAP_BUILD_TYPE=RelWithDebInfo MOCAP_CMAKE_ARGS="-DMOCAP_BUILD_BENCH=OFF -DMOCAP_BUILD_PYTHON=OFF" \
  MOCAP_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  bash scripts/setup.sh
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -E '^install\.' \
  -LE '^(python|slurm)$'
