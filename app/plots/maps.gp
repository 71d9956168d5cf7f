# The maps of `pistonopt simulate --plot` on the unwrapped piston, drawn from
# the map_<deg>deg.csv files in the current directory (app/field_maps.h):
# film_map.png (film thickness), pressure_map.png (film pressure) and
# contact_map.png (asperity contact pressure), one panel per crank angle, all
# panels of a figure on one colour range. θ runs over the whole circumference,
# the model's half domain 0..180° mirrored; ξ from the skirt end up to the head.
#
# Parameters (gnuplot -e "name='value'; ..." before this file, or set by the
# plots.gp that pistonopt writes next to the outputs):
#   map_title        the run, enhanced-text escaped
#   n                number of maps
#   files[1..n]      each map's CSV
#   titles[1..n]     each map's panel title, enhanced-text escaped
#   film_low, film_high           colour range of the film [µm]
#   pressure_low, pressure_high   colour range of the film pressure [bar]
#   contact_low, contact_high     colour range of the contact pressure [bar]
#   contact_any      1 when some map has asperity contact, else 0
#   length           piston length L [mm]
#   groove           1 when the piston has its groove, else 0
#   groove_low, groove_high       the groove's edges, from the skirt end [mm]
#   film_map_output, pressure_map_output, contact_map_output
#                    the files the three figures are written to
# The settings of a script loaded before this one (plots.gp loads cycle.gp first) go.
reset
set encoding utf8
set datafile separator ','
map_columns = n < 2 ? 1 : 2
map_rows = (n + map_columns - 1) / map_columns
width = map_columns == 1 ? 900 : 1500
height = 120 + 420 * map_rows
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size width,height enhanced font 'Sans,11'
} else {
  set terminal png size width,height
}
set view map
set pm3d map
set palette rgb 33,13,10
unset key
set xrange [-90:270]
set xtics -90,45,270
set yrange [0:length]
set xlabel 'circumferential angle θ [deg] (0 = thrust side, 180 = anti-thrust side)'
set ylabel 'axial position ξ from the skirt end [mm]'
if (groove) {
  set object 1 rectangle from -90,groove_low to 270,groove_high front \
      fillcolor rgb 'white' fillstyle transparent solid 0.55 border lc rgb 'black' lw 1
  set label 1 'groove' at 90,(groove_low + groove_high) / 2 center front
  set label 2 'skirt land' at 90,groove_low / 2 center front
  set label 3 'head land' at 90,(groove_high + length) / 2 center front
} else {
  set label 2 'land' at 90,length / 2 center front
}

# One figure: the column of every map on the colour range [low:high].
array outputs[3] = [film_map_output, pressure_map_output, contact_map_output]
array value_column[3] = [3, 4, 5]  # film_um, pressure_bar, contact_bar
array names[3] = ['film thickness h [µm]', 'film pressure p [bar, gauge]', \
                  'asperity contact pressure p_c [bar]']
array lows[3] = [film_low, pressure_low, contact_low]
array highs[3] = [film_high, pressure_high, contact_high]
do for [q = 1:3] {
  set output outputs[q]
  note = (q == 3 && !contact_any) ? ' (no asperity contact at these angles)' : ''
  set multiplot layout map_rows,map_columns title map_title . ' — ' . names[q] . note
  set cbrange [lows[q]:highs[q]]
  set cblabel names[q]
  do for [i = 1:n] {
    set title titles[i]
    splot files[i] skip 4 using 1:2:(column(value_column[q])) with pm3d
  }
  unset multiplot
}
unset object 1
unset label
set output
