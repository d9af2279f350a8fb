#!/usr/bin/env bash
# Installs the Debian packages mocap builds with (only those missing), then configures and
# builds the project into build/ (or $MOCAP_BUILD_DIR). Safe to run again: it does only what
# is not done yet. Used by both README commands and, through scripts/test.sh, by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."

# Keep this list and the dependency table of docs/design.md in step.
packages=(
  g++ cmake ninja-build
  libeigen3-dev      # matrices and fixed-size vectors: the samples and control points
  libceres-dev       # the global least-squares refinement of fitted paths
  libfmt-dev         # message formatting (GCC 12 has no std::format)
  libcli11-dev       # the mocap command line: subcommands, typed flags, --help
  nlohmann-json3-dev # JSON output: `mocap info --json`, `mocap fit`
  libtbb-dev         # oneTBB: the cleanup's per-marker work and `mocap batch`'s workers
  libopencv-dev      # the diagnostic pictures (imgproc, imgcodecs)
  libgtest-dev libgmock-dev  # unit tests, discovered by CTest
  libbenchmark-dev   # bench/: Google Benchmark
  pybind11-dev python3-dev python3-numpy  # the Python module `mocap`, for /usr/bin/python3
  python3-pytest     # its tests (tests/python)
)
bash scripts/install-packages.sh "${packages[@]}"

# Optional: MOCAP_BUILD_DIR (default build), MOCAP_BUILD_TYPE (default Release),
# MOCAP_CXX_FLAGS (one string of compiler flags), MOCAP_CMAKE_ARGS (extra -D options),
# MOCAP_BUILD_TARGETS (below).
build_dir=${MOCAP_BUILD_DIR:-build}
args=(-S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="${MOCAP_BUILD_TYPE:-Release}")
[ -n "${MOCAP_CXX_FLAGS:-}" ] && args+=("-DCMAKE_CXX_FLAGS=$MOCAP_CXX_FLAGS")
read -r -a extra <<< "${MOCAP_CMAKE_ARGS:-}"
# A compiler cache when ccache is installed (MOCAP_CCACHE=0: none), unless MOCAP_CMAKE_ARGS
# names a launcher: a rebuild, another build folder with the same compiler and flags, or a
# second clone compiles only what changed. Paths are hashed relative to the checkout, and the
# cache is ccache's own (~/.cache/ccache) unless CCACHE_DIR says another.
if [ "${MOCAP_CCACHE:-1}" != 0 ] && command -v ccache > /dev/null &&
  [[ "${MOCAP_CMAKE_ARGS:-}" != *COMPILER_LAUNCHER* ]]; then
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(pwd)}
  args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake "${args[@]}" "${extra[@]}"
# MOCAP_BUILD_TARGETS (space-separated CMake targets): only those and what they need; unset,
# everything (the program, its plugin, the Python module, the tests, the benchmarks).
read -r -a targets <<< "${MOCAP_BUILD_TARGETS:-}"
if ((${#targets[@]})); then
  cmake --build "$build_dir" -j "$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build_dir" -j "$(nproc)"
fi
