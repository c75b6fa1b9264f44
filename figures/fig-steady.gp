# figures/fig-steady.gp: steady T_k/T_1 against k (run by figures/figures.sh): DSMC with its
# error bars, the full K-species theory (Eq. Tsteady) at the DSMC's K and at K = 669, the
# single equation EqT1 (equipartition, T_k/T_1 = 1) and the Sonine closure at both K (top;
# the four theory curves coincide to the eye, so they are drawn nested: K = 669 as a wide
# band and a narrower line inside it, the DSMC's K as thin lines with markers on top);
# the deviation of both closures' T_k from the DSMC's, with the DSMC's error bars (bottom).
set datafile separator "\t"
set datafile columnheaders
set grid
set logscale x
set xlabel "k (m_k = k m_1)"
set key top left font ",10"
# the k where the theory curves at the DSMC's K carry markers (on the log axis, about evenly)
marked(k) = k == 1 || k == 2 || k == 3 || k == 5 || k == 7 || k == 10 || k == 15 || k == 20 || k == 30 || k == 50 || k == 70 || k == 100
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1000,1000 font ",11" } else { set terminal pdfcairo size 10in,10in font ",11" }
  set output out.".".fmt
  set multiplot layout 2,1 title "Steady T_k/T_1: how close to equipartition\n{/*0.8 n_k = k^{-3}, {/Symbol e} = 0.7, T_g = 1, {/Symbol g}_{01} = T_g^{-3/2}/2, DSMC N_1 = ".(scale eq "paper" ? "3e8" : "1e6").", t in [5, 10] averaged}"
  set title ""
  set ylabel "T_k / T_1"
  plot data index 2 using 1:2 with lines lw 12 lc rgb "#f4b6b6" title "theory, full system, K = 669 (wide band)", \
       data index 5 using 1:2 with lines lw 5 lc rgb "#9467bd" title "Sonine closure, K = 669 (within the band)", \
       data index 1 using 1:2 with lines lw 1.5 lc rgb "#2ca02c" notitle, \
       data index 1 using 1:(marked($1) ? $2 : NaN) with points pt 4 ps 1.6 lw 1.5 lc rgb "#2ca02c" title "theory, full system, K of the DSMC (thin line, squares)", \
       data index 4 using 1:2 with lines lw 1.5 dt 2 lc rgb "#ff7f0e" notitle, \
       data index 4 using 1:(marked($1) ? $2 : NaN) with points pt 2 ps 1.2 lw 1.5 lc rgb "#ff7f0e" title "Sonine closure, K of the DSMC (dashed, crosses)", \
       data index 3 using 1:2 with lines lw 2 dt 2 lc rgb "black" title "single equation EqT1 (T_k = T_1)", \
       data index 0 using 1:(column("N_k") >= 20 ? column(3) : NaN):4 with yerrorbars pt 7 ps 0.6 lc rgb "#1f77b4" title "DSMC, species with N_k >= 20 (1 {/Symbol s} errors)"
  set ylabel "T_k(theory)/T_k(DSMC) - 1 [%]"
  set xrange [0.9:11]
  set key bottom right
  set title "{/*0.9 both closures at the DSMC's K against the DSMC's T_k (species with N_k >= 1000; DSMC 1 {/Symbol s} error bars)}"
  plot 0 with lines lc rgb "gray" notitle, \
       data index 6 using 1:(column("N_k") >= 1000 ? 100*column("dev_maxwell") : NaN):(100*column("rel_err")) with yerrorbars pt 7 ps 0.8 lc rgb "#2ca02c" title "Maxwellian closure", \
       data index 6 using ($1*1.03):(column("N_k") >= 1000 ? 100*column("dev_sonine") : NaN) with points pt 6 ps 1.2 lc rgb "#ff7f0e" title "Sonine closure (shifted right by 3 %)"
  unset multiplot
  unset output
  set autoscale x
  set key top left
}
