# dem_compression.gp - void ratio against log stress (compression line)
# drawn by `propcond plot` from u.h5 + b.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot dem_compression.gp`.
# The data are in dem_compression.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'dem_compression.png'
dat = 'dem_compression.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title 'One-dimensional compression: void ratio against log stress'
set xlabel 'axial (platen) stress, MPa (log scale)'
set ylabel 'void ratio e'
set logscale x
set key bottom left
# stresses below 0.035 MPa (1/1000 of the largest) are left out: the pack has barely touched the platen
# C_c: least-squares slope -de/dlog_10(stress) over the upper third of each run's stress
plot dat index 0 using 1:2 with lines lw 4.5 lc rgb '#0072B2' title "unbreakable, C_c = 0.194 above 11.7 MPa", \
     dat index 1 using 1:2 with lines lw 2.2 lc rgb '#D55E00' title "breakable, C_c = 0.219 above 11.7 MPa"
unset output
