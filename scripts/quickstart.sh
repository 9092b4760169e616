#!/usr/bin/env bash
# One command from a fresh Debian machine: install what the main job needs (setup.sh main:
# no test, Python, browser or Slurm packages), build the tool alone, run the main job
# (the paper's experiments) on its defaults. Results go to results/paper (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh main
bash scripts/build.sh main
out="${1:-results/paper}"
if [ -e "$out" ]; then
  echo "quickstart: $out exists; pass another directory (scripts/quickstart.sh DIR) or remove it"
  exit 2
fi
./build/src/app/rotorftc paper --out "$out"
