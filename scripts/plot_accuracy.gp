# Error against cost of the accuracy-versus-time study, one panel per pendulum: tip error (max over
# the horizon, against the all-mode reference) versus wall time per simulated second, one marker per
# configuration (colour: reduction method; shape: integrator; GA-RT, GA-RT1: generalized-alpha's fixed-cost scheme with two and one Newton iterations), the Pareto front drawn and labelled.
# Usage: gnuplot scripts/plot_accuracy.gp   (reads results/accuracy_vs_time.csv, written by
# build/release/bench/accuracy_vs_time; writes results/accuracy_vs_time.png)
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) { set terminal pngcairo size 1400,760 font ",10" } else { set terminal png size 1400,760 }
set output "results/accuracy_vs_time.png"
set datafile separator ","
set logscale xy
set format x "10^{%T}"
set format y "10^{%T}"
set xlabel "wall time per simulated second [s]"
set ylabel "max tip error over the horizon [m]"
set grid
set key outside below center horizontal maxrows 4 font ",9" spacing 0.9 width -2
f = "results/accuracy_vs_time.csv"
# rows of one scene, method and integrator that ran (status ok)
sel(scene, m, i) = sprintf("< awk -F, '$1==\"%s\" && $2==\"%s\" && $4==\"%s\" && $6==\"ok\"' %s", scene, m, i, f)
front(scene) = sprintf("< awk -F, '$1==\"%s\" && $12==1' %s | sort -t, -k10 -g", scene, f)
set multiplot layout 1,2
do for [sc in "single ten_link"] {
  set title (sc eq "single" ? "single flexible pendulum, 2 s" : "ten-link flexible pendulum, 1 s")
  plot sel(sc, "normal", "GA") u 10:7 w p pt 7 ps 0.8 lc rgb "#2ca02c" t "normal modes, GA", \
       sel(sc, "normal", "GA-RT") u 10:7 w p pt 8 ps 0.9 lc rgb "#2ca02c" t "normal modes, GA-RT", \
       sel(sc, "normal", "GA-RT1") u 10:7 w p pt 12 ps 0.9 lc rgb "#2ca02c" t "normal modes, GA-RT1", \
       sel(sc, "normal", "RK4") u 10:7 w p pt 5 ps 0.8 lc rgb "#2ca02c" t "normal modes, RK4", \
       sel(sc, "normal", "DOPRI5") u 10:7 w p pt 9 ps 0.9 lc rgb "#2ca02c" t "normal modes, DOPRI5", \
       sel(sc, "CB", "GA") u 10:7 w p pt 7 ps 0.8 lc rgb "#1f77b4" t "CB, GA", \
       sel(sc, "CB", "GA-RT") u 10:7 w p pt 8 ps 0.9 lc rgb "#1f77b4" t "CB, GA-RT", \
       sel(sc, "CB", "GA-RT1") u 10:7 w p pt 12 ps 0.9 lc rgb "#1f77b4" t "CB, GA-RT1", \
       sel(sc, "CB", "RK4") u 10:7 w p pt 5 ps 0.8 lc rgb "#1f77b4" t "CB, RK4", \
       sel(sc, "CB", "DOPRI5") u 10:7 w p pt 9 ps 0.9 lc rgb "#1f77b4" t "CB, DOPRI5", \
       sel(sc, "ECB", "GA") u 10:7 w p pt 7 ps 0.8 lc rgb "#d62728" t "ECB, GA", \
       sel(sc, "ECB", "GA-RT") u 10:7 w p pt 8 ps 0.9 lc rgb "#d62728" t "ECB, GA-RT", \
       sel(sc, "ECB", "GA-RT1") u 10:7 w p pt 12 ps 0.9 lc rgb "#d62728" t "ECB, GA-RT1", \
       sel(sc, "ECB", "RK4") u 10:7 w p pt 5 ps 0.8 lc rgb "#d62728" t "ECB, RK4", \
       sel(sc, "ECB", "DOPRI5") u 10:7 w p pt 9 ps 0.9 lc rgb "#d62728" t "ECB, DOPRI5", \
       front(sc) u 10:7 w steps lw 1.5 lc rgb "black" t "Pareto front", \
       front(sc) u 10:7:(sprintf(" %s %s %s %s", strcol(2), strcol(3), strcol(4), strcol(5))) w labels left offset 0.3,0.4 font ",7" notitle
}
unset multiplot
