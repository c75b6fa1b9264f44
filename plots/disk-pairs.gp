# plots/disk-pairs.gp: the sticking matrix f_stick(k, i) = 1 - exp(-W_ad/T_eff) of the 48 MRN
# bins at 1 AU in the MMSN midplane (steady, output.pairs = 1: tables/disk-pairs.tsv holds the
# pairs k <= i; the map is drawn symmetric). Each cell spans its two bins (logarithmic bins of
# width (2e-5/1e-8)^(1/48) in diameter). The palette turns from blue to red at
# f_stick = 1 - 1/e, where W_ad = T_eff: the blue pairs bounce (bounce = 1).
if (!exists("data")) data = "tables/disk-pairs.tsv"
if (!exists("out")) out = "plots/disk-pairs"
set datafile separator "\t"
set datafile columnheaders
set datafile missing NaN
w = (2e-5 / 1e-8)**(1.0 / 96) # half a bin, as a factor of the diameter
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xrange [1e-8 * 1e6 : 2e-5 * 1e6]
set yrange [1e-8 * 1e6 : 2e-5 * 1e6]
set size ratio -1
set xlabel "grain diameter {/Symbol s}_k [{/Symbol m}m]"
set ylabel "grain diameter {/Symbol s}_i [{/Symbol m}m]"
set cblabel "f_{stick}(k, i) = 1 - exp(-W_{ad}/T_{eff})"
set cbrange [0:1]
set palette defined (0 "#2166ac", 1 - exp(-1) "#f7f7f7", 1 "#b2182b")
set cbtics ("0" 0, "0.2" 0.2, "0.4" 0.4, "0.8" 0.8, "1" 1, "W_{ad} = T_{eff}" 1 - exp(-1))
set style fill solid noborder
sk(c) = column("sigma_k_m") * 1e6
si(c) = column("sigma_i_m") * 1e6
do for [fmt in "png pdf"] {
  if (fmt eq "png") { set terminal pngcairo size 900,800 font ",11" } else { set terminal pdfcairo size 9in,8in font ",11" }
  set output out.".".fmt
  set title "Sticking of MRN bins at 1 AU (MMSN midplane, T_g = 280 K, dust/gas mass 0.01, silicate, {/Symbol e} = 0.5)" font ",10"
  plot data using (sk(0)):(si(0)):(sk(0)/w):(sk(0)*w):(si(0)/w):(si(0)*w):(column("f_stick")) with boxxyerror fc palette notitle, \
       data using (si(0)):(sk(0)):(si(0)/w):(si(0)*w):(sk(0)/w):(sk(0)*w):(column("f_stick")) with boxxyerror fc palette notitle
  unset output
}
