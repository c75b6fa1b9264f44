# plots/paper-relaxation.gp: relaxation time tau = 1/(2 gamma_1) against gas density, for
# the corners of the paper's Sec. IV ranges. Run by sweeps/run.sh as
#   gnuplot -e "data='tables/paper-relaxation.tsv'; out='plots/paper-relaxation'" plots/paper-relaxation.gp
if (!exists("data")) data = "tables/paper-relaxation.tsv"
if (!exists("out")) out = "plots/paper-relaxation"
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set grid
set xlabel "gas number density n_g [m^{-3}]"
set ylabel "relaxation time {/Symbol t} = 1/(2{/Symbol g}_1) [h]"
set y2label "{/Symbol t} [yr]"
# y in hours, y2 the same range in years (log axes cannot be linked)
set yrange [0.05:1e7]
set logscale y2
set y2range [0.05/8766.0:1e7/8766.0]
set y2tics
set format y2 "10^{%L}"
set ytics nomirror
set key outside right top box title "{/Symbol s}, {/Symbol r}, T_g"
set title "Dust temperature relaxation time, m_g = 40 g/mol (paper Sec. IV)"
# the paper's quoted ranges as arrows at the left
hour = 1.0; year = 8766.0
set object 1 rect from graph 0, first 0.2 to graph 0.015, first 100*year fc rgb "#1f77b4" fs solid 0.5 noborder
set object 2 rect from graph 0.015, first 1.5 to graph 0.03, first 450*year fc rgb "#d62728" fs solid 0.5 noborder
set label 1 "bars at left: paper's 0.2 h-100 yr (1 {/Symbol m}m, blue) and 1.5 h-450 yr (5 {/Symbol m}m, red)" at graph 0.04, graph 0.04 font ",9"
sel(s, r, t) = (abs(column("sigma_m") - s) < 1e-3*s && column("rho_kg_m3") == r && column("T_g_K") == t) ? column("tau_h") : NaN
# corner i = 0..7: sigma = 1 or 5 um (colour), rho = 1000 or 3000 (solid, dashed), T_g = 50 or 400 K
# (circles, squares)
do for [i=0:7] {
  p = (i%2 ? 5 : 7); d = ((i/2)%2 ? 2 : 1); c = (i/4 ? "#d62728" : "#1f77b4")
  set linetype i+1 lw 2 pt p dt d lc rgb c
}
S(i) = (i/4 ? 5e-6 : 1e-6); R(i) = ((i/2)%2 ? 3000 : 1000); T(i) = (i%2 ? 400 : 50)
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1100,720 font ",11" } else { set terminal pdfcairo size 11in,7.2in font ",11" }
  set output out.".".fmt
  plot for [i=0:7] data using (column("n_g_m3")):(sel(S(i), R(i), T(i))) smooth unique \
       with linespoints lt i+1 title sprintf("%g {/Symbol m}m, %g kg/m^3, %g K", S(i)*1e6, R(i), T(i))
  unset output
}
