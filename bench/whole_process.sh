#!/usr/bin/env bash
# Whole-process timings of build/bin/mocap beside `cat`, `wc -l` and scipy's splprep, in one
# run (bench/whole_process.py): mocap info on the sample take, mocap fit on 7,200, 60,000 and
# 600,000 samples of the issue's walk, mocap clean on a 50-marker 60 s take. Installs
# python3-scipy (Debian) when missing and builds the project when the programs are not there.
# Extra arguments go to the script: --runs=N (default 5), --scipy-full (splprep on all
# 600,000 samples too, about 40 s a run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-packages.sh python3-numpy python3-scipy
build_dir=${MOCAP_BUILD_DIR:-build}
for program in mocap fit_bench clean_bench; do
  [ -x "$build_dir/bin/$program" ] || { bash scripts/setup.sh; break; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build_dir/bin/fit_bench" --write-walk="$work/walk.csv"
{ echo "# frame_rate_hz: 1000"; sed -n '2,7202p' "$work/walk.csv"; } > "$work/walk7200.csv"
{ echo "# frame_rate_hz: 1000"; sed -n '2,60002p' "$work/walk.csv"; } > "$work/walk60k.csv"
"$build_dir/bin/clean_bench" --write-take="$work/take50.c3d" --seconds=60 --markers=50
cp data/sample_take.csv "$work/sample_take.csv"
/usr/bin/python3 bench/whole_process.py "$build_dir/bin/mocap" "$work" "$@"
