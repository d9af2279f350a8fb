#!/usr/bin/env bash
# Every command's outputs on the bundled sample and the real takes in ../shared/data/capture,
# as one checksum per output file: run it before and after a change that must not change
# behaviour (a refactoring) and compare the two lists.
#   bash scripts/output-snapshot.sh OUT_DIR > before.sha256
#   (change, rebuild)
#   bash scripts/output-snapshot.sh OUT_DIR > after.sha256 && diff before.sha256 after.sha256
# OUT_DIR is emptied first. Reports carry their run time ("seconds"); that line is left out
# of the checksum. Needs a build in build/ (or MOCAP_BUILD_DIR); plots only for the sample
# and a few takes (they are slow).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: output-snapshot.sh OUT_DIR}
mocap=$(realpath "${MOCAP_BUILD_DIR:-build}/bin/mocap")
capture=$(realpath -m ../shared/data/capture)
rm -rf "$out"
mkdir -p "$out"
out=$(realpath "$out")

takes=(data/sample_take.csv)
if [[ -d $capture ]]; then
  for f in "$capture"/*.c3d "$capture"/*.trc "$capture"/*.csv "$capture"/*.bvh; do
    [[ -e $f ]] && takes+=("$f")
  done
else
  echo "output-snapshot: $capture is missing; only the bundled sample is run" >&2
fi
plotted=(data/sample_take.csv "$capture/btk_Gait.c3d" "$capture/opensim_walking5.c3d" "$capture/cmu_131_01.bvh")

# Every command writes into its own folder, so a failure (some real files are refused by
# design) is recorded as its exit code and the run goes on.
run() {
  local dir=$1
  shift
  mkdir -p "$dir"
  local rc=0
  (cd "$dir" && "$mocap" "$@" >stdout.txt 2>stderr.txt) || rc=$?
  echo "$rc" >"$dir/rc"
}

edits=$(realpath data/sample_edits.json)
echo '{"edits": []}' >"$out/empty_edits.json"
for take in "${takes[@]}"; do
  take=$(realpath -m "$take")
  name=$(basename "$take")
  ext=${name##*.}
  [[ $ext == bvh ]] && same=bvh || same=$ext
  d=$out/$name
  run "$d/info" info "$take" --json
  run "$d/convert" convert "$take" "converted.$same"
  run "$d/fit" fit "$take" -o fit.json --resampled "fitted.$same"
  run "$d/fit_1mm" fit "$take" -o fit.json --tolerance-mm 1 --no-refine
  run "$d/resample" resample "$take" -o "resampled.$same" --rate 240
  run "$d/clean" clean "$take" -o "clean.$same" --report report.json -q
  run "$d/clean_again" clean "$d/clean/clean.$same" -o "clean.$same" --report report.json -q
  run "$d/edit_empty" edit "$take" --edits "$out/empty_edits.json" -o "edited.$same" --report report.json
  [[ $name == sample_take.csv ]] && run "$d/edit" edit "$take" --edits "$edits" -o edited.csv --report report.json
done
for take in "${plotted[@]}"; do
  [[ -e $take ]] || continue
  take=$(realpath "$take")
  run "$out/$(basename "$take")/plot" plot "$take" --out pictures
done
if [[ -d $capture ]]; then
  printf '%s\n' "$capture/btk_Gait.c3d" "$capture/opensim_walking5.c3d" "$capture/btk_Knee.trc" >"$out/manifest.txt"
  run "$out/batch" batch "$out/manifest.txt" -o cleaned -j 2 -q
fi

# Checksums. Text outputs are normalised first: the snapshot folder becomes OUT, and run
# times ("seconds" in JSON, "in 0.1 s" on stderr, the batch summary's seconds column) go.
cd "$out"
normalise() {
  sed -E -e "s#$out#OUT#g" -e '/"seconds"/d' -e 's/in [0-9.]+ s/in T s/g' -e 's/ [0-9.]+ s( |$)/ T s\1/g' "$1"
}
find . -type f ! -name manifest.txt ! -name empty_edits.json -print0 | sort -z | while IFS= read -r -d '' f; do
  case $f in
    */batch_summary.csv) printf '%s  %s\n' "$(normalise "$f" | sed -E 's/,[0-9.]+,$/,T,/' | sha256sum | cut -d' ' -f1)" "$f" ;;
    *.json | *.txt | *.html | */rc) printf '%s  %s\n' "$(normalise "$f" | sha256sum | cut -d' ' -f1)" "$f" ;;
    *) sha256sum "$f" ;;
  esac
done
