#!/usr/bin/env bash
# Builds the library, the tests and the fuzz targets with clang's AddressSanitizer and
# UndefinedBehaviorSanitizer into build-asan/ and runs the tests there (all but the install
# test, which links the instrumented library into an uninstrumented project, and the long
# whole-folder targets listed below). One build for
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
  # Build type "Sanitize" has no flags of its own: -O1 and line tables only (enough for
  # symbolised reports) compile and link about a quarter faster than RelWithDebInfo's -O2 -g.
  MOCAP_BUILD_DIR=build-asan MOCAP_BUILD_TYPE=Sanitize \
    MOCAP_CMAKE_ARGS="-DCMAKE_CXX_COMPILER=clang++ -DMOCAP_BUILD_BENCH=OFF -DMOCAP_BUILD_PYTHON=OFF -DMOCAP_BUILD_FUZZERS=ON" \
    MOCAP_CXX_FLAGS="-O1 -gline-tables-only -DNDEBUG -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
    bash scripts/setup.sh
fi
# Left out of the sanitizer run, and run by scripts/test.sh only: the whole-folder quality
# targets and the long takes. They run the same code as the per-file real-data tests, which
# stay, over every file again (or ten minutes at 1 kHz), and took half the sanitizer run's
# CPU (766 of 1,540 s). One name per line; MOCAP_SANITIZE_ALL=1 runs them too.
long_tests=(
  'SpaceTimeLongTake\.TenMinutesAtOneKilohertz'
  'CleanTargets\.ASecondCleanupOfEveryRealFilesOutputRemovesAndFillsNothing'
  'SpaceTimeRealFiles\.NoLoopsBetweenSamplesAndEveryKeptSampleNearItsPosition'
  'FillTargets\.'
  'ToolTest\.BatchKilledOrInterruptedMidwayLeavesWholeOutputsAndARerunFinishes'
  'SpaceTimeTool\.FitResampledAndEmptyEditKeepTheGuarantee'
)
exclude='^install\.'
if [ "${MOCAP_SANITIZE_ALL:-0}" != 1 ]; then
  for t in "${long_tests[@]}"; do exclude+="|^$t"; done
fi
if [ "$what" != build ]; then
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -E "$exclude" \
    -LE '^(python|slurm)$'
fi
