# figures/fig2.gp: the paper's Fig. 2, flat size distribution (run by figures/figures.sh).
ttl = "Fig. 2: T_k(t), flat size distribution n_k = n_1 {/Symbol Q}(k_{max} - k), k_{max} = 20"
sets = "ε=0.9 ε=0.7 ε=0.5"
ks = "1 2 5 10 20"
note = "T_g = 1, n_1 = 0.05, {/Symbol s}_1 = m_1 = 1, {/Symbol g}_{01} = T_g^{-3/2}/2, N_k = ".(scale eq "paper" ? "1.5e7" : "5e4")." per species, T_k(0) = 1; dashed: T_1 = B T_g of Eq. Tempconst (equipartition); Sonine: theory.closure = sonine"
son = 1  # the Sonine closure beside the Maxwellian one, and the deviation panel
load "figures/fig-time.gp"
