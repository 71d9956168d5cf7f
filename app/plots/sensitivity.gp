# The plot of `pistonopt sample --plot`, sensitivity.png, from
# sensitivity_bars.csv: one block per figure (two blank lines between), one
# row per design variable: variable number (0-based), first bar, its interval
# low and high, second bar, its interval low and high.
#
# Parameters (gnuplot -e "name='value'; ..." before this file, or set by the
# sensitivity_plot.gp that pistonopt writes next to the outputs):
#   panel_titles[1..n]      one per block: the figure (enhanced-text escaped)
#   variable_names[1..m]    the design variables, in column order
#   intervals               1: draw the intervals as error bars (Sobol indices)
#   first_title, second_title, y_label   the bars' key entries and the y axis
#   output                  the file sensitivity.png is written to
set encoding utf8
set datafile separator ','
panels = |panel_titles|
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 1000,(340 * panels + 80) enhanced font 'Sans,11'
} else {
  set terminal png size 1000,(340 * panels + 80)
}
set output output
set style fill solid 0.8 border -1
set boxwidth 0.35
set grid ytics
set key outside right top
set xrange [-0.6:|variable_names| - 0.4]
set xtics () nomirror rotate by -12 font ',10'
do for [v = 1:|variable_names|] {
  set xtics add (variable_names[v] v - 1)
}
set ylabel y_label
set multiplot layout panels,1
do for [p = 1:panels] {
  set title panel_titles[p]
  if (intervals) {
    plot 'sensitivity_bars.csv' index (p - 1) using ($1 - 0.18):2 with boxes lc 'web-blue' title first_title, \
         '' index (p - 1) using ($1 - 0.18):2:3:4 with yerrorbars lc 'black' pt 7 ps 0 notitle, \
         '' index (p - 1) using ($1 + 0.18):5 with boxes lc 'orange' title second_title, \
         '' index (p - 1) using ($1 + 0.18):5:6:7 with yerrorbars lc 'black' pt 7 ps 0 notitle
  } else {
    plot 'sensitivity_bars.csv' index (p - 1) using ($1 - 0.18):2 with boxes lc 'web-blue' title first_title, \
         '' index (p - 1) using ($1 + 0.18):5 with boxes lc 'orange' title second_title
  }
}
unset multiplot
set output
