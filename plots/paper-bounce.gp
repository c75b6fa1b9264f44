# plots/paper-bounce.gp: bounce or stick, T_1/W_ad against grain diameter, at T_g = 300 and
# 1500 K for every corner of the paper's material ranges (Sec. IV). Above 1 the monomers
# bounce (Eq. cond). Shaded: the paper's quoted upper limits of the bouncing sizes.
if (!exists("data")) data = "tables/paper-bounce.tsv"
if (!exists("out")) out = "plots/paper-bounce"
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set grid
set xlabel "grain diameter {/Symbol s} [{/Symbol m}m]"
set ylabel "T_1 / W_{ad}   (> 1: bounce, < 1: stick)"
set yrange [1e-6:1e4]
# corner i = 0..23: dust_to_gas (colour) x chi (solid 0.002, dashed 0.025) x Y x rho
D(i) = (i/8 == 0 ? 1e-4 : i/8 == 1 ? 1e-3 : 1e-2)
C(i) = ((i/4)%2 ? 0.025 : 0.002)
Y(i) = ((i/2)%2 ? 3e9 : 1e9)
R(i) = (i%2 ? 3000 : 1000)
do for [i=0:23] {
  d = ((i/4)%2 ? 2 : 1); c = (i/8 == 0 ? "#1f77b4" : i/8 == 1 ? "#2ca02c" : "#d62728")
  set linetype i+1 lw 1.5 dt d lc rgb c
}
near(a, b) = abs(a - b) <= 1e-9 * abs(b)
sel(i, t) = (column("T_g_K") == t && near(column("dust_to_gas"), D(i)) && near(column("chi_J_m2"), C(i)) \
             && near(column("Y_Pa"), Y(i)) && column("rho_kg_m3") == R(i)) ? 1.0/column("W_ad_over_T1") : NaN
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1400,650 font ",11" } else { set terminal pdfcairo size 14in,6.5in font ",11" }
  set output out.".".fmt
  set multiplot layout 1,2 title "Bounce or stick (Eq. cond): 24 material corners, Y = 1-3 GPa, {/Symbol r} = 1000-3000 kg/m^3, {/Symbol n} = 0.25, {/Symbol e} = 0.5"
  do for [t in "300 1500"] {
    lo = (t eq "300" ? 0.01 : 0.1); hi = (t eq "300" ? 1 : 5)
    set object 1 rect from first lo, graph 0 to first hi, graph 1 fc rgb "#eeeeee" fs solid 1 noborder behind
    set title sprintf("T_g = %s K (shaded: paper's bouncing limit %g-%g {/Symbol m}m)", t, lo, hi)
    set key bottom left box font ",9"
    plot for [i=0:23] data using (column("sigma_m")*1e6):(sel(i, t+0)) smooth unique with lines lt i+1 \
           title (i%4 == 0 ? sprintf("n_1/n_g = %g, {/Symbol c} = %g J/m^2", D(i), C(i)) : ""), \
         1 with lines lw 2 lc rgb "black" notitle
  }
  unset multiplot
  unset output
}
