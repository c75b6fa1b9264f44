# figures/fig1a.gp: the paper's Fig. 1(a), constant restitution (run by figures/figures.sh).
ttl = "Fig. 1(a): T_k(t), constant restitution coefficient, n_k = k^{-3}"
sets = "ε=0.9,T_g=2 ε=0.7,T_g=1 ε=0.5,T_g=0.5"
ks = "1 2 5 10 20 50"
note = "{/Symbol s}_1 = m_1 = n_1 = 1, {/Symbol g}_{01} = T_g^{-3/2}/2, K = ".(scale eq "paper" ? "669, N_1 = 3e8" : "100, N_1 = 1e6").", T_k(0) = 1; dashed: T_1 = B T_g of Eq. Tempconst"
load "figures/fig-time.gp"
