# docs/figures/ftc_robust/robust.png: gnuplot robust.gp (data measured 2026-12-21, docs/ftc.md 6b)
set terminal pngcairo size 1000,460 font "sans,11"
set output "robust.png"
set multiplot layout 1,2 title "ftc_indi on randomised vehicles, realistic preset: complete losses that succeed" noenhanced
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set yrange [0:100]
set ylabel "succeeded (%)"
set grid ytics
set key below
set title "by campaign seed (80 complete losses each)"
plot "robust_by_seed.dat" using ($2/0.8):xtic(1) title "before (3ae9e01)" lc rgb "#999999", \
     "" using ($4/0.8) title "lead 6 ms + rate limit 1/s" lc rgb "#1f77b4", \
     95 with lines dt 2 lc rgb "#d62728" title "target 95 %"
set title "by unknown gyro delay (five seeds pooled)"
set xlabel "gyro delay the controller is not told of (ms)"
plot "robust_by_delay.dat" using (100.0*$2/$3):xtic(1) title "before (3ae9e01)" lc rgb "#999999", \
     "" using (100.0*$4/$5) title "lead 6 ms + rate limit 1/s" lc rgb "#1f77b4", \
     95 with lines dt 2 lc rgb "#d62728" title "target 95 %"
unset multiplot
