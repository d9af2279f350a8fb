#!/usr/bin/env bash
# Makes the documentation's pictures (docs/pictures/*.png) from the bundled sample take: RHAND's
# spatial move from data/sample_edits.json (its first two edits) in the perspective view,
# its motion graph before and after, its residuals after the cleanup, and the take's gap
# map, all 640 pixels wide; and the viewer's window (`mocap view`, headless: the same pixels)
# on RHAND at 1.5 s with the example edit list applied, 960 x 640; and, when the real capture
# files are beside the project (../shared/data/capture), the CMU walk's left hip rotation
# on its sphere (docs/rotations.md), 640 wide, and its skeleton after a reach of the left
# ankle by IK over the captured one (README), 960 wide.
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
printf '# frame the selection\nkey f\n' > "$work/view_events.txt"
"$bin/mocap" view data/sample_take.csv --edits data/sample_edits.json --marker RHAND --time 1.5 \
  --width 960 --height 640 --script "$work/view_events.txt" --screenshot docs/pictures/sample_view.png
capture=${MOCAP_CAPTURE_DIR:-../shared/data/capture}
if [ -f "$capture/cmu_131_01.bvh" ]; then
  "$bin/mocap" plot "$capture/cmu_131_01.bvh" --out "$work/bvh" --rotation LeftHip --width 640
  cp "$work/bvh/cmu_131_01_rotation_LeftHip.png" docs/pictures/cmu_131_01_rotation_LeftHip.png
  # The left ankle lifted 25 cm and moved 15 cm forward at 2 s over [1.5, 2.5] s, by IK.
  printf '%s\n' '{"edits": [{"op": "spatial_translate", "markers": ["LeftAnkle"], "time_s": 2.0,' \
    '"delta_mm": [0, 250, 150], "range_s": [1.5, 2.5]}]}' > "$work/reach.json"
  "$bin/mocap" plot "$capture/cmu_131_01.bvh" --bvh-unit-mm 56.444 --out "$work/reach" \
    --edits "$work/reach.json" --width 960
  cp "$work/reach/cmu_131_01_skeleton.png" docs/pictures/cmu_131_01_skeleton_edit.png
else
  echo "readme-pictures: no $capture/cmu_131_01.bvh: the rotation picture is left as it is" >&2
fi
echo "readme-pictures: docs/pictures/ updated" >&2
