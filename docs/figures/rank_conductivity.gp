# rank_conductivity.gp - conductivity against time per candidate
# drawn by `propcond plot` from r.h5
# Restyle and redraw: cd to this directory, edit, run `gnuplot rank_conductivity.gp`.
# The data are in rank_conductivity.dat, one block per curve (`index N`), SI values converted
# to the units named on the axes.
set terminal pngcairo size 800,600 enhanced font 'DejaVu Sans,11' background rgb 'white'
set output 'rank_conductivity.png'
dat = 'rank_conductivity.dat'
set datafile missing 'NaN'
set grid lc rgb '#d8d8d8' lw 1
set border lw 1.2
set key box lt 1 lc rgb '#aaaaaa' opaque samplen 2.5 spacing 1.1
set title "Conductivity over the life (pack response: analytic no-DEM estimate)" noenhanced
set xlabel 'time, days (log scale)'
set ylabel 'conductivity, md ft (log scale)'
set logscale xy
set format y '10^{%L}'
set key outside right top font ',8' spacing 0.95 samplen 3
set rmargin 30
set arrow from 0.138982325, graph 0 to 0.138982325, graph 1 nohead dt 3 lc rgb '#888888'
set arrow from 123.985951, graph 0 to 123.985951, graph 1 nohead dt 3 lc rgb '#888888'
set arrow from 162.70054, graph 0 to 162.70054, graph 1 nohead dt 3 lc rgb '#888888'
set arrow from 213.503751, graph 0 to 213.503751, graph 1 nohead dt 3 lc rgb '#888888'
# dotted verticals: the schedule's phase changes; key: rank. name
set xrange [0.000694444444:7305]
plot dat index 0 using 1:2 with lines lw 2 dt 1 lc rgb '#0072B2' title '16. white sand 20/40' noenhanced, \
     dat index 1 using 1:2 with lines lw 2 dt 2 lc rgb '#0072B2' title '12. white sand 30/50' noenhanced, \
     dat index 2 using 1:2 with lines lw 2 dt 3 lc rgb '#0072B2' title '14. white sand 40/70' noenhanced, \
     dat index 3 using 1:2 with lines lw 2 dt 4 lc rgb '#0072B2' title '19. white sand 100' noenhanced, \
     dat index 4 using 1:2 with lines lw 2 dt 1 lc rgb '#D55E00' title '8. resin-coated sand 20/40' noenhanced, \
     dat index 5 using 1:2 with lines lw 2 dt 2 lc rgb '#D55E00' title '10. resin-coated sand 30/50' noenhanced, \
     dat index 6 using 1:2 with lines lw 2 dt 3 lc rgb '#D55E00' title '13. resin-coated sand 40/70' noenhanced, \
     dat index 7 using 1:2 with lines lw 2 dt 4 lc rgb '#D55E00' title '18. resin-coated sand 100' noenhanced, \
     dat index 8 using 1:2 with lines lw 2 dt 1 lc rgb '#009E73' title '3. LWC 20/40' noenhanced, \
     dat index 9 using 1:2 with lines lw 2 dt 2 lc rgb '#009E73' title '6. LWC 30/50' noenhanced, \
     dat index 10 using 1:2 with lines lw 2 dt 3 lc rgb '#009E73' title '11. LWC 40/70' noenhanced, \
     dat index 11 using 1:2 with lines lw 2 dt 4 lc rgb '#009E73' title '20. LWC 100' noenhanced, \
     dat index 12 using 1:2 with lines lw 2 dt 1 lc rgb '#CC79A7' title '2. intermediate ceramic 20/40' noenhanced, \
     dat index 13 using 1:2 with lines lw 2 dt 2 lc rgb '#CC79A7' title '5. intermediate ceramic 30/50' noenhanced, \
     dat index 14 using 1:2 with lines lw 2 dt 3 lc rgb '#CC79A7' title '9. intermediate ceramic 40/70' noenhanced, \
     dat index 15 using 1:2 with lines lw 2 dt 4 lc rgb '#CC79A7' title '17. intermediate ceramic 100' noenhanced, \
     dat index 16 using 1:2 with lines lw 2 dt 1 lc rgb '#E69F00' title '1. bauxite 20/40' noenhanced, \
     dat index 17 using 1:2 with lines lw 2 dt 2 lc rgb '#E69F00' title '4. bauxite 30/50' noenhanced, \
     dat index 18 using 1:2 with lines lw 2 dt 3 lc rgb '#E69F00' title '7. bauxite 40/70' noenhanced, \
     dat index 19 using 1:2 with lines lw 2 dt 4 lc rgb '#E69F00' title '15. bauxite 100' noenhanced, \
     100 with lines lw 1.5 dt 4 lc rgb 'black' title 'threshold 100 md ft'
unset output
