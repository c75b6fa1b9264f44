# plots/mmsn.gp: the minimum-mass solar nebula midplane against radius: the critical
# diameter sigma_c (left) and the relaxation time tau for three grain sizes (right).
if (!exists("data")) data = "tables/mmsn.tsv"
if (!exists("out")) out = "plots/mmsn"
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set grid
set xlabel "distance from the Sun r [AU]"
sel(s, col) = (abs(column("sigma_m") - s) < 1e-3 * s) ? column(col) : NaN
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1400,620 font ",11" } else { set terminal pdfcairo size 14in,6.2in font ",11" }
  set output out.".".fmt
  set multiplot layout 1,2 title "MMSN midplane (T = 280 K r^{-1/2}, {/Symbol S}_g = 1700 g cm^{-2} r^{-3/2}, {/Symbol m} = 2.34): silicate grains, dust/gas mass 0.01, {/Symbol e} = 0.5" font ",10"
  set title "critical diameter (smaller grains bounce)"
  set ylabel "{/Symbol s}_c [{/Symbol m}m]"
  set key top left box
  plot data using (column("r_AU")):(sel(1e-6, "sigma_c_um")) smooth unique with linespoints lw 2 pt 7 lc rgb "#1f77b4" title "{/Symbol s}_c: T_1({/Symbol s}_c) = W_{ad}({/Symbol s}_c)"
  set title "dust temperature relaxation time"
  set ylabel "{/Symbol t} = 1/(2{/Symbol g}_1) [yr]"
  set key top left box
  plot for [i=0:2] data using (column("r_AU")):(sel(10**(i-7.0), "tau_yr")) smooth unique with linespoints lw 2 pt 7 \
       title sprintf("{/Symbol s} = %g {/Symbol m}m", 10**(i-1.0))
  unset multiplot
  unset output
}
