# plots/disk-mmsn.gp: MRN dust in the MMSN midplane (steady, 48 bins, tables/disk-mmsn.tsv).
# Left: 1 - T_k/T_g against the grain diameter for each dust-to-gas mass ratio, lines at 1 AU,
# circles at 0.1 AU and crosses at 100 AU (they fall on the lines: with a constant epsilon the steady
# T_k/T_g does not depend on r). Middle: the fraction of pairs of bins that bounce and the
# collision-weighted fraction of collisions that stick, against r. Right: the critical size
# against r, monodisperse (sigma_c of tables/mmsn.tsv, estimate) and polydisperse (the
# smallest MRN bin that sticks to itself, sigma_stick_self_m).
if (!exists("data")) data = "tables/disk-mmsn.tsv"
if (!exists("out")) out = "plots/disk-mmsn"
if (!exists("mono")) mono = system("dirname '".data."'")."/mmsn.tsv" # beside the table
have_mono = system("[ -r '".mono."' ] && echo 1 || echo 0") + 0
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
set grid
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
near(a, b) = abs(log10(a) - log10(b)) < 1e-4 # the values are 0.2 dex apart or more
# the columns the panels use, read once into datablocks (the table has a row per bin):
# $bins: r_AU dust_to_gas sigma_m 1-T_over_T_g (the difference taken before the table's
# six digits); $points (the first bin of each point): r_AU
# dust_to_gas bounce_pair_fraction bounce_collision_fraction f_stick_collisions
# sigma_stick_self_m
set table $bins
plot data using (column("disk.r_AU")):(column("disk.dust_to_gas")):(column("sigma_m")):(1 - column("T_over_T_g")) with table
set table $points
plot data using (column("disk.r_AU")):(column("disk.dust_to_gas")):(column("bounce_pair_fraction")):(column("bounce_collision_fraction")):(column("f_stick_collisions")):(column("sigma_stick_self_m")):(column("k")) with table
unset table
# without tables/mmsn.tsv (sweeps/mmsn.ini) the monodisperse curve is left out
if (have_mono) {
  set table $mono
  plot mono using (column("r_AU")):(column("sigma_m")):(column("sigma_c_um")) with table
  unset table
} else {
  set print $mono
  print "NaN NaN NaN"
  unset print
}
set datafile separator whitespace
unset datafile columnheaders
at(r, d, c) = (near($1, r) && near($2, d)) ? column(c) : NaN
first(d, c) = ($7 == 1 && near($2, d)) ? column(c) : NaN
ratio(j) = 10**(-2 + 0.5 * j)
colour(j) = hsv2rgb(0.75 * j / 8.0, 0.85, 0.85)
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1800,620 font ",11" } else { set terminal pdfcairo size 18in,6.2in font ",11" }
  set output out.".".fmt
  set multiplot layout 1,3 title "MMSN midplane (T = 280 K r^{-1/2}, {/Symbol S}_g = 1700 g cm^{-2} r^{-3/2}, {/Symbol m} = 2.34), MRN dust dn/d{/Symbol s} ~ {/Symbol s}^{-3.5}, 48 bins from 5 nm to 10 {/Symbol m}m radius, silicate (Y = 54 GPa, {/Symbol r} = 2650 kg/m^3, {/Symbol c} = 0.025 J/m^2), {/Symbol e} = 0.5" font ",10"
  set title "steady dust temperature (lines: 1 AU; o 0.1 AU, x 100 AU)"
  set xlabel "grain diameter {/Symbol s}_k [{/Symbol m}m]"
  set ylabel "1 - T_k/T_g"
  set xrange [0.008:800]
  set key right center box font ",9" title "dust/gas mass"
  plot for [j=0:8] $bins using ($3*1e6):(at(1, ratio(j), 4)) smooth unique with lines lw 2 lc rgb colour(j) title sprintf("%.3g", ratio(j)), \
       for [j=0:8] $bins using ($3*1e6):(at(0.1, ratio(j), 4)) every 3 with points pt 6 ps 1.2 lc rgb colour(j) notitle, \
       for [j=0:8] $bins using ($3*1e6):(at(100, ratio(j), 4)) every 3::1 with points pt 2 ps 1.2 lc rgb colour(j) notitle
  set title "bouncing and sticking of MRN bins (dust/gas mass 0.01 and 100)"
  set xlabel "distance from the Sun r [AU]"
  set xrange [*:*]
  set ylabel "fraction"
  set logscale y
  set yrange [1e-3:1.5]
  set key bottom left box font ",9" notitle
  plot $points using 1:(first(0.01, 3)) smooth unique with linespoints lw 2 pt 7 lc rgb "#1f77b4" title "pairs of bins that bounce (0.01)", \
       $points using 1:(first(100, 3)) smooth unique with points pt 6 ps 1.6 lc rgb "#1f77b4" title "pairs of bins that bounce (100)", \
       $points using 1:(first(0.01, 4)) smooth unique with linespoints lw 2 pt 5 lc rgb "#d62728" title "collisions between bouncing pairs (0.01)", \
       $points using 1:(first(0.01, 5)) smooth unique with linespoints lw 2 pt 9 lc rgb "#2ca02c" title "collisions that stick (0.01)", \
       $points using 1:(first(100, 5)) smooth unique with points pt 8 ps 1.6 lc rgb "#2ca02c" title "collisions that stick (100)"
  set title "critical size: smaller grains bounce off their own size"
  set ylabel "diameter [{/Symbol m}m]"
  set yrange [5e-3:0.3]
  set key top right box font ",9"
  plot $mono using 1:(abs($2 - 1e-6) < 1e-9 ? $3 : NaN) smooth unique with linespoints lw 2 pt 7 lc rgb "black" title "monodisperse {/Symbol s}_c: T_1 = W_{ad} (estimate, mmsn.tsv)", \
       $points using 1:(first(0.01, 6)*1e6) smooth unique with steps lw 2 lc rgb "#ff7f0e" title "MRN: smallest bin that sticks to itself (0.01)", \
       $points using 1:(first(100, 6)*1e6) smooth unique with points pt 6 ps 1.6 lc rgb "#9467bd" title "MRN: the same at dust/gas 100"
  unset multiplot
  unset output
}
