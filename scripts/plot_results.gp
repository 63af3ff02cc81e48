# The cost figures of docs/results.md, from the CSVs of scripts/results_tables.py and
# scripts/compile_bench.sh: results/fig2.png (evaluate + solve versus modes, each solver),
# growth.png (versus the body count), effects.png, scalar.png, compile.png.
# Usage: gnuplot scripts/plot_results.gp
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) { set terminal pngcairo size 900,560 font ",10" } else { set terminal png size 900,560 }
set datafile separator ","
set grid
set key top left

set output "results/fig2.png"
set title "One evaluation + solve of the ten-link pendulum (the seed's Fig. 2), medians"
set xlabel "modal coordinates per link"
set ylabel "time [µs]"
set logscale y
set xrange [-2:66]
plot "results/fig2.csv" u 1:3 w lp pt 7 lw 2 lc rgb "#7f7f7f" t "conventional, dense LU", \
     "" u 1:4 w lp pt 5 lw 2 lc rgb "#ff7f0e" t "conventional, sparse LU (COLAMD)", \
     "" u 1:5 w lp pt 9 lw 2 lc rgb "#1f77b4" t "condensed, dense (Eq. 1)", \
     "" u 1:6 w lp pt 11 lw 2 lc rgb "#d62728" t "condensed, structured", \
     "" u 1:2 w lp pt 1 lw 1 dt 2 lc rgb "black" t "evaluation alone"

set output "results/growth.png"
set title "Growth with the body count, 8 modes per link, medians"
set xlabel "links"
set logscale xy
set xrange [0.8:250]
plot "results/growth.csv" u 1:2 w lp pt 11 lw 2 lc rgb "#d62728" t "evaluate + condensed structured", \
     "" u 1:3 w lp pt 5 lw 2 lc rgb "#ff7f0e" t "evaluate + conventional sparse LU", \
     "" u 1:4 w lp pt 7 lw 2 lc rgb "#7f7f7f" t "evaluate + conventional dense LU", \
     "" u 1:5 w lp pt 9 lw 2 lc rgb "#2ca02c" t "generalized-alpha step (1 ms)", \
     "" u 1:($1*1.0) w l dt 3 lc rgb "black" t "slope 1 (linear)"
unset logscale
unset xrange

set output "results/effects.png"
set title "Cost of each effect: one generalized-alpha step (1 ms), ten links, 8 modes"
set style data histograms
set style fill solid 0.8 border -1
set boxwidth 0.7
set xtics rotate by -25 left font ",9"
set xlabel ""
set ylabel "time per step [µs]"
set key off
set yrange [0:*]
plot "results/effects.csv" every ::1 u 2:xtic(1) lc rgb "#1f77b4"

set output "results/scalar.png"
set title "float against double, ten links"
set key top left
set xtics norotate
plot "results/scalar.csv" every ::1 u 3:xtic(sprintf("%s %d modes", strcol(1) eq "genalpha_step" ? "GA step" : "eval + solve", $2)) t "double" lc rgb "#1f77b4", \
     "" every ::1 u 4 t "float" lc rgb "#ff7f0e"

set output "results/compile.png"
set title "Compile time of the pendulum translation unit (-O3 -march=native)"
set ylabel "wall [s]"
set y2label "peak compiler memory [MiB]"
set y2tics
set y2range [0:*]
set ylabel "CPU [s]"
set xtics rotate by -30
plot "results/compile_times.csv" every ::1 u 6:xtic(sprintf("%d, %s, %s", $1, strcol(2), strcol(5))) t "CPU time" lc rgb "#1f77b4", \
     "" every ::1 u 4 axes x1y2 t "peak memory" lc rgb "#ff7f0e"
