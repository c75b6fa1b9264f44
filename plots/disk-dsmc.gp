# plots/disk-dsmc.gp: DSMC of MRN bins in the MMSN midplane (tables/disk-dsmc.tsv) against the
# kinetic theory of the same bins at 1 AU. Left and middle: 1 - T_k/T_g against the grain
# diameter at dust-to-gas mass ratio 10 and 100, DSMC with its error bar (T_K_err) for the
# bins whose error is reliable (err_flag = 0), the theory as a line. Right:
# (T_k - T_k,theory)/T_K_err for every kept bin at 10, 30 and 100, open symbols where
# err_flag = 1 (a window too short for the bin: its error bar is not to be trusted).
# Bins with fewer than dsmc.min_grains grains are not simulated.
if (!exists("data")) data = "tables/disk-dsmc.tsv"
if (!exists("out")) out = "plots/disk-dsmc"
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
set grid
set logscale x
set format x "10^{%L}"
set xlabel "grain diameter {/Symbol s}_k [{/Symbol m}m]"
near(a, b) = abs(log10(a) - log10(b)) < 1e-6
at(d, v) = near(column("disk.dust_to_gas"), d) ? v : NaN
ok(v) = column("err_flag") == 0 ? v : NaN
bad(v) = column("err_flag") != 0 ? v : NaN
z = '(column("T_K") - column("T_K_theory")) / column("T_K_err")'
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1800,620 font ",11" } else { set terminal pdfcairo size 18in,6.2in font ",11" }
  set output out.".".fmt
  set multiplot layout 1,3 title "DSMC against the kinetic theory at 1 AU: MRN dust (the bins with >= 100 grains, N_1 = 5{/Symbol \264}10^4), MMSN midplane, silicate, {/Symbol e} = 0.5" font ",10"
  do for [q=1:2] {
    d = (q == 1) ? 10 : 100
    set title sprintf("dust/gas mass %g (bins with reliable errors)", d)
    set ylabel "1 - T_k/T_g"
    set key top right box font ",9"
    plot data using (column("sigma_m")*1e6):(ok(at(d, 1 - column("T_K_theory")/column("T_g_K")))) smooth unique with lines lw 2 lc rgb "black" title "kinetic theory (steady, same bins)", \
         data using (column("sigma_m")*1e6):(ok(at(d, 1 - column("T_over_T_g")))):(ok(at(d, column("T_K_err")/column("T_g_K")))) with yerrorbars pt 7 ps 1 lc rgb "#d62728" title "DSMC"
  }
  set title "DSMC - theory in units of the DSMC error bar (every kept bin)"
  set ylabel "(T_k - T_{k,theory}) / T_{K,err}"
  set yrange [-4:4]
  set key bottom left box font ",9"
  ratio(q) = word("10 30 100", q) + 0
  colour(q) = word("#d62728 #2ca02c #1f77b4", q)
  plot for [q=1:3] data using (column("sigma_m")*1e6):(ok(at(ratio(q), @z))) with points pt 7 ps 1.2 lc rgb colour(q) title sprintf("dust/gas %d", ratio(q)), \
       for [q=1:3] data using (column("sigma_m")*1e6):(bad(at(ratio(q), @z))) with points pt 6 ps 1.2 lc rgb colour(q) title (q == 1 ? "open: err\\_flag = 1" : ""), \
       2 with lines dt 2 lc rgb "grey" notitle, -2 with lines dt 2 lc rgb "grey" notitle
  unset multiplot
  unset output
}
