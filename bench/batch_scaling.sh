#!/usr/bin/env bash
# mocap batch with one worker and with two, side by side in one run, on a batch of
# generated takes (default 24 takes of 20 s, 30 markers, 120 Hz, each with gaps and spikes;
# see clean_bench.cpp). Runs each setting three times, alternating, and prints the median
# wall time, the throughput ratio and the peak resident memory (/usr/bin/time -v).
# Arguments: [takes] [seconds] [markers].
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-packages.sh time
build_dir=${MOCAP_BUILD_DIR:-build}
[ -x "$build_dir/bin/clean_bench" ] || bash scripts/setup.sh
takes=${1:-24}
seconds=${2:-20}
markers=${3:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/in"
"$build_dir/bin/clean_bench" --write-take="$work/take.c3d" --seconds="$seconds" --markers="$markers"
for i in $(seq -w 1 "$takes"); do cp "$work/take.c3d" "$work/in/take_$i.c3d"; done
run() {  # jobs -> "seconds peak_kb"
  /usr/bin/time -v "$build_dir/bin/mocap" batch "$work/in" -o "$work/out_$1" -j "$1" -q --force 2> "$work/time_$1" || true
  local wall rss
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$work/time_$1" | awk -F: '{ if (NF == 3) print $1 * 3600 + $2 * 60 + $3; else print $1 * 60 + $2 }')
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$work/time_$1")
  echo "$wall $rss"
}
declare -a one two
for r in 1 2 3; do
  one+=("$(run 1)")
  two+=("$(run 2)")
done
median() { printf '%s\n' "$@" | awk '{ print $1 }' | sort -g | sed -n 2p; }
peak() { printf '%s\n' "$@" | awk '{ print $2 }' | sort -g | tail -1; }
m1=$(median "${one[@]}")
m2=$(median "${two[@]}")
echo "batch of $takes takes ($seconds s, $markers markers, 120 Hz each):"
echo "  -j 1: median ${m1} s over 3 runs, peak RSS $(peak "${one[@]}") kB"
echo "  -j 2: median ${m2} s over 3 runs, peak RSS $(peak "${two[@]}") kB"
awk -v a="$m1" -v b="$m2" 'BEGIN { printf "  throughput ratio (-j 2 / -j 1): %.2f\n", a / b }'
