# table_conductivity_t1.gp - conductivity against closure stress after 365 days
# drawn by `propcond plot` from t.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot table_conductivity_t1.gp`.
# The data are in table_conductivity_t1.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'table_conductivity_t1.png'
dat = 'table_conductivity_t1.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title 'Conductivity against closure stress after 365 days at 225 {/Symbol \260}C (top axis: psi)'
set xlabel 'closure stress, MPa'
set link x2 via x*145.0377 inverse x/145.0377
set x2tics 2000
set xtics nomirror
set ylabel 'conductivity, md ft (log scale)'
set logscale y
set key outside right top font ',9'
set rmargin 30
plot dat index 0 using 1:2 with linespoints lw 2 pt 5 dt 1 lc rgb '#0072B2' title 'white sand 20/40' noenhanced, \
     dat index 1 using 1:2 with linespoints lw 2 pt 6 dt 1 lc rgb '#0072B2' title 'white sand 40/70' noenhanced, \
     dat index 2 using 1:2 with linespoints lw 2 pt 7 dt 1 lc rgb '#D55E00' title 'resin-coated sand 20/40' noenhanced, \
     dat index 3 using 1:2 with linespoints lw 2 pt 8 dt 1 lc rgb '#D55E00' title 'resin-coated sand 40/70' noenhanced, \
     dat index 4 using 1:2 with linespoints lw 2 pt 5 dt 1 lc rgb '#009E73' title 'LWC 20/40' noenhanced, \
     dat index 5 using 1:2 with linespoints lw 2 pt 6 dt 1 lc rgb '#009E73' title 'LWC 40/70' noenhanced, \
     dat index 6 using 1:2 with linespoints lw 2 pt 7 dt 1 lc rgb '#CC79A7' title 'intermediate ceramic 20/40' noenhanced, \
     dat index 7 using 1:2 with linespoints lw 2 pt 8 dt 1 lc rgb '#CC79A7' title 'intermediate ceramic 40/70' noenhanced, \
     dat index 8 using 1:2 with linespoints lw 2 pt 5 dt 2 lc rgb '#E69F00' title 'bauxite 20/40' noenhanced, \
     dat index 9 using 1:2 with linespoints lw 2 pt 6 dt 2 lc rgb '#E69F00' title 'bauxite 40/70' noenhanced
unset output
