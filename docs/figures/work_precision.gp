# work_precision.gp - integrators: error against wall time per solve
# drawn by `propcond plot` from /work/main/docs/performance.md
# Restyle and redraw: cd to this directory, edit, run `gnuplot work_precision.gp`.
# The data are in work_precision.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'work_precision.png'
dat = 'work_precision.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set multiplot layout 2,2 title 'Work-precision of the integrators (points: rtol 1e-2 ... 1e-10)'
set logscale xy
set format y '10^{%L}'
set xlabel 'wall time per solve, ms'
set ylabel 'relative error'
unset key
set title "Robertson (ROBER), t = 1e11" noenhanced font ',10'
plot dat index 0 using 3:2 with linespoints lw 2 pt 5 ps 0.9 lc rgb '#0072B2' title 'CVODE BDF, DQ Jacobian' noenhanced, \
     dat index 1 using 3:2 with linespoints lw 2 pt 6 ps 0.9 lc rgb '#D55E00' title 'CVODE BDF, analytic Jacobian' noenhanced, \
     dat index 2 using 3:2 with linespoints lw 2 pt 7 ps 0.9 lc rgb '#009E73' title 'GSL msbdf (DQ Jacobian)' noenhanced
set title "FORGE model, white sand 30/50" noenhanced font ',10'
plot dat index 3 using 3:2 with linespoints lw 2 pt 5 ps 0.9 lc rgb '#0072B2' title 'CVODE BDF, DQ Jacobian' noenhanced, \
     dat index 4 using 3:2 with linespoints lw 2 pt 8 ps 0.9 lc rgb '#CC79A7' title 'CVODE Adams (Newton, DQ)' noenhanced, \
     dat index 5 using 3:2 with linespoints lw 2 pt 7 ps 0.9 lc rgb '#009E73' title 'GSL msbdf (DQ Jacobian)' noenhanced
set title "FORGE model, bauxite 20/40" noenhanced font ',10'
plot dat index 6 using 3:2 with linespoints lw 2 pt 5 ps 0.9 lc rgb '#0072B2' title 'CVODE BDF, DQ Jacobian' noenhanced, \
     dat index 7 using 3:2 with linespoints lw 2 pt 8 ps 0.9 lc rgb '#CC79A7' title 'CVODE Adams (Newton, DQ)' noenhanced, \
     dat index 8 using 3:2 with linespoints lw 2 pt 7 ps 0.9 lc rgb '#009E73' title 'GSL msbdf (DQ Jacobian)' noenhanced
# the key, in a panel of its own
unset title
unset border
unset tics
unset grid
unset xlabel
unset ylabel
unset logscale
set xrange [0:1]
set yrange [0:1]
set key at graph 0.62, graph 0.75 center font ',10' spacing 1.4 samplen 3 title 'method'
set label 1 "a method that failed at every tolerance\n(step limit) has no curve" at graph 0.5, graph 0.1 center font ',9'
plot NaN with linespoints lw 2 pt 5 lc rgb '#0072B2' title 'CVODE BDF, DQ Jacobian' noenhanced, \
     NaN with linespoints lw 2 pt 6 lc rgb '#D55E00' title 'CVODE BDF, analytic Jacobian' noenhanced, \
     NaN with linespoints lw 2 pt 7 lc rgb '#009E73' title 'GSL msbdf (DQ Jacobian)' noenhanced, \
     NaN with linespoints lw 2 pt 8 lc rgb '#CC79A7' title 'CVODE Adams (Newton, DQ)' noenhanced
unset multiplot
unset output
