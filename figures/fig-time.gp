# figures/fig-time.gp: T_k(t) for the three parameter sets of a figure, one panel a set: the
# DSMC as points and the theory's evolve (Eq. sys) as lines of the same colour on the same
# axes, the analytic T_1 dashed black. A species whose DSMC time average has a relative error
# (rel_err = T_k_err/T_k of the set's average or deviation block) above maxerr is drawn as
# theory only, its DSMC left out and its error named in the key. Loaded by figures/fig1a.gp,
# fig1b.gp, fig2.gp, which set: ttl (title), sets (labels of the three sets, no spaces), ks
# (the species k of the columns), note (parameters line). Blocks of set p: 4p the DSMC, 4p+1
# the evolve, 4p+2 the analytic T_1, 4p+3 the DSMC's averages. Optional: son = 1 (Fig. 2),
# five blocks a set (dsmc, evolve, analytic, the Sonine closure's evolve, the deviations of
# both theories from the DSMC): each set's panel adds the Sonine T_k(t) dotted, and a fourth
# panel the deviations.
if (!exists("son")) son = 0
stride = son ? 5 : 4
avg = son ? 4 : 3
maxerr = 0.02  # the stated level: DSMC species with T_k_err/T_k above it are left out
nk = words(ks)
set datafile separator "\t"
set datafile columnheaders
set grid
colors = "#1f77b4 #ff7f0e #2ca02c #d62728 #9467bd #8c564b"
setcolors = "#000000 #e377c2 #17becf"
array relerr[3*nk]
do for [p=0:2] {
  do for [c=1:nk] {
    undefine STATS_max
    stats data index stride*p+avg using (column("k") == word(ks, c) + 0 ? column("rel_err") : NaN) nooutput
    relerr[p*nk+c] = exists("STATS_max") ? STATS_max : NaN  # NaN: a species without grains
  }
}
noisy(p, c) = !(relerr[p*nk+c] <= maxerr)
species(p, c) = !noisy(p, c) ? sprintf("k = %s", word(ks, c)) : relerr[p*nk+c] == relerr[p*nk+c] ? \
  sprintf("k = %s: theory only, DSMC error %.1f %%", word(ks, c), 100*relerr[p*nk+c]) : sprintf("k = %s: theory only, no DSMC grains", word(ks, c))
set key inside top right vertical opaque font ",9" samplen 2
set offsets 0, 0, graph 0.04, graph 0.04
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size (son ? 1400 : 2100),(son ? 1300 : 760) font ",11" } else { set terminal pdfcairo size (son ? 14 : 21)*1in,(son ? 13 : 7.6)*1in font ",11" }
  set output out.".".fmt
  set multiplot layout (son ? 2 : 1),(son ? 2 : 3) title ttl."\n{/*0.8 ".note."}\n".sprintf("{/*0.8 DSMC points left out (theory only) for the species whose DSMC time average over t > transient has an error T_k\\_err/T_k above %g %%}", 100*maxerr)
  set xlabel "t [reduced units]"
  set ylabel "T_k"
  do for [p=0:2] {
    set title word(sets, p+1).": DSMC (points), theory (".(son ? "Maxwellian solid, Sonine dotted" : "lines")."), analytic T_1 (dashed)" font ",10"
    # the Sonine closure's T_k(t) dotted when son (else undefined: gnuplot runs a data plot's
    # empty iteration once)
    plot for [c=2:nk+1] data index stride*p using 1:(noisy(p, c-1) ? NaN : column(c)) with points pt 7 ps 0.45 lc rgb word(colors, c-1) notitle, \
         for [c=2:nk+1] data index stride*p+1 using 1:c with lines lw 2 lc rgb word(colors, c-1) title species(p, c-1), \
         for [c=2:nk+1] data index stride*p+(son ? 3 : 1) using (son ? $1 : NaN):c with lines dt 3 lw 2.5 lc rgb word(colors, c-1) notitle, \
         data index stride*p+2 using 1:2 with lines dt 2 lw 2 lc rgb "black" title "analytic T_1", \
         NaN with points pt 7 ps 0.6 lc rgb "black" title "DSMC (points, the species' colour)"
  }
  if (son) {
    set title "steady T_k: theory against the DSMC (averages over t > 5), DSMC error bars"
    set xlabel "k"
    set ylabel "T_k(theory)/T_k(DSMC) - 1 [%]"
    set logscale x
    set xrange [0.9:25]
    plot 0 with lines lc rgb "gray" notitle, \
         for [p=0:2] data index stride*p+4 using 1:(100*column("dev_maxwell")):(100*column("rel_err")) with yerrorlines lw 2 pt 7 lc rgb word(setcolors, p+1) title "Maxwellian, ".word(sets, p+1), \
         for [p=0:2] data index stride*p+4 using 1:(100*column("dev_sonine")) with linespoints dt 2 lw 2 pt 6 ps 1.5 lc rgb word(setcolors, p+1) title "Sonine, ".word(sets, p+1)
    unset logscale x
    set autoscale x
  }
  unset multiplot
  unset output
}
