#!/usr/bin/env bash
# scipy's splprep beside mocap's fit on the issue's 600,000-sample walk, in one run; prints
# both throughputs and their ratio. Installs python3-scipy (Debian) when missing and builds
# the project when fit_bench is not there yet. Extra arguments: prefix lengths for splprep.
# Debian's own python3 (/usr/bin), which is where python3-scipy installs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-packages.sh python3-numpy python3-scipy
build_dir=${MOCAP_BUILD_DIR:-build}
[ -x "$build_dir/bin/fit_bench" ] || bash scripts/setup.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build_dir/bin/fit_bench" --write-walk="$work/walk.csv"
/usr/bin/python3 bench/scipy_side_by_side.py "$work/walk.csv" "$build_dir/bin/fit_bench" "$@"
