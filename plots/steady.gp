# plots/steady.gp: the kinetic theory's steady state for the paper's Fig. 1 mixture (n_k = k^-3,
# k <= 669, gamma_01 = T_g^(-3/2)/2): T_1/T_g from the cubic (Eq. x, lines) and the full
# K-species solution (Eq. Tsteady, points) against epsilon, for each T_g.
if (!exists("data")) data = "tables/steady.tsv"
if (!exists("out")) out = "plots/steady"
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
set grid
set xlabel "restitution coefficient {/Symbol e}"
set ylabel "T_1 / T_g"
set yrange [0:1.05]
set key outside right top box title "T_g (reduced)"
set title "Steady granular temperature of the Fig. 1 mixture: lines cubic Eq. x, points full system Eq. Tsteady"
do for [i=0:8] { c = hsv2rgb(0.83*i/8.0, 0.85, 0.8); set linetype i+1 lw 2 lc rgb c }
near(a, b) = abs(a - b) <= 1e-6 * abs(b)
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1100,700 font ",11" } else { set terminal pdfcairo size 11in,7in font ",11" }
  set output out.".".fmt
  plot for [i=0:8] data using (column("collisions.epsilon")):(near(column("T_g"), 10**(-1 + i/4.0)) ? column("B") : NaN) \
         smooth unique with lines lw 2 lt i+1 title sprintf("%.3g", 10**(-1 + i/4.0)), \
       for [i=0:8] data using (column("collisions.epsilon")):(near(column("T_g"), 10**(-1 + i/4.0)) ? column("T1_full")/column("T_g") : NaN) \
         with points pt 7 lt i+1 notitle
  unset output
}
