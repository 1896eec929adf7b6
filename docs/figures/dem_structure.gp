# dem_structure.gp - particle count and coordination number against strain
# drawn by `propcond plot` from u.h5 + b.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot dem_structure.gp`.
# The data are in dem_structure.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'dem_structure.png'
dat = 'dem_structure.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set multiplot layout 2,1 title 'Pack structure during loading'
set lmargin 10
set rmargin 3
set xrange [0:*]
set ylabel 'particles'
set format x ''
set key top left
set tmargin 2
set bmargin 0.5
plot dat index 0 using 1:2 with steps lw 4.5 lc rgb '#0072B2' title 'unbreakable (u.h5)' noenhanced, \
     dat index 3 using 1:2 with steps lw 2.2 lc rgb '#D55E00' title 'breakable (b.h5)' noenhanced
set format x '%g'
set xlabel 'axial strain (h_0 - h)/h_0'
set ylabel 'coordination number'
set tmargin 0.5
set bmargin 3.5
set key bottom right
plot dat index 1 using 1:2 with lines lw 4.5 lc rgb '#0072B2' title 'unbreakable: 2C/N', \
     dat index 2 using 1:2 with lines lw 1.5 dt 2 lc rgb '#0072B2' title 'mechanical (no rattlers)', \
     dat index 4 using 1:2 with lines lw 2.2 lc rgb '#D55E00' title 'breakable: 2C/N', \
     dat index 5 using 1:2 with lines lw 1.5 dt 2 lc rgb '#D55E00' title 'mechanical (no rattlers)'
unset multiplot
unset output
