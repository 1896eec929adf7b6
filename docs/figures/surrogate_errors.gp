# surrogate_errors.gp - measured K/K0 error of the chosen surrogate per stress band
# drawn by `propcond plot` from s/surrogate.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot surrogate_errors.gp`.
# The data are in surrogate_errors.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'surrogate_errors.png'
dat = 'surrogate_errors.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title "Surrogate mcdowell_elastic/gp: error of K/K_0 per stress band (labels: LOO records)" noenhanced
set ylabel 'RMSE of K/K_0 (absolute)'
set xlabel 'stress band'
set yrange [0:*]
set style data histograms
set style histogram clustered gap 1.5
set style fill solid 0.8 border -1
set boxwidth 0.9
set key top right
plot dat index 0 using 2:xtic(1) lc rgb '#0072B2' title 'leave-one-grid-point-out', \
     '' index 0 using 4 lc rgb '#009E73' title 'in-sample', \
     '' index 0 using 5 lc rgb '#999999' title 'DEM seed scatter (floor)', \
     '' index 0 using ($0-0.3):($2):(sprintf('n=%d', $6)) with labels offset 0,0.7 font ',9' notitle
unset output
