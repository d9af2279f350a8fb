#!/usr/bin/env bash
# The README's test command: set up (packages, configure, build) and run every test with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir "${MOCAP_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)"
