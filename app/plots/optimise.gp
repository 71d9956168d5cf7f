# The plots of `pistonopt optimise --plot`: convergence.png from
# convergence.csv (columns index, objective, feasible 1/0, best_feasible) and,
# when the baseline and the optimum were simulated, films.png (the film at the
# four piston corners) and min_film.png, the optimum against the baseline, from
# baseline/cycle.csv and best/cycle.csv.
#
# Parameters (gnuplot -e "name='value'; ..." before this file, or set by the
# optimise_plots.gp that pistonopt writes next to the outputs):
#   convergence_title    enhanced-text escaped, as every text parameter
#   objective_label      the objective with its unit
#   baseline_objective   the baseline's objective, NaN when it has none
#   convergence_output   the file convergence.png is written to
#   films                1 to draw films.png and min_film.png, else 0; then:
#   baseline_title, best_title   their key entries
#   clearance            radial clearance c [µm]
#   contact              contact onset 3 sigma [µm]
#   film_top             top of the film axis of the four corner panels [µm],
#                        one range for all four so that they compare
#   films_output, min_film_output   the files they are written to
set encoding utf8
set datafile separator ','
set grid
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 1200,700 enhanced font 'Sans,11'
} else {
  set terminal png size 1200,700
}
set output convergence_output
set title convergence_title
set xlabel 'evaluation'
set ylabel objective_label
set key outside right top vertical Left reverse
set lmargin at screen 0.09
set rmargin at screen 0.74
# The baseline's line, when it has an objective (as a macro: an empty plot
# clause would still take part in the autoscaling).
baseline_line = baseline_objective == baseline_objective ? \
    ", baseline_objective with lines dt 2 lw 1.5 lc 'gray40' title 'baseline'" : ""
plot 'convergence.csv' skip 1 using 1:($3 == 1 ? $2 : 1/0) with points pt 7 ps 1.2 lc 'web-blue' title 'feasible', \
     'convergence.csv' skip 1 using 1:($3 == 0 ? $2 : 1/0) with points pt 6 ps 1.2 lc 'red' title 'infeasible', \
     'convergence.csv' skip 1 using 1:4 with steps lw 2 lc 'black' title 'best feasible so far' \
     @baseline_line
unset lmargin
unset rmargin

if (films) {
  crank_label = 'crank angle α [deg] (0 = top dead centre)'
  if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
    set terminal pngcairo size 1500,1000 enhanced font 'Sans,11'
  } else {
    set terminal png size 1500,1000
  }
  set output films_output
  set xrange [0:360]
  set xtics 0,45,360
  set multiplot layout 2,2 title 'film thickness at the piston corners: optimum against baseline' \
      margins 0.06,0.80,0.08,0.91 spacing 0.07,0.11
  set key at screen 0.815,0.91 top left Left reverse
  set ylabel 'film thickness [µm]'
  set yrange [0:film_top]
  unset xlabel
  set title 'skirt end, thrust side (θ = 0)'
  plot 'baseline/cycle.csv' using 'crank_deg':'h_skirt_thrust_um' with lines lw 2 lc 'black' title baseline_title, \
       'best/cycle.csv' using 'crank_deg':'h_skirt_thrust_um' with lines lw 2 lc 'web-blue' title best_title, \
       clearance with lines dt 3 lw 1.5 lc 'gray40' title 'clearance c', \
       contact with lines dt 2 lw 1.5 lc 'red' title 'contact onset 3σ'
  unset key
  set title 'skirt end, anti-thrust side (θ = 180°)'
  plot 'baseline/cycle.csv' using 'crank_deg':'h_skirt_anti_um' with lines lw 2 lc 'black' notitle, \
       'best/cycle.csv' using 'crank_deg':'h_skirt_anti_um' with lines lw 2 lc 'web-blue' notitle, \
       clearance with lines dt 3 lw 1.5 lc 'gray40' notitle, \
       contact with lines dt 2 lw 1.5 lc 'red' notitle
  set xlabel crank_label
  set title 'head end, thrust side (θ = 0)'
  plot 'baseline/cycle.csv' using 'crank_deg':'h_head_thrust_um' with lines lw 2 lc 'black' notitle, \
       'best/cycle.csv' using 'crank_deg':'h_head_thrust_um' with lines lw 2 lc 'web-blue' notitle, \
       clearance with lines dt 3 lw 1.5 lc 'gray40' notitle, \
       contact with lines dt 2 lw 1.5 lc 'red' notitle
  set title 'head end, anti-thrust side (θ = 180°)'
  plot 'baseline/cycle.csv' using 'crank_deg':'h_head_anti_um' with lines lw 2 lc 'black' notitle, \
       'best/cycle.csv' using 'crank_deg':'h_head_anti_um' with lines lw 2 lc 'web-blue' notitle, \
       clearance with lines dt 3 lw 1.5 lc 'gray40' notitle, \
       contact with lines dt 2 lw 1.5 lc 'red' notitle
  unset multiplot

  if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
    set terminal pngcairo size 1200,700 enhanced font 'Sans,11'
  } else {
    set terminal png size 1200,700
  }
  set output min_film_output
  set key outside right top vertical Left reverse
  set lmargin at screen 0.08
  set rmargin at screen 0.70
  set title 'minimum film thickness: optimum against baseline'
  set xlabel crank_label
  set ylabel 'minimum film thickness [µm]'
  set yrange [0:*]
  plot 'baseline/cycle.csv' using 'crank_deg':'h_min_um' with lines lw 2 lc 'black' title baseline_title, \
       'best/cycle.csv' using 'crank_deg':'h_min_um' with lines lw 2 lc 'web-blue' title best_title, \
       clearance with lines dt 3 lw 1.5 lc 'gray40' title 'clearance c', \
       contact with lines dt 2 lw 1.5 lc 'red' title 'contact onset 3σ'
  unset lmargin
  unset rmargin
}
set output
