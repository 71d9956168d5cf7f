# The plots of `pistonopt simulate --plot`, drawn from cycle.csv in the current
# directory (its column names are those of app/output.cc, cycle_csv):
# film_corners.png (the film at the four corners), motion.png (lateral position
# and tilt), min_film.png (minimum film with the cylinder pressure),
# forces.png (axial friction force; lateral pin force and the film's and the
# contact's reactions) and power.png (friction power: total, hydrodynamic and
# boundary).
#
# Parameters (gnuplot -e "name='value'; ..." before this file, or set by the
# plots.gp that pistonopt writes next to the outputs):
#   run_title       the run and its status, enhanced-text escaped
#   power_total     total power loss [W], as text
#   min_film        minimum film thickness [µm], as text
#   clearance       radial clearance c [µm]
#   contact         contact onset, 3 sigma [µm]
#   mean_hyd        cycle mean of the hydrodynamic power [W], as text
#   mean_bdy        cycle mean of the boundary power [W], as text
#   p_cyl_top       top of the cylinder-pressure axis [bar]
#   bdy_shown       1 when the boundary power is drawn (log axis), 0 when it is
#                   below 1e-6 of the hydrodynamic power and left out
#   bdy_low, bdy_high   the log axis of the boundary power [W] (bdy_shown = 1)
#   bdy_peak        cycle peak of the boundary power [W], as text
#   film_corners_output, motion_output, min_film_output, forces_output,
#   power_output    the files the five figures are written to
set encoding utf8
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 1200,900 enhanced font 'Sans,11'
} else {
  set terminal png size 1200,900
}
set datafile separator ','
set grid
set key outside right top
# Fixed margins keep the panels of one figure aligned whatever the key widths.
set lmargin at screen 0.08
set rmargin at screen 0.75
set xrange [0:360]
set xtics 0,45,360
set xlabel 'crank angle α [deg] (0 = top dead centre)'
heading = run_title . ', P_{total} = ' . power_total . ' W, h_{min} = ' . min_film . ' µm'

# Film thickness at the four corners.
set output film_corners_output
set multiplot layout 2,1 title heading
set ylabel 'film thickness [µm]'
set yrange [0:*]
set title 'thrust side (θ = 0)'
plot 'cycle.csv' using 'crank_deg':'h_skirt_thrust_um' with lines lw 2 title 'skirt end', \
     'cycle.csv' using 'crank_deg':'h_head_thrust_um' with lines lw 2 title 'head end', \
     clearance with lines dt 3 lw 1.5 lc 'gray40' title 'clearance c (centred piston)', \
     contact with lines dt 2 lw 1.5 lc 'red' title 'contact onset 3σ'
set title 'anti-thrust side (θ = 180°)'
plot 'cycle.csv' using 'crank_deg':'h_skirt_anti_um' with lines lw 2 title 'skirt end', \
     'cycle.csv' using 'crank_deg':'h_head_anti_um' with lines lw 2 title 'head end', \
     clearance with lines dt 3 lw 1.5 lc 'gray40' title 'clearance c (centred piston)', \
     contact with lines dt 2 lw 1.5 lc 'red' title 'contact onset 3σ'
unset multiplot
set yrange [*:*]

# Secondary motion.
set output motion_output
set multiplot layout 2,1 title heading
set title 'lateral position of the centre of mass (+ = thrust side)'
set ylabel 'x_{cm} [µm]'
plot 'cycle.csv' using 'crank_deg':'x_cm_um' with lines lw 2 title 'x_{cm}', \
     clearance with lines dt 3 lw 1.5 lc 'gray40' title '±c', \
     -clearance with lines dt 3 lw 1.5 lc 'gray40' notitle
set title 'tilt (+ = head end towards the thrust side)'
set ylabel 'φ [mrad]'
plot 'cycle.csv' using 'crank_deg':'tilt_mrad' with lines lw 2 title 'φ'
unset multiplot

# Minimum film thickness, with the cylinder pressure for orientation.
set output min_film_output
set title heading
set key outside below center horizontal
set bmargin 6
set rmargin at screen 0.9
set ylabel 'minimum film thickness [µm]'
set y2label 'cylinder pressure [bar abs]'
set y2tics
set yrange [0:*]
set y2range [0:p_cyl_top]
plot 'cycle.csv' using 'crank_deg':'h_min_um' with lines lw 2 title 'h_{min}', \
     contact with lines dt 2 lw 1.5 lc 'red' title 'contact onset 3σ', \
     'cycle.csv' using 'crank_deg':'p_cyl_bar' axes x1y2 with lines lw 1 lc 'gray50' title 'p_{cyl} (right axis)'
unset y2tics
unset y2label
set yrange [*:*]
set key outside right top vertical
set bmargin
set rmargin at screen 0.75

# Forces on the piston.
set output forces_output
set multiplot layout 2,1 title heading
set title 'axial friction force on the piston' . \
    (bdy_shown ? '' : ' (the boundary part, round-off like its power, not drawn)')
set ylabel 'friction force [N]'
boundary_force = bdy_shown ? \
    ", 'cycle.csv' using 'crank_deg':'F_fric_bdy_N' with lines lw 1.5 lc 'dark-orange' title 'boundary'" : ""
plot 'cycle.csv' using 'crank_deg':(column('F_fric_hyd_N') + column('F_fric_bdy_N')) with lines lw 2 lc 'black' title 'total', \
     'cycle.csv' using 'crank_deg':'F_fric_hyd_N' with lines lw 1.5 dt 2 lc 'web-blue' title 'hydrodynamic' @boundary_force
set title 'lateral forces: the side force at the wristpin and the reactions of the wall'
set ylabel 'lateral force [N]'
plot 'cycle.csv' using 'crank_deg':'F_pin_N' with lines lw 2 lc 'black' title 'pin force (side force)', \
     'cycle.csv' using 'crank_deg':'F_h_N' with lines lw 2 lc 'web-blue' title 'film reaction F_h', \
     'cycle.csv' using 'crank_deg':'F_c_N' with lines lw 1.5 lc 'red' title 'contact reaction F_c'
unset multiplot

# Friction power. The boundary part can be orders of magnitude below the
# hydrodynamic one: on a log axis of its own, or, below 1e-6 of it (round-off
# of a full film), left out and said so.
set output power_output
power_lines = "'cycle.csv' using 'crank_deg':(column('P_hyd_W') + column('P_bdy_W')) with lines lw 2 lc 'black' title 'total friction power', " . \
    "'cycle.csv' using 'crank_deg':'P_hyd_W' with lines lw 1.5 dt 2 lc 'web-blue' title 'hydrodynamic, mean ' . mean_hyd . ' W'"
if (bdy_shown) {
  set multiplot layout 2,1 title heading
  set title 'total and hydrodynamic (viscous shear)'
  set ylabel 'friction power [W]'
  plot @power_lines
  set title 'boundary (asperity contact), log scale'
  set ylabel 'friction power [W]'
  set logscale y
  set yrange [bdy_low:bdy_high]
  set format y '10^{%L}'
  plot 'cycle.csv' using 'crank_deg':'P_bdy_W' with lines lw 2 lc 'dark-orange' title 'boundary, mean ' . mean_bdy . ' W', \
       'cycle.csv' using 'crank_deg':'P_hyd_W' with lines lw 1 lc 'gray50' title 'hydrodynamic'
  unset multiplot
  unset logscale y
  set format y
  set yrange [*:*]
} else {
  set title heading . "\n" . 'boundary power (peak ' . bdy_peak . ' W) below 10^{-6} of the hydrodynamic: not drawn'
  set ylabel 'friction power [W]'
  plot @power_lines
}
set output
