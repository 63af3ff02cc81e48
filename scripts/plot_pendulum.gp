# Tip y of link 10 versus time, conventional and condensed (the seed's Fig. 1).
# Usage: gnuplot scripts/plot_pendulum.gp   (reads results/ten_body_pendulum.csv)
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) { set terminal pngcairo size 900,500 } else { set terminal png size 900,500 }
set output "results/ten_body_pendulum.png"
set datafile separator ","
set key autotitle columnhead top right
set xlabel "t [s]"
set ylabel "tip y of link 10 [m]"
set grid
set title "Ten-link flexible pendulum: conventional vs condensed solve"
plot "results/ten_body_pendulum.csv" using 1:3 with lines lw 3 lc rgb "#1f77b4" title "conventional", \
     "" using 1:9 with lines lw 1.5 dt 2 lc rgb "#d62728" title "condensed (Eq. 1-2, structured)"
