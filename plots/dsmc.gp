# plots/dsmc.gp: DSMC against the kinetic theory for a 10-species Fig. 1 mixture: the monomer
# temperature T_1/T_g (points with batch-means error bars) and the theory's full steady state
# (Eq. Tsteady, lines), against epsilon for each T_g.
if (!exists("data")) data = "tables/dsmc.tsv"
if (!exists("out")) out = "plots/dsmc"
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
set grid
set xlabel "restitution coefficient {/Symbol e}"
set ylabel "T_1 / T_g"
set key top left box title "T_g (reduced)"
set title "DSMC (points, 1 {/Symbol s} batch-means errors) vs kinetic theory Eq. Tsteady (lines), k = 1..10, N_1 = 2x10^4"
set xrange [0.15:0.95]
tg(i) = (i == 0 ? 0.5 : i == 1 ? 1.0 : 2.0)
do for [i=0:2] { c = hsv2rgb(0.65*i/2.0, 0.85, 0.8); set linetype i+1 lw 2 pt 7 lc rgb c }
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1000,680 font ",11" } else { set terminal pdfcairo size 10in,6.8in font ",11" }
  set output out.".".fmt
  plot for [i=0:2] data using (column("collisions.epsilon")):(column("gas.T_g") == tg(i) ? column("first_T_k_theory")/tg(i) : NaN) \
         smooth unique with lines lt i+1 title sprintf("%g", tg(i)), \
       for [i=0:2] data using (column("collisions.epsilon")):(column("gas.T_g") == tg(i) ? column("first_T_k")/tg(i) : NaN):(column("first_T_k_err")/tg(i)) \
         with yerrorbars lt i+1 notitle
  unset output
}
