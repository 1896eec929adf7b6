# grid_permeability.gp - K/K0 against stress for every grid point
# drawn by `propcond plot` from g.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot grid_permeability.gp`.
# The data are in grid_permeability.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'grid_permeability.png'
dat = 'grid_permeability.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
# colour: strength sigma0 (palette fraction by log sigma0); dash type: seed
set palette defined (0 '#2166ac', 0.35 '#1b9e77', 0.7 '#e6ab02', 1 '#d7301f')
unset colorbox
set multiplot layout 1,2 title 'Grid g.h5: K/K0 against stress, one panel per particle size' noenhanced
set xlabel 'axial stress, MPa'
set ylabel 'K/K_0'
set xrange [0:20.4012]
set yrange [0:1.05]
set key bottom left font ',9'
set title 'd = 0.55 mm'
plot dat index 0 using 1:2 with lines lw 2 dt 1 lc palette frac 0.000 title '{/Symbol s}_0 = 40 MPa, seed 1', \
     dat index 1 using 1:2 with lines lw 2 dt 2 lc palette frac 0.000 title '{/Symbol s}_0 = 40 MPa, seed 2'
set title 'd = 0.6 mm'
plot dat index 2 using 1:2 with lines lw 2 dt 1 lc palette frac 0.000 title '{/Symbol s}_0 = 40 MPa, seed 1', \
     dat index 3 using 1:2 with lines lw 2 dt 2 lc palette frac 0.000 title '{/Symbol s}_0 = 40 MPa, seed 2'
unset multiplot
unset output
