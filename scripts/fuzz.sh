#!/usr/bin/env bash
# Fuzzes every reader with libFuzzer (clang, AddressSanitizer, UndefinedBehaviorSanitizer)
# for SECONDS each (default 60). Seeds: the real capture files in ../shared/data/capture
# (copied into the build folder, never into the repository) and the sample take.
# Exits non-zero if any reader crashes, leaks or trips a sanitizer; the reproducer is left
# in build-fuzz/. Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
packages=(clang libclang-rt-14-dev cmake ninja-build libeigen3-dev)
bash scripts/install-packages.sh "${packages[@]}"
build=build-fuzz
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  -DMOCAP_BUILD_FUZZERS=ON -DMOCAP_BUILD_TESTS=OFF -DMOCAP_BUILD_BENCH=OFF -DMOCAP_BUILD_TOOLS=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target c3d_fuzz trc_fuzz bvh_fuzz csv_fuzz

capture=../shared/data/capture
status=0
for reader in c3d trc bvh csv; do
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
