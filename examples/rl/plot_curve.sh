#!/usr/bin/env bash
# The learning curves of train_ppo.py as one PNG (gnuplot, as the project's other figures):
#   bash examples/rl/plot_curve.sh OUT_DIR docs/figures/rl/learning_curve.png
# Top: mean return of the training episodes that ended in each update (the stochastic policy's,
# divided by the episode's duration: 1 is at the target, at rest, throughout; an episode that
# terminates is below 0) against env steps (control periods of 2 ms). Bottom, when
# OUT_DIR/residual_validation.csv exists: the residual policy's deterministic mean settled error
# on the validation draws (environment seed 777) at each validated update, with ftc_indi alone
# (update 0, the initial policy) as the dashed line.
set -euo pipefail
out="${1:-out/rl}"
png="${2:-$out/learning_curve.png}"
mkdir -p "$(dirname "$png")"
plots=()
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for task in hover residual; do
  [ -f "$out/${task}_curve.csv" ] || continue
  f="$tmp/$task.csv"   # the updates in which episodes ended
  awk -F, '{sub(/\r$/, "")} NR > 1 && $6 != "nan"' "$out/${task}_curve.csv" > "$f"
  # the training episodes' duration (s) is the config's duration_s (saved beside the curve)
  dur=$(cat "$out/${task}_duration_s" 2>/dev/null || { [ $task = hover ] && echo 3 || echo 10; })
  plots+=("'$f' using (\$1/1e6):(\$6/$dur) with linespoints pt 7 ps 0.5 title '$task ($dur s episodes)'")
done
[ ${#plots[@]} -gt 0 ] || { echo "no curves in $out" >&2; exit 1; }
joined=$(IFS=,; echo "${plots[*]}")
val="$out/residual_validation.csv"
if [ -f "$val" ]; then
  base=$(awk -F, 'NR == 2 {print $5}' "$val")
  gnuplot <<GP
set terminal pngcairo size 900,800 font "DejaVu Sans,11" noenhanced
set output "$png"
set datafile separator ","
set datafile missing "nan"
set multiplot layout 2,1
set key bottom right
set grid
set xlabel "env steps (millions of 2 ms control periods)"
set ylabel "training episode return / duration"
set title "PPO on VectorRotorFailureEnv (2 cores, shared): thrust_rates hover; residual on ftc_indi"
plot $joined
set key top right
set ylabel "validation settled error, mean (m)"
set title "residual on ftc_indi: deterministic policy over 100 validation draws (seed 777), 50-100 % loss"
plot '$val' every ::1 using (\$2/1e6):5 with linespoints pt 7 ps 0.6 title 'ftc_indi + PPO residual', \
     $base with lines dt 2 lw 2 title 'ftc_indi alone (update 0)'
unset multiplot
GP
else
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
fi
echo "wrote $png"
