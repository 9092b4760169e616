#!/usr/bin/env bash
# The figure of docs/sensing.md: estimated (EKF) against true attitude through a complete loss of
# rotor 1 at t = 10 s (scenarios/realistic/complete_loss.yaml as shipped, seed 1), from the
# flight's log.csv.
#   bash scripts/sensing_figure.sh [path/to/rotorftc]
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/src/app/rotorftc}"
out=$(mktemp -d)
"$bin" run scenarios/realistic/complete_loss.yaml --set duration_s=16 \
  --set log.rate_hz=500 --no-plot --out "$out/run" >/dev/null
log="$out/run/log.csv"
col() { head -1 "$log" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
phi=$(col phi_rad); theta=$(col theta_rad); ephi=$(col est_roll); etheta=$(col est_pitch)
err=$(col est_att_err)
gnuplot <<GP
set terminal pngcairo size 900,600 font ",10"
set output "docs/figures/sensing/attitude_estimate_complete_loss.png"
set datafile separator ","
set multiplot layout 2,1 title "EKF (mocap, IMU 2 ms late, 3 cm off CoM; commands 6 ms late) vs truth: complete loss of rotor 1 at t = 10 s"
set xrange [9:16]
set ylabel "angle (rad)"
set key top right
plot "$log" every ::1 using 1:$phi with lines lw 2 title "roll, true", \
     "" every ::1 using 1:$ephi with lines dt 2 lw 2 title "roll, EKF", \
     "" every ::1 using 1:$theta with lines lw 2 title "pitch, true", \
     "" every ::1 using 1:$etheta with lines dt 2 lw 2 title "pitch, EKF"
set ylabel "attitude error (rad)"
set xlabel "t (s)"
set logscale y
plot "$log" every ::1 using 1:$err with lines lw 1 title "angle between EKF and true attitude"
unset multiplot
GP
rm -rf "$out"
echo "wrote docs/figures/sensing/attitude_estimate_complete_loss.png"
