#!/bin/bash
# A rotorftc campaign as a SLURM job array: task K of N flies shard K/N into its own directory;
# a last job merges the shards. Submit from the repository root:
#
#   sbatch --array=0-7 examples/slurm/campaign.sbatch campaigns/paper_sweep.yaml out/paper_sweep
#   # when the array is done (or chained: --dependency=afterok:<array job id>):
#   rotorftc merge out/paper_sweep/shard-* --out out/paper_sweep/merged
#
# A task that was cut short (time limit, pre-emption) resumes where it stopped when resubmitted
# with the same array index: `--resume` keeps every finished run of its runs.csv.
#SBATCH --job-name=rotorftc-campaign
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail

CAMPAIGN=${1:?usage: sbatch --array=0-(N-1) campaign.sbatch CAMPAIGN.yaml OUT_DIR}
OUT=${2:?usage: sbatch --array=0-(N-1) campaign.sbatch CAMPAIGN.yaml OUT_DIR}
ROTORFTC=${ROTORFTC:-rotorftc}                # or build/src/app/rotorftc

K=${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=0-N)}
N=${SLURM_ARRAY_TASK_COUNT:-$(( ${SLURM_ARRAY_TASK_MAX:?} - ${SLURM_ARRAY_TASK_MIN:-0} + 1 ))}
DIR="$OUT/shard-$K-of-$N"

mkdir -p "$OUT"
# --resume starts fresh when DIR does not exist yet and finishes an interrupted shard otherwise.
# Progress goes to stderr as plain lines every 10 s (no terminal in a batch job).
exec "$ROTORFTC" campaign "$CAMPAIGN" --out "$DIR" --shard "$K/$N" --resume \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --keep-logs failures
