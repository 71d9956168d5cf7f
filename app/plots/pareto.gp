# The plot of `pistonopt pareto --plot`, pareto.png, from pareto_points.csv:
# block 0 (a header, then every feasible evaluation: index, first, second,
# kind 0 dominated / 1 on the front, zero 1 when the second figure is zero
# and drawn at the axis floor), two blank lines, block 1 (the front in order,
# the same columns, no header).
#
# Parameters (gnuplot -e "name='value'; ..." before this file, or set by the
# pareto_plot.gp that pistonopt writes next to the outputs):
#   plot_title, first_label, second_label   enhanced-text escaped, as every text
#   log_axis        1: the second figure on a log axis, else 0
#   ymin, ymax      the second axis' range, NaN for autoscaling
#   zeros           1 to draw the designs at the axis floor, zeros_title their key entry
#   baseline        1 when the baseline is drawn at (baseline_x, baseline_y),
#                   baseline_title its key entry
#   knee            1 when there is a knee point at (knee_x, knee_y), knee_label its label
#   output          the file pareto.png is written to
set encoding utf8
set datafile separator ','
set grid
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 1200,800 enhanced font 'Sans,11'
} else {
  set terminal png size 1200,800
}
set output output
set title plot_title
set xlabel first_label
set ylabel second_label
set key outside right top vertical Left reverse
set lmargin at screen 0.11
set rmargin at screen 0.70
if (log_axis) {
  set logscale y
  set format y '10^{%L}'
}
if (ymin == ymin && ymax == ymax) {
  set yrange [ymin:ymax]
}
if (knee) {
  set label 1 knee_label at knee_x,knee_y left offset 1,1 front
}
# The optional points as macros (an empty plot clause would still take part in
# the autoscaling).
zero_points = zeros ? \
    "'pareto_points.csv' index 0 skip 1 using 2:($5 == 1 ? $3 : 1/0) with points pt 9 ps 1.6 lc 'dark-green' title zeros_title, " : ""
baseline_point = baseline ? \
    "'+' using (baseline_x):(baseline_y) every ::0::0 with points pt 5 ps 2 lc 'red' title baseline_title" : \
    "1/0 notitle"
knee_point = knee ? \
    ", '+' using (knee_x):(knee_y) every ::0::0 with points pt 6 ps 3 lw 2 lc 'black' title 'knee point'" : ""
plot 'pareto_points.csv' index 0 skip 1 using 2:($4 == 0 ? $3 : 1/0) with points pt 7 ps 0.8 lc 'gray70' title 'other designs evaluated', \
     'pareto_points.csv' index 1 using 2:3 with linespoints pt 7 ps 1.4 lw 2 lc 'web-blue' title 'front', \
     @zero_points @baseline_point @knee_point
set output
