#!/bin/bash
# A rotorftc campaign as a Slurm job array: task K of N flies shard K/N into OUT/shard-K-of-N;
# a job that depends on the array merges the shards. Submit from the repository root:
#
#   A=$(sbatch --parsable --array=0-7 examples/slurm/campaign.sbatch campaigns/paper_sweep.yaml out/sweep)
#   sbatch --dependency=afterok:$A --kill-on-invalid-dep=yes \
#     --wrap 'rotorftc merge out/sweep/shard-*-of-8 --out out/sweep/merged'
#
# N is the number of array tasks when the array is 0..N-1 (as above). A task that was cut short
# (time limit, pre-emption) resumes where it stopped when resubmitted alone; then give N as the
# third argument, since a one-task array cannot know it:
#
#   sbatch --array=3 examples/slurm/campaign.sbatch campaigns/paper_sweep.yaml out/sweep 8
#
# `--resume` keeps every finished run of the shard's runs.csv. Options on the sbatch command
# line override the #SBATCH lines below (e.g. --cpus-per-task=1 on a 2-core machine; a task
# that asks for more CPUs than a node has is rejected at submission).
#SBATCH --job-name=rotorftc-campaign
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail

usage="usage: sbatch --array=0-(N-1) campaign.sbatch CAMPAIGN.yaml OUT_DIR [N]"
CAMPAIGN=${1:?$usage}
OUT=${2:?$usage}
ROTORFTC=${ROTORFTC:-rotorftc}                # or build/src/app/rotorftc

K=${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=0-(N-1))}
if [ -n "${3:-}" ]; then
  N=$3
elif [ "${SLURM_ARRAY_TASK_MIN:-}" = 0 ] &&
     [ "${SLURM_ARRAY_TASK_COUNT:-}" = $(( ${SLURM_ARRAY_TASK_MAX:--1} + 1 )) ]; then
  N=$SLURM_ARRAY_TASK_COUNT                    # the array is exactly 0..N-1
else
  echo "campaign.sbatch: array ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?} (${SLURM_ARRAY_TASK_COUNT:-?} tasks) is not 0..N-1: give N as the third argument" >&2
  exit 2
fi
DIR="$OUT/shard-$K-of-$N"

mkdir -p "$OUT"
# --resume starts fresh when DIR does not exist yet and finishes an interrupted shard otherwise.
# Progress goes to stderr as plain lines every 10 s (no terminal in a batch job).
exec "$ROTORFTC" campaign "$CAMPAIGN" --out "$DIR" --shard "$K/$N" --resume \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --keep-logs failures
