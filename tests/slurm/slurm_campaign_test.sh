#!/usr/bin/env bash
# A sharded campaign on a real (single-node) Slurm cluster gives the same runs.csv, byte for
# byte, as the same campaign flown on one machine.
#
#   tests/slurm/slurm_campaign_test.sh ROTORFTC [SOURCE_DIR]
#
# Starts a cluster with scripts/slurm_cluster.sh (in a directory of its own, so it never meets
# a cluster started by hand), submits tests/slurm/slurm_campaign.yaml as a 4-task job array with
# examples/slurm/campaign.sbatch and the merge as a job that depends on it, waits (at most
# $SLURM_TEST_TIMEOUT_S, default 240 s), flies the same campaign with `rotorftc campaign` alone,
# and compares the two runs.csv with cmp. The cluster is stopped whatever happens.
# Exit 77 (skipped) when Slurm cannot run here: not root, or slurm-wlm / munge not installed.
set -euo pipefail

ROTORFTC=$(realpath "${1:?usage: slurm_campaign_test.sh ROTORFTC [SOURCE_DIR]}")
SRC=$(realpath "${2:-$(dirname "$0")/../..}")
TIMEOUT_S=${SLURM_TEST_TIMEOUT_S:-240}
SHARDS=4
CAMPAIGN="$SRC/tests/slurm/slurm_campaign.yaml"
CLUSTER="$SRC/scripts/slurm_cluster.sh"

skip() { echo "SKIPPED: $*"; exit 77; }
fail() { echo "FAILED: $*"; exit 1; }

[ "$(id -u)" -eq 0 ] || skip "the Slurm daemons must run as root (run: sudo ctest -L slurm)"
for tool in munged slurmctld slurmd sbatch squeue scontrol; do
  command -v "$tool" >/dev/null || skip "'$tool' not found: install slurm-wlm and munge (bash scripts/setup.sh)"
done
[ -x "$ROTORFTC" ] || fail "$ROTORFTC is not an executable"

TMP=$(mktemp -d "${TMPDIR:-/tmp}/rotorftc-slurm-test.XXXXXX")
export ROTORFTC_SLURM_DIR="$TMP/cluster"
cleanup() {
  local rc=$?
  bash "$CLUSTER" stop || rc=1
  rm -rf "$TMP"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

slurm() { bash "$CLUSTER" exec "$@"; }

# What the cluster and the jobs did, when something went wrong.
show_logs() {
  local f
  for f in "$TMP"/logs/* "$ROTORFTC_SLURM_DIR"/log/*; do
    [ -f "$f" ] || continue
    echo "----- $f (last 30 lines)"
    tail -n 30 "$f"
  done
}

t0=$(date +%s.%N)
bash "$CLUSTER" start
t_up=$(date +%s.%N)

mkdir -p "$TMP/work" "$TMP/logs"
# The jobs run in $TMP/work (--chdir); paths given to them are absolute.
array=$(slurm sbatch --parsable --array=0-$((SHARDS - 1)) --cpus-per-task=1 --time=00:10:00 \
  --chdir="$TMP/work" --output="$TMP/logs/%x-%A_%a.out" --export=ALL,ROTORFTC="$ROTORFTC" \
  "$SRC/examples/slurm/campaign.sbatch" "$CAMPAIGN" "$TMP/out")
array=${array%%;*}
merge=$(slurm sbatch --parsable --job-name=rotorftc-merge --dependency="afterok:$array" \
  --kill-on-invalid-dep=yes --cpus-per-task=1 --time=00:10:00 --chdir="$TMP/work" \
  --output="$TMP/logs/%x-%j.out" \
  --wrap "'$ROTORFTC' merge '$TMP/out'/shard-*-of-$SHARDS --out '$TMP/out/merged'")
merge=${merge%%;*}
echo "submitted array job $array ($SHARDS tasks) and merge job $merge"

deadline=$(($(date +%s) + TIMEOUT_S))
while [ -n "$(slurm squeue -h -j "$array,$merge" -o %i 2>/dev/null)" ]; do
  if (($(date +%s) > deadline)); then
    slurm squeue || true
    show_logs
    fail "jobs still queued or running after ${TIMEOUT_S}s"
  fi
  sleep 0.5
done
t_done=$(date +%s.%N)

# Every array task and the merge must have completed with exit code 0.
states=$(slurm scontrol -o show job "$array" | grep -o 'JobState=[A-Z_]*' | sort | uniq -c | tr -s ' ')
merge_state=$(slurm scontrol -o show job "$merge" | grep -o 'JobState=[A-Z_]*')
echo "array tasks:$states; merge: $merge_state"
if [ "$states" != " $SHARDS JobState=COMPLETED" ] || [ "$merge_state" != JobState=COMPLETED ]; then
  show_logs
  fail "a job did not complete"
fi

# Each task flew its own shard: 1/N of the runs (24 runs / 4), no more.
runs=$(($(wc -l <"$TMP/out/merged/runs.csv") - 1))
for ((k = 0; k < SHARDS; k++)); do
  shard="$TMP/out/shard-$k-of-$SHARDS/runs.csv"
  [ -f "$shard" ] || fail "no $shard"
  n=$(($(wc -l <"$shard") - 1))
  [ "$n" -eq $((runs / SHARDS)) ] || fail "shard $k/$SHARDS has $n runs, expected $((runs / SHARDS)) of $runs"
done

# The same campaign on one machine, one process.
"$ROTORFTC" campaign "$CAMPAIGN" --out "$TMP/single" --jobs 2 --keep-logs failures --quiet
t_single=$(date +%s.%N)
[ "$runs" -eq "$(($(wc -l <"$TMP/single/runs.csv") - 1))" ] || fail "merged and single-machine runs.csv differ in length"
[ "$runs" -ge 16 ] || fail "only $runs runs in the merged campaign"
cmp "$TMP/out/merged/runs.csv" "$TMP/single/runs.csv" || { show_logs; fail "merged runs.csv differs from the single-machine one"; }

awk -v a="$t0" -v b="$t_up" -v c="$t_done" -v d="$t_single" -v n="$runs" 'BEGIN {
  printf "OK: %d runs, merged runs.csv identical to the single-machine one\n", n
  printf "times: cluster start %.1f s, array + merge on Slurm %.1f s, single machine %.1f s\n", b - a, c - b, d - c }'
