# rotorftc figure 'rotors' (paper style): Rotor speeds
# Written by rotorftc::report (--style paper). Rerun from any folder:  gnuplot /tmp/upd-paper-style/runs/fault50_calm_mrac/figures/paper/rotors.gp
# It reads the data beside this script and writes vector PDFs beside it: rotors_single.pdf (one journal column, 3.5 in wide) and rotors_double.pdf (two columns, 7.16 in).
# Restyle freely: settings, line styles, labels below; each data file's header names its columns.

# ---- settings (override from the command line: gnuplot -e "widths='single'; font_pt=9" rotors.gp) ----
if (!exists("widths")) widths = 'single double'   # single: 3.5 in, double: 7.16 in
if (!exists("font_pt")) font_pt = 8   # text size at print size (pt), titles too
if (!exists("font_name")) font_name = 'Sans'
single_in = 3.5; double_in = 7.16
# pdfcairo draws text at 4/3 x fontscale x the font's size: fontscale 0.75 makes font_pt the
# printed size in points.
font_spec = sprintf('%s,%g', font_name, font_pt)
title_font = sprintf(',%g', font_pt)

# ---- this script's folder: gnuplot sets ARG0 to the script's path --------------
script = exists("ARG0") ? ARG0 : ''
here = ''
do for [i = strlen(script):1:-1] { if (script[i:i] eq '/') { here = script[1:i]; break } }
if (strlen(script) == 0) { here = '/tmp/upd-paper-style/runs/fault50_calm_mrac/figures/paper/' }  # read from stdin
data1 = here.'rotors.csv'

# ---- style -------------------------------------------------------------------
set encoding utf8
set datafile separator comma
set datafile columnheaders
set grid xtics ytics lc rgb '#dddddd' lw 0.5 dt 1
set tics scale 0.6
set style line 1 lc rgb '#0072BD' lw 1.5        # measured
set style line 2 lc rgb '#D95319' lw 1.5 dt 2   # command / reference
set style line 3 lc rgb '#0072BD' lw 1.5        # components x/p/north
set style line 4 lc rgb '#D95319' lw 1.5        #            y/q/east
set style line 5 lc rgb '#77AC30' lw 1.5        #            z/r/altitude
set style line 6 lc rgb '#0072BD' lw 1.2 dt 2
set style line 7 lc rgb '#D95319' lw 1.2 dt 2
set style line 8 lc rgb '#77AC30' lw 1.2 dt 2
set style line 9 lc rgb '#A2142F' lw 1.2 dt 4   # actuator limits (Eq. 10)
set style line 11 lc rgb '#0072BD' lw 1.5        # comparison runs
set style line 12 lc rgb '#D95319' lw 1.5
set style line 13 lc rgb '#EDB120' lw 1.5
set style line 14 lc rgb '#7E2F8E' lw 1.5
set style line 15 lc rgb '#77AC30' lw 1.5
set style line 16 lc rgb '#4DBEEE' lw 1.5
set style line 17 lc rgb '#A2142F' lw 1.5
set style line 18 lc rgb '#000000' lw 1.5
panel_in = 0.95; gap_in = 0.07; top_in = 0.42; bottom_in = 0.78   # layout (in)
panels = 4
set xrange [0.0:40.0]

# ---- events (from metrics.json) ---------------------------------------------
set arrow 1 from 10.0, graph 0 to 10.0, graph 1 nohead front lc rgb '#555555' lw 1.2 dt 3
set label 1 'fault' at 10.0, graph 1 offset 0.4,-0.8 front textcolor rgb '#555555'

# ---- draw once per width ------------------------------------------------------
do for [w in widths] {
  if (w ne 'single' && w ne 'double') { print 'unknown width '.w.' (use single or double)'; continue }
  width_in = (w eq 'single') ? single_in : double_in
  height_in = top_in + bottom_in + panels * panel_in * (w eq 'single' ? 1.0 : 0.85) + (panels - 1) * gap_in
  set terminal pdfcairo size width_in, height_in noenhanced font font_spec fontscale 0.75 linewidth 1 background rgb 'white'
  set output here.'rotors_'.w.'.pdf'
  ph = panel_in * (w eq 'single' ? 1.0 : 0.85) / height_in; pg = gap_in / height_in
  set lmargin at screen 0.7 / width_in
  set rmargin at screen 1 - 0.12 / width_in
  set multiplot title 'Rotor speeds'."\n".'50% loss on rotor 1 at 10 s, INDI + MRAC, calm air' font title_font

  # panel 1: rotor 1 (rpm)
  set tmargin at screen 1 - top_in / height_in - 0 * (ph + pg); set bmargin at screen 1 - top_in / height_in - 0 * (ph + pg) - ph
  set format x ''; unset xlabel
  set ylabel 'rotor 1 (rpm)'
  set yrange [2715.0395787745715:6418.331448629782]
  set ytics 1000.0
  set key at screen 0.5, 0.04 / height_in center bottom horizontal Left reverse samplen 2 width -1   # one legend for all panels, below them
  plot data1 using 't_s':'omega1_rpm' with lines ls 1 title 'speed', \
       data1 using 't_s':'omega1_cmd_rpm' with lines ls 2 title 'command', \
       6250.0 with lines ls 9 title 'limit 6250 rpm'

  # panel 2: rotor 2 (rpm)
  set tmargin at screen 1 - top_in / height_in - 1 * (ph + pg); set bmargin at screen 1 - top_in / height_in - 1 * (ph + pg) - ph
  set format x ''; unset xlabel
  set ylabel 'rotor 2 (rpm)'
  set yrange [2715.0395787745715:6418.331448629782]
  set ytics 1000.0
  unset key
  plot data1 using 't_s':'omega2_rpm' with lines ls 1 title 'speed', \
       data1 using 't_s':'omega2_cmd_rpm' with lines ls 2 title 'command', \
       6250.0 with lines ls 9 title 'limit 6250 rpm'

  # panel 3: rotor 3 (rpm)
  set tmargin at screen 1 - top_in / height_in - 2 * (ph + pg); set bmargin at screen 1 - top_in / height_in - 2 * (ph + pg) - ph
  set format x ''; unset xlabel
  set ylabel 'rotor 3 (rpm)'
  set yrange [2715.0395787745715:6418.331448629782]
  set ytics 1000.0
  unset key
  plot data1 using 't_s':'omega3_rpm' with lines ls 1 title 'speed', \
       data1 using 't_s':'omega3_cmd_rpm' with lines ls 2 title 'command', \
       6250.0 with lines ls 9 title 'limit 6250 rpm'

  # panel 4: rotor 4 (rpm)
  set tmargin at screen 1 - top_in / height_in - 3 * (ph + pg); set bmargin at screen 1 - top_in / height_in - 3 * (ph + pg) - ph
  set format x '%g'; set xlabel 'time t (s)' offset 0,0.3
  set ylabel 'rotor 4 (rpm)'
  set yrange [2715.0395787745715:6418.331448629782]
  set ytics 1000.0
  unset key
  plot data1 using 't_s':'omega4_rpm' with lines ls 1 title 'speed', \
       data1 using 't_s':'omega4_cmd_rpm' with lines ls 2 title 'command', \
       6250.0 with lines ls 9 title 'limit 6250 rpm'
  unset multiplot
  set output
}
