# The figures of one group of `pistonopt study --plot`, every case of the group
# one line, drawn from <case>/cycle.csv below the current directory:
# the film thickness at the four piston corners (four panels) and the minimum
# film thickness, against crank angle. Loaded once per group.
#
# Parameters (gnuplot -e "name='value'; ..." before this file, or set by the
# study_plots.gp that pistonopt writes next to the outputs):
#   group_title      the group's name, enhanced-text escaped
#   n                number of lines
#   files[1..n]      each line's cycle.csv ('<case>/cycle.csv')
#   titles[1..n]     each line's key entry, enhanced-text escaped
#   reference        1 when line 1 is the study's reference case (drawn in
#                    black), else 0; the other lines take line types 1..7,
#                    then the same with dashes
#   clearance        radial clearance c [µm] of every case, NaN when they differ
#   contact          contact onset 3 sigma [µm] of every case, NaN when they differ
#   film_top         top of the film axis of the four corner panels [µm], one
#                    range for all four so that they compare
#   films_output, min_film_output   the files the two figures are written to
set encoding utf8
set datafile separator ','
set grid
set xrange [0:360]
set xtics 0,45,360

# The plot clauses of one cycle.csv column, as text for a macro (@clauses): one
# per case, the reference in black and the others in line types 1..7 (then
# the same dashed), then the clearance and contact lines when the group's cases
# share them. key: whether the lines get key entries.
first_own = 1 + reference
case_style(i) = i <= reference ? "lc 'black'" : \
    sprintf("lt %d dt %d", (i - first_own) % 7 + 1, (i - first_own) / 7 + 1)
case_lines(column, key, i) = i > n ? "" : \
    sprintf("%sfiles[%d] using 'crank_deg':'%s' with lines lw 2 %s %s", i > 1 ? ", " : "", i, \
            column, case_style(i), key ? sprintf("title titles[%d]", i) : "notitle") . \
    case_lines(column, key, i + 1)
bound_lines(key) = \
    (clearance == clearance ? ", clearance with lines dt 3 lw 1.5 lc 'gray40' " . \
                              (key ? "title 'clearance c'" : "notitle") : "") . \
    (contact == contact ? ", contact with lines dt 2 lw 1.5 lc 'red' " . \
                          (key ? "title 'contact onset 3σ'" : "notitle") : "")
plot_lines(column, key) = case_lines(column, key, 1) . bound_lines(key)

if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 1500,1000 enhanced font 'Sans,11'
} else {
  set terminal png size 1500,1000
}
set output films_output
set multiplot layout 2,2 title group_title . ' — film thickness at the piston corners' \
    margins 0.06,0.80,0.08,0.91 spacing 0.07,0.11
set key at screen 0.815,0.91 top left Left reverse
set ylabel 'film thickness [µm]'
set yrange [0:film_top]
unset xlabel
set title 'skirt end, thrust side (θ = 0)'
clauses = plot_lines('h_skirt_thrust_um', 1)
plot @clauses
unset key
set title 'skirt end, anti-thrust side (θ = 180°)'
clauses = plot_lines('h_skirt_anti_um', 0)
plot @clauses
set xlabel 'crank angle α [deg] (0 = top dead centre)'
set title 'head end, thrust side (θ = 0)'
clauses = plot_lines('h_head_thrust_um', 0)
plot @clauses
set title 'head end, anti-thrust side (θ = 180°)'
clauses = plot_lines('h_head_anti_um', 0)
plot @clauses
unset multiplot

if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 1200,700 enhanced font 'Sans,11'
} else {
  set terminal png size 1200,700
}
set output min_film_output
set lmargin at screen 0.08
set rmargin at screen 0.74
set key outside right top vertical Left reverse
set title group_title . ' — minimum film thickness'
set xlabel 'crank angle α [deg] (0 = top dead centre)'
set ylabel 'minimum film thickness [µm]'
set yrange [0:*]
clauses = plot_lines('h_min_um', 1)
plot @clauses
set lmargin
set rmargin
set output
