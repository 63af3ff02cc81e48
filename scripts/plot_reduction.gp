# Relative eigenvalue error of Craig-Bampton (CB) and Enhanced Craig-Bampton (ECB) versus the
# number k of kept fixed-interface modes, for modes 1 and 3 of the 20-element steel link.
# Input:  results/reduction_accuracy.csv (written by build/release/examples/reduction_accuracy)
# Output: results/reduction_error.png
# Run from the repository root:  gnuplot scripts/plot_reduction.gp
#
# Normal-mode reduction is not plotted: its eigenvalues are those of the full model, the
# rel_error column is exactly 0 for every k and cannot appear on a log axis.

set encoding utf8
csv = 'results/reduction_accuracy.csv'
png = 'results/reduction_error.png'

if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 900,620 enhanced font 'DejaVu Sans,11'
} else {
  set terminal png size 900,620 enhanced font 'DejaVuSans,11'
}
set output png

set datafile separator ','
set logscale x 2
set logscale y 10
set xrange [1.6:20]
set yrange [1e-13:1e-1]
set xtics (2, 4, 8, 16)
set format y '10^{%L}'
set grid xtics ytics mytics lc rgb '#dddddd'
set xlabel 'kept fixed-interface modes k'
set ylabel '|ω_{red}^2 - ω_{full}^2| / ω_{full}^2'
set title "Steel link, 20 beam elements, clamped at node 0, tip boundary: relative eigenvalue error\n(normal modes: error exactly 0, not shown)"
set key top right box opaque

# Round-off floor of the reference solve (the two members of a degenerate pair differ by ~4e-12).
floor = 1e-11
set arrow from 1.6, floor to 20, floor nohead dt 3 lc rgb '#888888'
set label 'round-off floor of the reference, 10^{-11}' at 2.1, 2.2*floor tc rgb '#666666' font ',9'

# One datablock per curve (gnuplot would break a line at every filtered-out row).
set table $cb1
plot csv skip 1 using 2:(abs($6)) with table if (strcol(1) eq 'CB' && int($3) == 1)
set table $cb3
plot csv skip 1 using 2:(abs($6)) with table if (strcol(1) eq 'CB' && int($3) == 3)
set table $ecb1
plot csv skip 1 using 2:(abs($6)) with table if (strcol(1) eq 'ECB' && int($3) == 1)
set table $ecb3
plot csv skip 1 using 2:(abs($6)) with table if (strcol(1) eq 'ECB' && int($3) == 3)
unset table

set datafile separator whitespace
plot $cb1  using 1:2 with linespoints lw 2 pt 7 lc rgb '#1f77b4'      title 'CB, mode 1', \
     $cb3  using 1:2 with linespoints lw 2 pt 5 lc rgb '#1f77b4' dt 2 title 'CB, mode 3', \
     $ecb1 using 1:2 with linespoints lw 2 pt 7 lc rgb '#d62728'      title 'ECB, mode 1', \
     $ecb3 using 1:2 with linespoints lw 2 pt 5 lc rgb '#d62728' dt 2 title 'ECB, mode 3'
