#!/usr/bin/env bash
# Builds the library, the tests and the fuzz targets with clang's AddressSanitizer and
# UndefinedBehaviorSanitizer into build-asan/ and runs every test there (except the install
# test, which links the instrumented library into an uninstrumented project). One build for
# both: the library and the fuzzers are also instrumented for libFuzzer's coverage
# (fuzz/CMakeLists.txt), the tests link that library without libFuzzer's main, and
# scripts/fuzz.sh then runs the fuzzers of this folder. Packages as scripts/setup.sh, and
# clang.
# Not here: the Python module (an ASan-instrumented extension cannot be loaded into
# Debian's uninstrumented python3, so it is not built and the tests labelled python are
# left out) and the Slurm test (label slurm: the daemons and the farm run the tool as
# test.sh already does, and they are no instrumented code of ours).
# Usage: scripts/sanitize.sh [build|test] (default: both).
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
if [ "$what" != test ]; then
  bash scripts/install-packages.sh clang libclang-rt-14-dev ccache
  MOCAP_BUILD_DIR=build-asan MOCAP_BUILD_TYPE=RelWithDebInfo \
    MOCAP_CMAKE_ARGS="-DCMAKE_CXX_COMPILER=clang++ -DMOCAP_BUILD_BENCH=OFF -DMOCAP_BUILD_PYTHON=OFF -DMOCAP_BUILD_FUZZERS=ON" \
    MOCAP_CXX_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
    bash scripts/setup.sh
fi
if [ "$what" != build ]; then
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -E '^install\.' \
    -LE '^(python|slurm)$'
fi
