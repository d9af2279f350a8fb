#!/usr/bin/env bash
# Fuzzes every reader, the edit-list, manifest and cleanup-option parsers, and mocap view's
# event-script parser, with
# libFuzzer (clang, AddressSanitizer, UndefinedBehaviorSanitizer) for SECONDS each (default 60). Seeds: the real capture files in ../shared/data/capture
# (copied into the build folder, never into the repository), the sample take, and small
# generated files with non-UTF-8 labels.
# Exits non-zero if any reader crashes, leaks or trips a sanitizer; the reproducer is left
# in build-fuzz/. Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
packages=(clang libclang-rt-14-dev cmake ninja-build libeigen3-dev libceres-dev libtbb-dev libfmt-dev nlohmann-json3-dev)
bash scripts/install-packages.sh "${packages[@]}"
build=build-fuzz
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  -DMOCAP_BUILD_FUZZERS=ON -DMOCAP_BUILD_TESTS=OFF -DMOCAP_BUILD_BENCH=OFF -DMOCAP_BUILD_TOOLS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target c3d_fuzz trc_fuzz bvh_fuzz csv_fuzz json_fuzz script_fuzz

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
status=0
for reader in c3d trc bvh csv json script; do
  corpus="$build/corpus/$reader"
  mkdir -p "$corpus"
  if [ -d "$capture" ]; then
    find "$capture" -maxdepth 1 -name "*.$reader" -exec cp -n {} "$corpus/" \;
  fi
  [ "$reader" = csv ] && cp -n data/*.csv "$corpus/"
  echo "fuzz: $reader for ${seconds}s on $(ls "$corpus" | wc -l) seeds" >&2
  if ! (cd "$build" && "./bin/${reader}_fuzz" -max_total_time="$seconds" -rss_limit_mb=4096 -timeout=20 -max_len=32768 \
        -print_final_stats=1 "corpus/$reader" 2>"fuzz-$reader.log"); then
    echo "fuzz: $reader FAILED; see $build/fuzz-$reader.log and the crash-* file in $build" >&2
    tail -40 "$build/fuzz-$reader.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/fuzz-$reader.log" | tr '\n' ' ' >&2
    echo >&2
  fi
done
exit $status
