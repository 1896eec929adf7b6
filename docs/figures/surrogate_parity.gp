# surrogate_parity.gp - surrogate against DEM K/K0 (parity, 1-sigma error bars)
# drawn by `propcond plot` from s/surrogate.h5 + s/grid.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot surrogate_parity.gp`.
# The data are in surrogate_parity.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'surrogate_parity.png'
dat = 'surrogate_parity.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title "Surrogate against DEM: every record of grid.h5 (311 in-sample, 0 held out)" noenhanced
set xlabel 'K/K_0, DEM'
set ylabel 'K/K_0, surrogate'
set size square
set xrange [0:1.05]
set yrange [0:1.05]
set key bottom right
set palette defined (0 '#2166ac', 0.5 '#1b9e77', 1 '#d7301f')
set cblabel 'stress, MPa'
# 3 records lie outside the surrogate's domain (stress above its limit) and are left out
band = 0.140939  # leave-one-grid-point-out RMSE of K/K0 over all bands (the selection score)
plot x + band with filledcurves y1=0 fs transparent solid 0.12 noborder lc rgb '#0072B2' notitle, \
     x - band with filledcurves y1=0 fs solid 1 noborder lc rgb 'white' notitle, \
     x with lines lw 1.5 dt 2 lc rgb 'black' title 'parity', \
     NaN with filledcurves lc rgb '#C0D8EC' title sprintf('{/Symbol \261} LOO RMSE %.3f', band), \
     dat index 0 using 1:2:3 with yerrorbars pt -1 lw 0.6 lc rgb '#B0B0B0' title 'surrogate 1{/Symbol s}', \
     dat index 0 using 1:2:4 with points pt 7 ps 0.6 lc palette title 'in-sample records'
unset output
