# plots/cloud.gp: a molecular-cloud core at T_g = 10 K, (grain diameter, n_g) plane. Left: the
# fraction of collisions that stick, with the critical diameter; right: the relaxation time.
if (!exists("data")) data = "tables/cloud.tsv"
if (!exists("out")) out = "plots/cloud"
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
set xlabel "grain diameter {/Symbol s} [{/Symbol m}m]"
set ylabel "gas number density n_g [m^{-3}]"
set xtics ("10^{-3}" -3, "10^{-2}" -2, "10^{-1}" -1, "1" 0, "10" 1)
set ytics ("10^{9}" 9, "10^{10}" 10, "10^{11}" 11, "10^{12}" 12, "10^{13}" 13)
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1500,620 font ",11" } else { set terminal pdfcairo size 15in,6.2in font ",11" }
  set output out.".".fmt
  set multiplot layout 1,2 title "Cold molecular-cloud core: T_g = 10 K, H_2 (2.016 g/mol), dust/gas mass 0.01, silicate (Y = 54 GPa, {/Symbol r} = 2650 kg/m^3, {/Symbol c} = 0.025 J/m^2), {/Symbol e} = 0.5" font ",10"
  set title "fraction of collisions that stick"
  set cblabel "f_{stick} = 1 - exp(-W_{ad}/T_1)"
  set cbrange [0:1]
  set palette defined (0 "#2166ac", 0.5 "#f7f7f7", 1 "#b2182b")
  set key bottom right opaque box
  plot data using (log10(column("sigma_m")*1e6)):(log10(column("n_g_m3"))):(column("f_stick")) with image notitle, \
       data using (log10(column("sigma_c_m")*1e6)):(log10(column("n_g_m3"))) with lines lw 3 lc rgb "black" title "{/Symbol s}_c (T_1 = W_{ad})"
  set title "relaxation time {/Symbol t} = 1/(2{/Symbol g}_1)"
  set cblabel "log_{10} {/Symbol t} [yr]"
  set cbrange [*:*]
  set palette rgbformulae 21,22,23
  unset key
  plot data using (log10(column("sigma_m")*1e6)):(log10(column("n_g_m3"))):(log10(column("tau_yr"))) with image notitle
  unset multiplot
  unset output
}
