# dem_breakage_location.gp - breakage events by height in the pack and by radius
# drawn by `propcond plot` from u.h5 + b.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot dem_breakage_location.gp`.
# The data are in dem_breakage_location.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'dem_breakage_location.png'
dat = 'dem_breakage_location.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set multiplot layout 1,2 title 'Where particles broke (events per particle of each region; labels: events / particles)'
set style fill solid 0.75 border -1
set boxwidth 0.7
set yrange [0:*]
set offsets 0.5,0.5,graph 0.15,0
set ylabel 'broken, % of the particles there'
set key top left
set xlabel 'height third, z/h (base to platen)'
plot dat index 0 using ($1+0.000):2:xtic(5) with boxes lc rgb '#D55E00' title 'breakable (b.h5)' noenhanced, \
     dat index 0 using ($1+0.000):2:(sprintf('%d / %d', $3, $4)) with labels offset 0,0.8 font ',9' notitle
unset ylabel
unset key
set xlabel 'radial ring, r/R_{cell} (centre to wall)'
plot dat index 1 using ($1+0.000):2:xtic(5) with boxes lc rgb '#D55E00' title 'breakable (b.h5)' noenhanced, \
     dat index 1 using ($1+0.000):2:(sprintf('%d / %d', $3, $4)) with labels offset 0,0.8 font ',9' notitle
unset multiplot
unset output
