# figures/fig1b.gp: the paper's Fig. 1(b), viscoelastic restitution (run by figures/figures.sh).
ttl = "Fig. 1(b): T_k(t), viscoelastic restitution coefficient (series, Eq. epsx), n_k = k^{-3}"
sets = "T_g=2 T_g=1 T_g=0.5"
ks = "1 2 5 10 20 50"
note = "A{/Symbol k}^{2/5} = 0.1 (monomer pair), {/Symbol s}_1 = m_1 = n_1 = 1, {/Symbol g}_{01} = T_g^{-3/2}/2, K = ".(scale eq "paper" ? "669, N_1 = 3e8" : "100, N_1 = 1e6").", T_k(0) = 1; dashed: T_1 from EqT1"
load "figures/fig-time.gp"
