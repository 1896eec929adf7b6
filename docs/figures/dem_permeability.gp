# dem_permeability.gp - K/K0 against axial stress
# drawn by `propcond plot` from u.h5 + b.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot dem_permeability.gp`.
# The data are in dem_permeability.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'dem_permeability.png'
dat = 'dem_permeability.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title 'Permeability (Kozeny-Carman) against stress'
set xlabel 'axial (platen) stress, MPa'
set ylabel 'K/K_0'
set key top right
set xrange [0:*]
set yrange [0:1.05]
plot dat index 0 using 1:2 with lines lw 4.5 lc rgb '#0072B2' title 'unbreakable (u.h5)' noenhanced, \
     dat index 1 using 1:2 with lines lw 2.2 lc rgb '#D55E00' title 'breakable (b.h5)' noenhanced
unset output
