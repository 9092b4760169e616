#!/usr/bin/env bash
# Regenerates the figures and the summary table committed under docs/figures/paper from a fresh
# `rotorftc paper` run (the README and docs/results.md show them), the paper-style PDFs under
# docs/figures/paper_pdf (`rotorftc paper --style paper`) and the README's flight GIF
# docs/figures/ftc_complete_loss.gif.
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
for fig in success_vs_fault rmse_vs_fault; do
  cp "$out/comparison/seeds/$fig.png" "$dest/seeds_$fig.png"
done
cp "$out/seeds.csv" "$dest/seeds.csv"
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

# Paper-style figures (vector PDF, --style paper) of the same experiments, and PNG previews.
paper_out="$out-paper-style"
./build/src/app/rotorftc paper --out "$paper_out" --force --style paper >/dev/null
pdf_dest=docs/figures/paper_pdf
rm -rf "$pdf_dest" && mkdir -p "$pdf_dest"
for run in fault50_calm_mrac fault60_calm_mrac; do
  for fig in rotors euler moments position_error effectiveness adaptive path3d; do
    cp "$paper_out/runs/$run/figures/paper/${fig}_single.pdf" "$pdf_dest/${run}_${fig}_single.pdf"
  done
done
for fig in rotors position_error; do
  cp "$paper_out/runs/fault50_calm_mrac/figures/paper/${fig}_double.pdf" "$pdf_dest/fault50_calm_mrac_${fig}_double.pdf"
done
for fig in compare_position_error compare_rotor1_speed; do
  cp "$paper_out/comparison/calm_mrac/paper/${fig}_single.pdf" "$pdf_dest/calm_mrac_${fig}_single.pdf"
done
cp "$paper_out/runs/fault50_calm_mrac/figures/paper/rotors.gp" "$pdf_dest/fault50_calm_mrac_rotors.gp"
if command -v gs >/dev/null; then  # PNG previews at 200 dpi (ghostscript)
  for stem in fault50_calm_mrac_rotors_single fault50_calm_mrac_effectiveness_single calm_mrac_compare_position_error_single; do
    gs -q -dSAFER -dBATCH -dNOPAUSE -sDEVICE=png16m -r200 -sOutputFile="$pdf_dest/$stem.png" "$pdf_dest/$stem.pdf"
  done
else
  echo "update_figures: no ghostscript (apt-get install ghostscript): PNG previews of the PDFs not refreshed" >&2
fi

# The README's GIF: ftc_indi through the complete loss of rotor 1 (needs chromium and ffmpeg).
if command -v ffmpeg >/dev/null && command -v chromium >/dev/null; then
  ./build/src/app/rotorftc run scenarios/ftc/complete_loss.yaml --out "$out-complete-loss" --force --no-plot >/dev/null
  bash scripts/make_flight_video.sh "$out-complete-loss" docs/figures/ftc_complete_loss.gif --from 8.5 --to 18 --fps 10
else
  echo "update_figures: ffmpeg or chromium missing (scripts/setup.sh): docs/figures/ftc_complete_loss.gif not refreshed" >&2
fi
echo "updated $dest, $pdf_dest, docs/figures/ftc_complete_loss.gif, README.md and docs/results.md from $out"
