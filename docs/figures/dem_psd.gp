# dem_psd.gp - particle size distribution, first and last snapshot
# drawn by `propcond plot` from u.h5 + b.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot dem_psd.gp`.
# The data are in dem_psd.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'dem_psd.png'
dat = 'dem_psd.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title 'Particle size distribution before and after loading'
set xlabel 'particle diameter, mm (log scale)'
set ylabel 'mass passing, %'
set logscale x
set xrange [0.444472:0.875]
set yrange [0:102]
set key center left
set xtics (0.5, 0.7)
plot dat index 0 using 1:2 with steps lw 1.5 dt 2 lc rgb '#0072B2' title "unbreakable, first snapshot (5 MPa)", \
     dat index 1 using 1:2 with steps lw 4.5 dt 1 lc rgb '#0072B2' title "unbreakable, last snapshot (35 MPa)", \
     dat index 2 using 1:2 with steps lw 1.5 dt 2 lc rgb '#D55E00' title "breakable, first snapshot (5 MPa)", \
     dat index 3 using 1:2 with steps lw 2.2 dt 1 lc rgb '#D55E00' title "breakable, last snapshot (35 MPa)"
unset output
