#!/usr/bin/env bash
# Regenerates the figures and the summary table committed under docs/figures/paper from a fresh
# `rotorftc paper` run (the README and docs/results.md show them).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-results/paper-for-docs}"
[ -x build/src/app/rotorftc ] || bash scripts/build.sh release
./build/src/app/rotorftc paper --out "$out" --force
dest=docs/figures/paper
mkdir -p "$dest"
for run in healthy_calm_mrac fault50_calm_mrac; do
  for fig in rates euler rotors moments path3d position_error adaptive; do
    cp "$out/runs/$run/figures/$fig.png" "$dest/${run}_$fig.png"
  done
done
cp "$out/runs/fault50_turbulent_mrac/figures/position_error.png" "$dest/fault50_turbulent_mrac_position_error.png"
cp "$out/runs/fault50_turbulent_mrac/figures/wind.png" "$dest/fault50_turbulent_mrac_wind.png"
for group in calm_mrac turbulent_mrac calm_indi; do
  for fig in compare_position_error compare_rotor1_speed compare_roll compare_yaw; do
    cp "$out/comparison/$group/$fig.png" "$dest/${group}_$fig.png"
  done
done
cp "$out/summary.md" "$dest/summary.md"
cp "$out/summary.csv" "$dest/summary.csv"
# The key-figures table of summary.md goes into the README between its summary markers.
python3 - "$dest/summary.md" README.md docs/results.md <<'PY'
import sys
summary = open(sys.argv[1]).read()
start = summary.index("| run |")
table = summary[start:summary.index("\n\n", start)] + "\n"
for path in sys.argv[2:]:
    text = open(path).read()
    b = text.index("<!-- summary:begin -->\n") + len("<!-- summary:begin -->\n")
    e = text.index("<!-- summary:end -->")
    open(path, "w").write(text[:b] + table + text[e:])
PY
echo "updated $dest, README.md and docs/results.md from $out"
