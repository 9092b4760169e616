#!/usr/bin/env bash
# The learning curves of train_ppo.py as one PNG (gnuplot, as the project's other figures):
#   bash examples/rl/plot_curve.sh OUT_DIR docs/figures/rl/learning_curve.png
# Mean return of the training episodes that ended in each update (the environment's reward;
# an episode earns at most its duration in seconds) against env steps (control periods).
set -euo pipefail
out="${1:-out/rl}"
png="${2:-$out/learning_curve.png}"
mkdir -p "$(dirname "$png")"
plots=()
for task in hover residual; do
  f="$out/${task}_curve.csv"
  [ -f "$f" ] && plots+=("'$f' using (\$1/1e6):(\$6) with linespoints pt 7 ps 0.4 title '$task'")
done
[ ${#plots[@]} -gt 0 ] || { echo "no curves in $out" >&2; exit 1; }
joined=$(IFS=,; echo "${plots[*]}")
gnuplot <<GP
set terminal pngcairo size 900,500 font "DejaVu Sans,11"
set output "$png"
set datafile separator ","
set datafile missing "nan"
set key bottom right
set grid
set xlabel "env steps (millions of 2 ms control periods)"
set ylabel "mean episode return (s alive, weighted)"
set title "PPO on VectorRotorFailureEnv (training episodes of 3 s)"
plot $joined
GP
echo "wrote $png"
