# rank_map.gp - ranking metric over particle size and strength
# drawn by `propcond plot` from r.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot rank_map.gp`.
# The data are in rank_map.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'rank_map.png'
dat = 'rank_map.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title "Ranking by mean conductivity: colour = value, label = rank" noenhanced
set xlabel 'median particle diameter d_{50}, mm (log scale)'
set ylabel 'characteristic strength {/Symbol s}_0 at d_{ref}, MPa (log scale)'
set logscale xy
set palette defined (0 '#2166ac', 0.35 '#1b9e77', 0.7 '#e6ab02', 1 '#d7301f')
set cblabel 'conductivity, md ft'
set key bottom right
set logscale cb
set xrange [0.115385:0.949]
set yrange [30.7692:208]
set xtics (0.15, 0.2, 0.3, 0.4, 0.5, 0.7)
set ytics (40, 50, 70, 100, 150, 200)
unset key
plot dat index 0 using 1:2:3 with points pt 7 ps 2.4 lc palette notitle, \
     dat index 0 using 1:2:(sprintf('%d', $4)) with labels left offset 1.3,0 font ',10' notitle
unset output
