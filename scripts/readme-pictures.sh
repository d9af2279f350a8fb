#!/usr/bin/env bash
# Makes the documentation's pictures (docs/pictures/*.png) from the bundled sample take: RHAND's
# spatial move from data/sample_edits.json (its first two edits) in the perspective view,
# its motion graph before and after, its residuals after the cleanup, and the take's gap
# map, all 640 pixels wide.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bin=${MOCAP_BUILD_DIR:-build}/bin
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/mocap" plot data/sample_take.csv --out "$work" --edits data/sample_edits.json --first 2 --marker RHAND \
  --view perspective --azimuth 35 --elevation 25 --width 640
mkdir -p docs/pictures
for kind in RHAND_path RHAND_graph RHAND_residual gaps paths_front; do
  cp "$work/sample_take_$kind.png" "docs/pictures/sample_$kind.png"
done
echo "readme-pictures: docs/pictures/ updated" >&2
