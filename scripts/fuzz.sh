#!/usr/bin/env bash
# Fuzzes every reader, the edit-list, manifest and cleanup-option parsers, mocap view's
# event-script parser, and edit lists applied to takes as `mocap edit` applies them, with
# libFuzzer (clang, AddressSanitizer, UndefinedBehaviorSanitizer) for SECONDS each (default
# 60), two at a time (MOCAP_FUZZ_JOBS, default the number of cores). Seeds: the real capture
# files in ../shared/data/capture (copied into the build folder, never into the repository),
# the sample take and edit list, and small generated files with non-UTF-8 labels.
# The fuzzers are those of build-asan/ when scripts/sanitize.sh built them there (CI: one
# sanitizer build for the tests and the fuzzers), else of build-fuzz/, built here the same way
# with only the library and the fuzzers.
# Exits non-zero if any fuzzer crashes, leaks, times out or trips a sanitizer, naming it and
# its reproducer (in BUILD/fuzz-artifacts/) and log (BUILD/fuzz-NAME.log).
# Usage: scripts/fuzz.sh [SECONDS]; MOCAP_FUZZ_ONLY="edit_apply json" runs only those.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
jobs=${MOCAP_FUZZ_JOBS:-$(nproc)}
# The runs, two at a time: NAME is the libFuzzer target NAME_fuzz, its corpus BUILD/corpus/NAME
# (seeded below, and with the capture files named *.NAME); NAME=COMMAND is another kind of
# run (a command run from the source folder for about $MOCAP_FUZZ_SECONDS s, failing with a
# non-zero exit). One line per run.
runs=(
  c3d trc bvh csv json script
  edit_apply
  view_drive
)
# MOCAP_FUZZ_ONLY="NAME..." runs only those.
if [ -n "${MOCAP_FUZZ_ONLY:-}" ]; then
  only=()
  for r in "${runs[@]}"; do [[ " $MOCAP_FUZZ_ONLY " == *" ${r%%=*} "* ]] && only+=("$r"); done
  ((${#only[@]})) || { echo "fuzz: MOCAP_FUZZ_ONLY=$MOCAP_FUZZ_ONLY names no run of: ${runs[*]}" >&2; exit 2; }
  runs=("${only[@]}")
fi
fuzzers=()
for r in "${runs[@]}"; do [[ $r == *=* ]] || fuzzers+=("${r}_fuzz"); done

flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
if grep -qs '^MOCAP_BUILD_FUZZERS:BOOL=ON' build-asan/CMakeCache.txt; then
  build=build-asan
else
  packages=(clang libclang-rt-14-dev ccache cmake ninja-build libeigen3-dev libceres-dev libtbb-dev libfmt-dev nlohmann-json3-dev)
  bash scripts/install-packages.sh "${packages[@]}"
  build=build-fuzz
  launcher=()
  if [ "${MOCAP_CCACHE:-1}" != 0 ] && command -v ccache > /dev/null; then
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(pwd)}
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
    "${launcher[@]}" -DCMAKE_CXX_FLAGS="$flags" \
    -DMOCAP_BUILD_FUZZERS=ON -DMOCAP_BUILD_TESTS=OFF -DMOCAP_BUILD_BENCH=OFF -DMOCAP_BUILD_TOOLS=OFF >/dev/null
fi
cmake --build "$build" -j "$(nproc)" --target "${fuzzers[@]}"

capture=../shared/data/capture
# Generated seeds (never committed): labels that are bytes, not UTF-8 (Latin-1 0xE9, 0xC7,
# 0xA0), a byte order mark, and a C3D whose first POINT label is patched to Latin-1.
mkdir -p "$build/corpus/trc" "$build/corpus/bvh" "$build/corpus/c3d"
printf 'PathFileType\t4\t(X/Y/Z)\tl.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t2\t2\tmm\nFrame#\tTime\t\xe9paule\t\t\tGen\xfb\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\n1\t0\t1\t2\t3\t4\t5\t6\n2\t0.01\t1\t2\t3\t\t\t\n' \
  >"$build/corpus/trc/seed-latin1.trc"
printf '\xef\xbb\xbfHIERARCHY\nROOT T\xe9te\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n\tJOINT \xc7ou\xa0G\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 5 0 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.5\n0 0 0 0 0 0 0 0 0\n1 2 3 90 90 0 0 0 0\n' \
  >"$build/corpus/bvh/seed-latin1.bvh"
if command -v python3 >/dev/null && [ -f "$capture/c3dorg_s16_basketball.c3d" ]; then
  python3 - "$capture/c3dorg_s16_basketball.c3d" "$build/corpus/c3d/seed-latin1.c3d" <<'PY'
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
start = (b[0] - 1) * 512
order = ">" if b[start + 3] == 86 else "<"
p, groups, labels = start + 4, {}, None
while p + 2 <= len(b) and b[p] != 0:
    n, gid = abs(struct.unpack("b", b[p:p + 1])[0]), struct.unpack("b", b[p + 1:p + 2])[0]
    name, off_at = bytes(b[p + 2:p + 2 + n]), p + 2 + n
    if gid < 0:
        groups[-gid] = name
    elif name == b"LABELS" and groups.get(gid) == b"POINT":
        labels = off_at + 4 + b[off_at + 3]
    to_next = struct.unpack(order + "h", b[off_at:off_at + 2])[0]
    if to_next <= 0:
        break
    p = off_at + to_next
if labels is not None:
    b[labels] = 0xE9
    open(sys.argv[2], "wb").write(b)
PY
fi
# The JSON parsers (edit lists, manifests, cleanup options): the sample edit list, manifests
# of both kinds, a cleanup config, deep nesting, a number out of range, a Latin-1 string.
mkdir -p "$build/corpus/json"
cp data/sample_edits.json "$build/corpus/json/"
printf '{"edits": [{"op": "remove_samples", "markers": ["RHAND"], "frames": [300, 309]}]}' >"$build/corpus/json/remove.json"
printf '{"takes": ["a.c3d", {"file": "sub/b.trc", "options": {"max_gap_s": 1.0, "rate_hz": 240}}]}' >"$build/corpus/json/manifest.json"
printf '# a text manifest\n../raw/day3/t1.csv\n/abs/t2.c3d\n\n' >"$build/corpus/json/manifest.txt"
printf '{"tolerance_mm": 1.5, "remove_outliers": false, "outlier_sigmas": 8}' >"$build/corpus/json/config.json"
printf '{"edits": [[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]}' >"$build/corpus/json/deep.json"
printf '{"edits": [{"op": "time_scale", "range_s": [1, 2], "factor": 1e400}]}' >"$build/corpus/json/overflow.json"
printf '{"takes": [{"file": "caf\xe9.c3d"}]}' >"$build/corpus/json/latin1.json"
# mocap view's event scripts: every kind of line, modifiers, comments, and a bad line.
mkdir -p "$build/corpus/script"
printf '# a drag\ndown 480 300\nmove 490 296 shift\nup 500 292 ctrl alt\nkey z\nkey esc\nwheel 1 2 -3\nwait 250\n' \
  >"$build/corpus/script/drag.txt"
printf 'key left\nkey .\nmove 1e5 -2.5e-3\nclick 1 2\n' >"$build/corpus/script/bad.txt"
# Edit lists applied to takes (edit_apply_fuzz): the sample list, and lists that use every op
# on the takes the target edits: its generated marker take (A, B; 0.6 s) and skeleton (Hips,
# LeftUpLeg, LeftLeg, LeftFoot and the right side; 0.5 s), and the ones in edit_takes/: the
# sample take (LASI, RASI, RHAND, TOOL, FLOOR; 10 s) and the first 2 s of a CMU BVH.
seeds="$build/corpus/edit_apply"
mkdir -p "$seeds" "$build/edit_takes"
cp data/sample_edits.json "$seeds/"
cp data/sample_take.csv "$build/edit_takes/"
cmu="$capture/cmu_131_01.bvh"
if [ -f "$cmu" ]; then  # its hierarchy and its first 240 frames (2 s at 120 Hz)
  awk '/^Frames:/ {print "Frames: 240"; next} /^Frame Time:/ {print; m = 1; next}
       m && ++n > 240 {exit} {print}' "$cmu" > "$build/edit_takes/cmu_131_01_first2s.bvh"
fi
printf '{"edits": [{"op": "temporal_translate", "markers": ["A"], "time_s": 0.3, "delta_mm": 20, "range_s": [0.1, 0.5]},
 {"op": "spatial_translate", "markers": ["B"], "time_s": 0.2, "delta_mm": [0, 5, 0], "range_s": [0.05, 0.4], "keep": "velocity"},
 {"op": "velocity", "markers": "all", "time_s": 0.3, "delta_mm_per_s": 50, "range_s": [0.1, 0.5], "continuity": "C2"}]}\n' \
  >"$seeds/markers.json"
printf '{"edits": [{"op": "time_scale", "markers": "all", "duration_s": 0.5, "range_s": [0.1, 0.3]},
 {"op": "arc_length_scale", "markers": ["A"], "factor": 1.2, "range_s": [0.1, 0.4], "correction_k": 0.3},
 {"op": "time_arc_length_scale", "markers": ["B"], "factor": 0.8, "range_s": [0.1, 0.4], "clamp": true},
 {"op": "reach", "markers": ["A"], "time_s": 0.25, "target_mm": [0, 100, 905], "range_s": [0.1, 0.4], "keep": "duration"}]}\n' \
  >"$seeds/scales.json"
printf '{"edits": [{"op": "remove_samples", "markers": ["A", "B"], "frames": [10, 14]},
 {"op": "time_scale", "markers": "all", "factor": 2, "range_s": [0.2, 0.4], "shape": {"k": 0.2, "b1": 0.3, "b2": 0.7}}]}\n' \
  >"$seeds/remove.json"
printf '{"edits": [{"op": "reach", "markers": ["LeftFoot"], "time_s": 0.25, "target_mm": [100, -800, 100], "range_s": [0.1, 0.4], "chain_root": "LeftUpLeg"},
 {"op": "rotate", "markers": ["RightLeg"], "time_s": 0.2, "axis": [1, 0, 0], "angle_deg": 30, "range_s": [0.05, 0.35]},
 {"op": "spatial_translate", "markers": ["Hips"], "time_s": 0.2, "delta_mm": [10, 0, 0], "range_s": [0.1, 0.3]},
 {"op": "time_scale", "markers": "all", "factor": 1.5, "range_s": [0.1, 0.3]}]}\n' \
  >"$seeds/skeleton.json"
printf '{"edits": [{"op": "reach", "markers": ["LeftAnkle"], "time_s": 1.0, "target_mm": [120, 80, 95], "range_s": [0.5, 1.5], "chain_root": "LeftHip"},
 {"op": "rotate", "markers": ["LeftKnee"], "time_s": 1.2, "axis": [0, 0, 1], "angle_deg": 25, "range_s": [0.8, 1.6], "continuity": "C2"},
 {"op": "spatial_translate", "markers": ["LeftToe"], "time_s": 0.6, "delta_mm": [0, 30, 0], "range_s": [0.3, 0.9]},
 {"op": "temporal_translate", "markers": "all", "time_s": 1.0, "delta_mm": 10, "range_s": [0.5, 1.5]}]}\n' \
  >"$seeds/cmu.json"
printf '{"edits": [{"op": "remove_samples", "markers": ["RHAND"], "frames": [300, 309]},
 {"op": "arc_length_scale", "markers": ["TOOL"], "factor": 1.3, "range_s": [7.0, 8.0]},
 {"op": "reach", "markers": ["LASI"], "time_s": 3.0, "target_mm": [0, 150, 950], "range_s": [2.5, 3.5]}]}\n' \
  >"$seeds/sample.json"

# A dictionary for edit lists (libFuzzer -dict; for every fuzzer NAME with BUILD/dict/NAME.dict):
# the schema's keys and ops, names of the takes' markers and joints, degenerate numbers.
mkdir -p "$build/dict"
for word in op markers all range_s time_s delta_mm target_mm factor duration_s delta_mm_per_s \
  frames axis angle_deg keep chain_root shape k b1 b2 continuity clamp correction_k \
  temporal_translate spatial_translate reach time_scale arc_length_scale time_arc_length_scale \
  velocity remove_samples rotate duration C1 C2 A B Hips LeftUpLeg LeftLeg LeftFoot \
  LeftFoot_End LeftHip LeftKnee LeftAnkle LASI RASI RHAND TOOL; do
  printf '"\\"%s\\""\n' "$word"
done >"$build/dict/edit_apply.dict"
printf '"1e-12"\n"1e-15"\n"1e300"\n"-0"\n"true"\n"false"\n"null"\n' >>"$build/dict/edit_apply.dict"

# One run: its exit status in BUILD/fuzz-NAME.rc, its output in BUILD/fuzz-NAME.log.
run_one() {
  local name=$1 rc=0
  if [[ $name == *=* ]]; then
    MOCAP_FUZZ_SECONDS=$seconds bash -c "${name#*=}" >"$build/fuzz-${name%%=*}.log" 2>&1 || rc=$?
    echo "$rc" >"$build/fuzz-${name%%=*}.rc"
    return
  fi
  local dict=()
  [ -f "$build/dict/$name.dict" ] && dict=(-dict="dict/$name.dict")
  (cd "$build" && UBSAN_OPTIONS=print_stacktrace=1 MOCAP_EDIT_FUZZ_TAKES="$PWD/edit_takes" "./bin/${name}_fuzz" -max_total_time="$seconds" \
     -rss_limit_mb=4096 -timeout=20 -max_len=32768 -print_final_stats=1 "${dict[@]}" \
     -artifact_prefix="fuzz-artifacts/$name-" "corpus/$name" >"fuzz-$name.log" 2>&1) || rc=$?
  echo "$rc" >"$build/fuzz-$name.rc"
}

mkdir -p "$build/fuzz-artifacts"
touch "$build/fuzz-artifacts/.start"  # the reproducers of this run are newer
rm -f "$build"/fuzz-*.rc
running=0
for r in "${runs[@]}"; do
  name=${r%%=*}
  if [[ $r != *=* ]]; then
    corpus="$build/corpus/$name"
    mkdir -p "$corpus"
    if [ -d "$capture" ]; then
      find "$capture" -maxdepth 1 -name "*.$name" -exec cp -n {} "$corpus/" \;
    fi
    [ "$name" = csv ] && cp -n data/*.csv "$corpus/"
    echo "fuzz: $name for ${seconds}s on $(ls "$corpus" | wc -l) seeds" >&2
  else
    echo "fuzz: $name for about ${seconds}s: ${r#*=}" >&2
  fi
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
  run_one "$r" &
  running=$((running + 1))
done
wait || true

status=0
for r in "${runs[@]}"; do
  name=${r%%=*}
  rc=$(cat "$build/fuzz-$name.rc" 2>/dev/null || echo "no exit status")
  if [ "$rc" != 0 ]; then
    echo "fuzz: $name FAILED (exit $rc); its log: $build/fuzz-$name.log" >&2
    find "$build/fuzz-artifacts" -name "$name-*" -newer "$build/fuzz-artifacts/.start" | while read -r f; do
      echo "fuzz: $name: reproducer $f (run: cd $build && MOCAP_EDIT_FUZZ_TAKES=\$PWD/edit_takes ./bin/${name}_fuzz ${f#"$build/"})" >&2
    done
    tail -40 "$build/fuzz-$name.log" >&2
    status=1
  else
    echo "fuzz: $name ok: $(grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/fuzz-$name.log" | tr '\n' ' ')" >&2
  fi
done
exit $status
