# fidelity.gp - error of each fidelity against its run time
# drawn by `propcond plot` from fid.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot fidelity.gp`.
# The data are in fidelity.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'fidelity.png'
dat = 'fidelity.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title 'Fidelity: error against the reference DEM against run time per curve'
set xlabel 'wall time per curve, s (log scale)'
set ylabel 'error of K/K_0 (absolute)'
set logscale x
set format x '10^{%L}'
set yrange [0:*]
set offsets graph 0.05, graph 0.25, graph 0.12, 0
set key top right
set xrange [8.65416e-08:77.6768]
# set-up: a one-off cost (the surrogate's grid runs and fit) not in the per-curve time
plot dat index 0 using 1:2:2:3 with yerrorbars pt 7 ps 1.5 lw 1.5 lc rgb '#0072B2' title 'K/K_0 RMSE (bar up to the max)', \
     dat index 0 using 1:4 with points pt 9 ps 1.4 lc rgb '#D55E00' title 'strain RMSE', \
     dat index 0 using 1:(int($0) % 2 == 0 ? $2 : NaN):(($5 > 0) ? sprintf('%s (+ %.3g s set-up)', stringcolumn(6), $5) : stringcolumn(6)) with labels left offset 0.8,0.9 font ',10' noenhanced notitle, \
     dat index 0 using 1:(int($0) % 2 == 1 ? $2 : NaN):(($5 > 0) ? sprintf('%s (+ %.3g s set-up)', stringcolumn(6), $5) : stringcolumn(6)) with labels left offset 0.8,-0.9 font ',10' noenhanced notitle, \
     dat index 1 using 1:2 with points pt 5 ps 1.5 lc rgb 'black' title 'reference', \
     dat index 1 using 1:2:3 with labels right offset -1,0.8 font ',10' noenhanced notitle
unset output
