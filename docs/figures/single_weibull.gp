# single_weibull.gp - single-particle strengths: survival and Weibull fit
# drawn by `propcond plot` from sp.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot single_weibull.gp`.
# The data are in single_weibull.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'single_weibull.png'
dat = 'single_weibull.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title 'Single-particle crushing: 50 particles of 0.6 mm'
set xlabel 'strength F/d^2 at breakage, MPa'
set ylabel 'survival probability'
set yrange [0:1.02]
set xrange [0:316.383]
set key top right
set samples 300
# input sigma0 is at d_ref; the fit's at the tested diameter (equal when d = d_ref)
plot dat index 0 using 1:2 with points pt 7 ps 1 lc rgb '#0072B2' title 'measured (median ranks)', \
     exp(-(x/170.230162)**4.300543) with lines lw 2.5 lc rgb '#D55E00' title 'fit: m = 4.30, {/Symbol s}_0 = 170.2 MPa', \
     exp(-(x/170)**4.2) with lines lw 1.5 dt 2 lc rgb 'black' title 'input: m = 4.20, {/Symbol s}_0 = 170 MPa'
unset output
