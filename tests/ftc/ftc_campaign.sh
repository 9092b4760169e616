#!/bin/bash
# The measurements behind the tables of docs/ftc.md. Usage: tests/ftc/ftc_campaign.sh <build dir> <out dir>
# (about 2 minutes on one core; run it with nice). Every line is one ftc_experiment flight.
set -e
E="$(cd "$1" && pwd)/tests/ftc/ftc_experiment"
OUT="$2"
mkdir -p "$OUT"
cd "$OUT"
: > detect.txt
for r in 1 2 3 4; do for l in 0.3 0.5 0.7 0.9 1.0; do R=""; [ $l = 0.9 -o $l = 1.0 ] && R="raised=1"
  echo "rotor=$r loss=$l $($E rotor=$r loss=$l $R | head -1)" >> detect.txt; done; done
: > turb50.txt; : > turb100.txt
for s in $(seq 1 20); do
  echo "seed=$s $($E loss=0.5 turb=1 seed=$s | head -1)" >> turb50.txt
  echo "seed=$s $($E loss=1 raised=1 turb=1 seed=$s | head -1)" >> turb100.txt
done
: > falsealarm.txt
for s in 1 2 3; do echo "seed=$s $($E duration=200 turb=1 seed=$s | head -1)" >> falsealarm.txt; done
: > upset.txt
for rp in "0 0" "0.5 0" "0 0.5" "1 0" "0 1" "1 1" "-1 0.5" "1.5 0" "0 1.5" "-1.5 0" "0 -1.5" "2 0" "0 2" \
          "2.5 0" "0 2.5" "3.1 0" "0 3.1" "3.1 0.5" "-2.5 1" "2 -2" "1 2.5" "-3 0.3"; do
  set -- $rp
  for r in 1 3; do
    echo "roll0=$1 pitch0=$2 rotor=$r $($E hover=1 alt=60 loss=1 tf=0 rotor=$r roll0=$1 pitch0=$2 duration=30 | head -1)" >> upset.txt
  done
done
$E hover=1 alt=10 loss=1 rotor=1 rotor2=2 loss2=1 tf=5 mass=1.2 duration=30 > opposing.txt
