# plots/disk-cloud.gp: MRN dust in a 10 K molecular-cloud core (steady, tables/disk-cloud.tsv).
# Left: 1 - T_k/T_g against the grain diameter (the same at every n_g: heating and cooling
# both scale as n_g). Middle: the relaxation time of each bin for each n_g. Right: the
# fraction of a bin's collisions with its own size that stick, f_stick_self, beside the
# monodisperse estimator's f_stick at the same n_g = 1e10 m^-3 (tables/cloud.tsv).
if (!exists("data")) data = "tables/disk-cloud.tsv"
if (!exists("out")) out = "plots/disk-cloud"
if (!exists("mono")) mono = system("dirname '".data."'")."/cloud.tsv" # beside the table
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
have_mono = system("[ -r '".mono."' ] && echo 1 || echo 0") + 0
near(a, b) = abs(log10(a) - log10(b)) < 1e-6
# the estimator's f_stick at n_g = 1e10 m^-3 against the diameter in um; without
# tables/cloud.tsv (sweeps/cloud.ini) that curve is left out
set print $mono # a header line first: the datablock is read with columnheaders
print "sigma_um\tf_stick"
if (!have_mono) { print "NaN\tNaN" }
unset print
if (have_mono) {
  set table $mono append separator tab
  plot mono using (column("sigma_m")*1e6):(near(column("n_g_m3"), 1e10) ? column("f_stick") : NaN) with table
  unset table
}
set grid
set logscale x
set format x "10^{%L}"
set xlabel "grain diameter {/Symbol s} [{/Symbol m}m]"
at(n, col) = near(column("disk.n_g_m3"), n) ? column(col) : NaN
colour(j) = hsv2rgb(0.75 * j / 4.0, 0.85, 0.8)
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1800,620 font ",11" } else { set terminal pdfcairo size 18in,6.2in font ",11" }
  set output out.".".fmt
  set multiplot layout 1,3 title "Molecular-cloud core: T_g = 10 K, H_2 (2.016 g/mol), dust/gas mass 0.01, MRN dust (48 bins, 5 nm - 10 {/Symbol m}m radius), silicate (Y = 54 GPa, {/Symbol r} = 2650 kg/m^3, {/Symbol c} = 0.025 J/m^2), {/Symbol e} = 0.5" font ",10"
  set title "steady dust temperature (every n_g)"
  set logscale y
  set format y "10^{%L}"
  set ylabel "1 - T_k/T_g"
  set key top right box font ",9" title "n_g [m^{-3}]"
  plot for [j=0:4] data using (column("sigma_m")*1e6):(1 - at(10**(9 + j), "T_over_T_g")) smooth unique with linespoints lw 2 pt (j + 4) ps 0.8 lc rgb colour(j) title sprintf("10^{%d}", 9 + j)
  set title "relaxation time {/Symbol t}_k = 1/(2{/Symbol g}_k)"
  set ylabel "{/Symbol t}_k [yr]"
  plot for [j=0:4] data using (column("sigma_m")*1e6):(at(10**(9 + j), "tau_s") / 3.15576e7) smooth unique with lines lw 2 lc rgb colour(j) title sprintf("10^{%d}", 9 + j)
  set title "collisions of a size with itself that stick"
  unset logscale y
  set format y "%g"
  set ylabel "f_{stick}"
  set yrange [0:1.05]
  set key bottom right box font ",9" notitle
  plot data using (column("sigma_m")*1e6):(at(1e10, "f_stick_self")) smooth unique with linespoints lw 2 pt 7 lc rgb "#d62728" title "MRN bins: f_{stick}(k, k) at the steady T_k (steady)", \
       $mono using 1:2 smooth unique with linespoints lw 2 pt 6 dt 2 lc rgb "black" title "one size: 1 - exp(-W_{ad}/T_1) (estimate, cloud.tsv)"
  unset multiplot
  unset output
}
