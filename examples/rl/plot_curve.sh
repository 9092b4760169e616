#!/usr/bin/env bash
# The learning curves of train_ppo.py as one PNG (gnuplot, as the project's other figures):
#   bash examples/rl/plot_curve.sh OUT_DIR docs/figures/rl/learning_curve.png
# Mean return of the training episodes that ended in each update (the environment's survival
# reward, divided by the episode's duration: 1 is at the target, at rest, throughout; an episode
# that terminates is below 0) against env steps (control periods of 2 ms).
set -euo pipefail
out="${1:-out/rl}"
png="${2:-$out/learning_curve.png}"
mkdir -p "$(dirname "$png")"
plots=()
# training episode durations (s) of train_ppo.py's tasks: the return is shown per second
declare -A dur=([hover]=3 [residual]=10)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for task in hover residual; do
  [ -f "$out/${task}_curve.csv" ] || continue
  f="$tmp/$task.csv"   # the updates in which episodes ended
  awk -F, 'NR > 1 && $6 != "nan"' "$out/${task}_curve.csv" > "$f"
  plots+=("'$f' using (\$1/1e6):(\$6/${dur[$task]}) with linespoints pt 7 ps 0.5 title '$task (${dur[$task]} s episodes)'")
done
[ ${#plots[@]} -gt 0 ] || { echo "no curves in $out" >&2; exit 1; }
joined=$(IFS=,; echo "${plots[*]}")
gnuplot <<GP
set terminal pngcairo size 900,500 font "DejaVu Sans,11" noenhanced
set output "$png"
set datafile separator ","
set datafile missing "nan"
set key bottom right
set grid
set xlabel "env steps (millions of 2 ms control periods)"
set ylabel "mean episode return / duration (1: at the target throughout)"
set title "PPO on VectorRotorFailureEnv (2 cores, shared): thrust_rates hover; residual on ftc_indi"
plot $joined
GP
echo "wrote $png"
