# plots/disk-evolve.gp: relaxation of MRN bins from T0 = 10 T_g in the MMSN midplane
# (evolve, tables/disk-evolve.tsv): T_k/T_g against time in seconds at 0.3, 1, 10 and 100 AU
# for seven bins, dust-to-gas mass ratio 0.01 (lines) and 100 (circles).
if (!exists("data")) data = "tables/disk-evolve.tsv"
if (!exists("out")) out = "plots/disk-evolve"
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
set grid
set logscale x
set format x "10^{%L}"
set xlabel "time t [s]"
set ylabel "T_k / T_g"
set yrange [0.8:10.5]
near(a, b) = abs(log10(a) - log10(b)) < 1e-6
at(r, d, col) = (near(column("disk.r_AU"), r) && near(column("disk.dust_to_gas"), d) && column("t_s") > 0) ? column(col) / column("T_g_K") : NaN
bins = "1 8 16 24 32 40 48"
label = "10.8nm 32.7nm 116nm 412nm 1.46µm 5.19µm 18.4µm"
radii = "0.3 1 10 100"
colour(j) = hsv2rgb(0.75 * (j - 1) / 6.0, 0.85, 0.8)
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 1500,1000 font ",11" } else { set terminal pdfcairo size 15in,10in font ",11" }
  set output out.".".fmt
  set multiplot layout 2,2 title "Relaxation from T_0 = 10 T_g: MRN dust (48 bins, 5 nm - 10 {/Symbol m}m radius), MMSN midplane, silicate, {/Symbol e} = 0.5; lines: dust/gas mass 0.01, circles: 100" font ",10"
  do for [q=1:4] {
    r = word(radii, q) + 0
    set title sprintf("r = %g AU (T_g = %.4g K)", r, 280 / sqrt(r))
    set key bottom left box font ",9" title "bin diameter"
    plot for [j=1:7] data using (column("t_s")):(at(r, 0.01, "T_".word(bins, j)."_K")) with lines lw 2 lc rgb colour(j) title word(label, j), \
         for [j=1:7] data using (column("t_s")):(at(r, 100, "T_".word(bins, j)."_K")) every 4 with points pt 6 ps 0.8 lc rgb colour(j) notitle
  }
  unset multiplot
  unset output
}
