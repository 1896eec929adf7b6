# dem_stress_strain.gp - axial stress against strain
# drawn by `propcond plot` from u.h5 + b.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot dem_stress_strain.gp`.
# The data are in dem_stress_strain.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'dem_stress_strain.png'
dat = 'dem_stress_strain.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title 'Oedometer loading: platen stress against axial strain'
set xlabel 'axial strain (h_0 - h)/h_0'
set ylabel 'axial (platen) stress, MPa'
set key top left
set xrange [0:*]
set yrange [0:*]
# faint: every check, including the holds after breakage (stress drops and
# spikes while fragments push their neighbours away); bold: equilibrium only
plot dat index 0 using 1:2 with lines lw 4.5 lc rgb '#0072B2' title 'unbreakable (u.h5)' noenhanced, \
     dat index 1 using 1:2 with lines lw 1.2 lc rgb '#70D55E00' title 'breakable (b.h5), raw (incl. holds)' noenhanced, \
     dat index 2 using 1:2 with lines lw 2.2 lc rgb '#D55E00' title 'breakable (b.h5), equilibrium' noenhanced, \
     dat index 3 using 1:2 with points pt 2 ps 1.4 lw 2 lc rgb '#D55E00' title '7 breakage events'
unset output
