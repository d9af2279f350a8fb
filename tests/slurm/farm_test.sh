#!/usr/bin/env bash
# The README's Slurm job array, run for real (docs/commands.md, "batch"): a one-node cluster
# on this machine (munged, slurmctld and slurmd on localhost, with a key, a config and state
# in a temporary folder), the job array submitted as the docs print it (4 shards, only the
# paths substituted) over a folder of takes, the shard summaries merged with the docs' own
# command, and the outputs compared byte for byte with one `mocap batch` run. Then a shard's
# outputs are removed, the shard is run again, killed with scancel mid-run and resubmitted:
# it completes the rest, skipping what it had done. Every daemon it starts is stopped on
# exit. Twenty takes, five a shard: a cancelled batch finishes the takes it has started (two
# at a time) and starts no more, so a shard killed when its first take is done still has
# takes left for the resubmission (with three a shard it had none: all three were done).
#
# Usage: farm_test.sh MOCAP_BINARY SOURCE_DIR. Needs root (the daemons run as root here)
# and Debian's slurm-wlm and munge (installed when missing). Where they cannot be had or
# the daemons do not start, it skips (exit 77) with the reason, unless MOCAP_REQUIRE_SLURM=1
# (CI), where that is a failure.
set -euo pipefail
mocap=$(readlink -f "$1")
source_dir=$(readlink -f "$2")

skip() {
  if [ "${MOCAP_REQUIRE_SLURM:-}" = 1 ]; then
    echo "farm_test: FAILED (MOCAP_REQUIRE_SLURM=1): $*" >&2
    exit 1
  fi
  echo "farm_test: skipped: $*" >&2
  exit 77
}
fail() {
  echo "farm_test: FAILED: $*" >&2
  exit 1
}

[ "$(id -u)" -eq 0 ] || skip "needs root to run munged, slurmctld and slurmd"
if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
  bash "$source_dir/scripts/install-packages.sh" slurm-wlm munge > /dev/null 2>&1 ||
    skip "could not install slurm-wlm and munge"
fi

work=$(mktemp -d /tmp/mocap-slurm.XXXXXX)
chmod 755 "$work"
pids=()
stop_daemons() {
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2> /dev/null || true; done
  if [ "${MOCAP_KEEP_SLURM_DIR:-}" = 1 ]; then echo "farm_test: kept $work" >&2; else rm -rf "$work"; fi
}
trap stop_daemons EXIT

# munge: a key of our own and a socket in the work folder.
mkdir -m 711 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --foreground --force --key-file="$work/munge/munge.key" \
  --socket="$work/munge/munge.socket" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" \
  > "$work/munge/munged.out" 2>&1 &
pids+=($!)

# Ports of our own (a cluster already on this machine keeps its 6817/6818).
port=$((20000 + RANDOM % 20000))
mkdir -p "$work/state" "$work/spool" "$work/log"
export SLURM_CONF="$work/slurm.conf"
cat > "$SLURM_CONF" << CONF
ClusterName=mocaptest
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
PlugStackConfig=$work/plugstack.conf
KillWait=10
NodeName=localhost CPUs=2 State=UNKNOWN
PartitionName=farm Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
: > "$work/plugstack.conf"

sleep 1
slurmctld -D -i -f "$SLURM_CONF" > "$work/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" > "$work/log/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 1 60); do
  state=$(sinfo -h -n localhost -o %T 2> /dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
if [ "${state:-}" != idle ]; then
  tail -n 20 "$work"/log/*.log "$work"/log/*.out >&2 || true
  skip "the one-node cluster did not come up (node state '${state:-none}'; logs above)"
fi
echo "farm_test: cluster up on port $port" >&2

# The shoot: 20 takes in three folders, the bundled take at 960 Hz (about a second each to
# clean, so that a shard is still running when it is cancelled).
shoot="$work/shoots/day3"
mkdir -p "$shoot"
"$mocap" resample "$source_dir/data/sample_take.csv" -o "$work/take960.csv" --rate 960 2> /dev/null
for i in $(seq -w 1 20); do
  mkdir -p "$shoot/t$((10#$i % 3))"
  cp "$work/take960.csv" "$shoot/t$((10#$i % 3))/take$i.csv"
done
printf '{"max_gap_s": 0.4}\n' > "$work/clean.json"

# The docs' two blocks, as printed, with only the paths made this test's.
doc="$source_dir/docs/commands.md"
block() {  # the N-th ```sh block after the line "A Slurm job array"
  awk -v n="$1" '/^A Slurm job array/ {on = 1} on && /^```sh$/ {k++; if (k == n) {p = 1; next}}
                 p && /^```$/ {exit} p {print}' "$doc"
}
paths() {
  sed -e "s|build/bin/mocap|$mocap|g" -e "s| /shoots/| $work/shoots/|g"
}
block 1 | paths > "$work/farm.sh"
block 2 | paths > "$work/merge.sh"
grep -q -- '--shard "$SLURM_ARRAY_TASK_ID/4"' "$work/farm.sh" || fail "no job array in $doc"
grep -q 'batch_summary.shard-' "$work/merge.sh" || fail "no merge command in $doc"

cd "$work"
start=$(date +%s)
# One machine, the same takes and config.
"$mocap" batch "$shoot" -o "$work/single" -j 2 --config clean.json -q

sbatch --wait --quiet -o "$work/log/farm-%A_%a.out" farm.sh || fail "the job array failed"
echo "farm_test: job array done in $(($(date +%s) - start)) s" >&2
bash merge.sh


# Every take's output byte for byte, every report but its timing and output path.
compare_outputs() {
  local farm="$1"
  local n=0
  while IFS= read -r -d '' f; do
    rel=${f#"$work/single/"}
    case "$rel" in batch_summary*) continue ;; esac
    [ -f "$farm/$rel" ] || fail "$farm/$rel is missing"
    if [[ "$rel" == *.report.json ]]; then
      /usr/bin/python3 - "$f" "$farm/$rel" << 'PY' || fail "the reports of $rel differ"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for r in (a, b):
    r.pop("seconds"); r.pop("output")
sys.exit(a != b)
PY
    else
      cmp -s "$f" "$farm/$rel" || fail "$rel differs between the farm and one machine"
    fi
    n=$((n + 1))
  done < <(find "$work/single" -type f -print0)
  echo "farm_test: $n outputs identical" >&2
}
# The merged summary holds the single run's takes (in shard order), the rows of the takes
# cleaned equal to its rows but their timing; the statuses allowed are in $2 (cleaned, or
# cleaned|skipped after a resubmission, which skips what the killed shard had finished).
compare_summary() {
  /usr/bin/python3 - "$work/single/batch_summary.csv" "$1/batch_summary.csv" "$2" << 'PY' ||
import csv, re, sys
single, merged = ([r for r in csv.DictReader(open(p))] for p in sys.argv[1:3])
ok = re.compile(sys.argv[3])
by_file = {r["file"]: r for r in single}
assert len(merged) == len(single) == 20, (len(merged), len(single))
assert sorted(r["file"] for r in merged) == sorted(by_file)
for r in merged:
    assert ok.fullmatch(r["status"]), r
    if r["status"] == "cleaned":  # a skipped take's row has only its name and status
        same = {k: v for k, v in r.items() if k != "seconds"}
        assert same == {k: v for k, v in by_file[r["file"]].items() if k != "seconds"}, r
PY
    fail "the merged summary does not match one machine's"
}
compare_outputs "$work/shoots/day3_clean"
compare_summary "$work/shoots/day3_clean" cleaned

# A shard killed mid-run and resubmitted completes the rest: shard 1's outputs and summary
# removed (the other shards' stay as the array wrote them), shard 1 run alone and cancelled
# once it has finished one of its takes, then resubmitted.
# Shard 1's takes: every 4th row of one machine's summary, from the second.
mapfile -t shard1 < <(/usr/bin/python3 - "$work/single/batch_summary.json" << 'PY'
import json, sys
rows = json.load(open(sys.argv[1]))["takes"]
for r in rows[1::4]:
    print(r["file"])
PY
)
[ "${#shard1[@]}" -eq 5 ] || fail "expected 5 takes in shard 1, found ${#shard1[@]}"
# The kill must land while the shard is at work: on a quiet machine a shard of short
# takes can finish between two polls, so a shard that ended before the kill is run again
# (up to three times) rather than taken as a failure of the resume.
kill_shard1() {
  rm -f "$work/shoots/day3_clean"/batch_summary.shard-1-of-4.* "$work/shoots/day3_clean/batch_summary.csv"
  for take in "${shard1[@]}"; do
    rel=${take#"$shoot/"}
    rm -f "$work/shoots/day3_clean/$rel" "$work/shoots/day3_clean/$rel".*
  done
  [ -z "$(find "$work/shoots/day3_clean" -name 'batch_summary.shard-1-*')" ] || fail "shard 1's summary is left"
  job=$(sbatch --parsable --array=1 -o "$work/log/kill-%A_%a.out" farm.sh)
  killed=""
  for _ in $(seq 1 1200); do
    if [ "$(squeue -h -j "${job}_1" -o %T 2> /dev/null)" = RUNNING ]; then
      for take in "${shard1[@]}"; do
        if [ -f "$work/shoots/day3_clean/${take#"$shoot/"}.report.json" ]; then
          scancel "${job}_1"
          killed=yes
          break 2
        fi
      done
    fi
    sleep 0.05
  done
  [ -n "$killed" ] || fail "shard 1 was never seen running"
  while [ -n "$(squeue -h -j "$job" 2> /dev/null)" ]; do sleep 0.5; done
  done_before=$(grep -c ',cleaned,' "$work/shoots/day3_clean/batch_summary.shard-1-of-4.csv" 2> /dev/null || true)
  echo "farm_test: shard 1 cancelled with ${done_before:-0} takes done" >&2
}
for take in "${shard1[@]}"; do
  [ -f "$work/shoots/day3_clean/${take#"$shoot/"}.report.json" ] || fail "no report of ${take#"$shoot/"} from the array"
done
for attempt in 1 2 3; do
  kill_shard1
  [ "${done_before:-0}" -lt 5 ] && break
  echo "farm_test: shard 1 finished before scancel stopped it (attempt $attempt); again" >&2
done
[ "${done_before:-0}" -lt 5 ] || fail "shard 1 finished before scancel stopped it, three times"
sbatch --wait --quiet --array=1 -o "$work/log/resubmit-%A_%a.out" farm.sh ||
  fail "the resubmitted shard failed"
grep -q ',interrupted,\|,failed,' "$work/shoots/day3_clean/batch_summary.shard-1-of-4.csv" &&
  fail "the resubmitted shard left takes undone"
bash merge.sh
compare_outputs "$work/shoots/day3_clean"
compare_summary "$work/shoots/day3_clean" 'cleaned|skipped'
echo "farm_test: passed in $(($(date +%s) - start)) s" >&2
