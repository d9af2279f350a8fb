#!/usr/bin/env bash
# The README's first command: set up (packages, configure, build), then run the main job on
# the bundled sample take, writing into out/sample/ (or the folder given as $1). It builds
# only the program and its drawing plugin (mocap_tool needs mocap_drawing); the README's test
# command (scripts/test.sh) builds the rest.
set -euo pipefail
cd "$(dirname "$0")/.."
MOCAP_BUILD_TARGETS=${MOCAP_BUILD_TARGETS:-mocap_tool} bash scripts/setup.sh
out=${1:-out/sample}
mkdir -p "$out"
bin=${MOCAP_BUILD_DIR:-build}/bin
# The cleanup: spikes out, short gaps filled, jitter gone; the cleaned take, its report, and
# its pictures with a page to open in a browser (out/sample/plots/sample_take.html).
"$bin/mocap" clean data/sample_take.csv -o "$out/sample_take_clean.csv" --report "$out/sample_take_clean.json" \
  --plots "$out/plots"
# Noise-aware fit: the curves as JSON and the fitted take at the input's frames.
"$bin/mocap" fit data/sample_take.csv -o "$out/sample_take_fit.json" --resampled "$out/sample_take_fitted.csv"
# The example edit list applied to the fitted markers, with a report of what was done.
"$bin/mocap" edit data/sample_take.csv --edits data/sample_edits.json -o "$out/sample_take_edited.csv" \
  --report "$out/sample_take_edits.json" --plots "$out/edit_plots"
# The interpolating conversion, resampled at 240 Hz.
"$bin/mocap" resample data/sample_take.csv -o "$out/sample_take_240hz.csv" --rate 240
echo "run-sample: outputs are in $out/" >&2
# The interactive editor on the same take (a window; see the README's mocap view section).
echo "run-sample: to edit the take in the viewer: $bin/mocap view data/sample_take.csv --marker RHAND --time 1.5 --save-edits $out/sample_take_view_edits.json" >&2
