# OGBench's published default hyperparameters per baseline (ogbench_agent_defaults.json),
# held as data. Visual-only keys (encoder, frame_stack, p_aug) and bookkeeping keys are left out:
# every Table 1 dataset is state-based. `train_steps` is OGBench's 1M gradient steps.
# Per-dataset overrides live in per_dataset.yaml; scale overrides in each config file.
#
# Where the paper and OGBench disagree, the baselines follow OGBench, because the baseline columns of the
# paper's Table 1 are OGBench's published results: the paper's Table 2 gives a (256, 256) policy MLP, but
# that is CGCIVL's; OGBench's baselines use (512, 512, 512) actors, kept here. Likewise the baselines keep
# OGBench's goal-sampling probabilities rather than the paper's alpha (which only CGCIVL uses).

gcbc:
  actor_geom_sample: false
  actor_hidden_dims: [512, 512, 512]
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  batch_size: 1024
  const_std: true
  discount: 0.99
  gc_negative: true
  lr: 0.0003
  train_steps: 1000000
  value_geom_sample: false
  value_p_curgoal: 0.0
  value_p_randomgoal: 0.0
  value_p_trajgoal: 1.0
gcivl:
  actor_geom_sample: false
  actor_hidden_dims: [512, 512, 512]
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  alpha: 10.0
  batch_size: 1024
  const_std: true
  discount: 0.99
  expectile: 0.9
  gc_negative: true
  layer_norm: true
  lr: 0.0003
  tau: 0.005
  train_steps: 1000000
  value_geom_sample: true
  value_hidden_dims: [512, 512, 512]
  value_p_curgoal: 0.2
  value_p_randomgoal: 0.3
  value_p_trajgoal: 0.5
gciql:
  actor_geom_sample: false
  actor_hidden_dims: [512, 512, 512]
  actor_loss: ddpgbc
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  alpha: 0.3
  batch_size: 1024
  const_std: true
  discount: 0.99
  expectile: 0.9
  gc_negative: true
  layer_norm: true
  lr: 0.0003
  tau: 0.005
  train_steps: 1000000
  value_geom_sample: true
  value_hidden_dims: [512, 512, 512]
  value_p_curgoal: 0.2
  value_p_randomgoal: 0.3
  value_p_trajgoal: 0.5
qrl:
  actor_geom_sample: false
  actor_hidden_dims: [512, 512, 512]
  actor_loss: ddpgbc
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  alpha: 0.003
  batch_size: 1024
  const_std: true
  discount: 0.99
  eps: 0.05
  gc_negative: false
  iqe_dim_per_component: 8  # OGBench's QRL: 512-dim latent = 64 components of 8 intervals
  latent_dim: 512
  layer_norm: true
  lr: 0.0003
  quasimetric_type: iqe
  train_steps: 1000000
  value_geom_sample: true
  value_hidden_dims: [512, 512, 512]
  value_p_curgoal: 0.0
  value_p_randomgoal: 1.0
  value_p_trajgoal: 0.0
crl:
  actor_geom_sample: false
  actor_log_q: true  # OGBench's CRL default: the DDPG+BC term maximises log Q (not in the defaults JSON)
  actor_hidden_dims: [512, 512, 512]
  actor_loss: ddpgbc
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  alpha: 0.1
  batch_size: 1024
  const_std: true
  discount: 0.99
  gc_negative: false
  latent_dim: 512
  layer_norm: true
  lr: 0.0003
  train_steps: 1000000
  value_geom_sample: true
  value_hidden_dims: [512, 512, 512]
  value_p_curgoal: 0.0
  value_p_randomgoal: 0.0
  value_p_trajgoal: 1.0
hiql:
  actor_geom_sample: false
  actor_hidden_dims: [512, 512, 512]
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  batch_size: 1024
  const_std: true
  discount: 0.99
  expectile: 0.7
  gc_negative: true
  high_alpha: 3.0
  layer_norm: true
  low_actor_rep_grad: false
  low_alpha: 3.0
  lr: 0.0003
  rep_dim: 10
  subgoal_steps: 25
  tau: 0.005
  train_steps: 1000000
  value_geom_sample: true
  value_hidden_dims: [512, 512, 512]
  value_p_curgoal: 0.2
  value_p_randomgoal: 0.3
  value_p_trajgoal: 0.5

# CGCIVL: the paper's Table 2 and Appendix C.3 where it says; HIQL's OGBench settings where CGCIVL builds
# on them (Appendix C.2: "based on the reproduction of HIQL in OGBench"); and every choice the paper leaves
# open as a named key. `goal_alpha` (alpha, Eq. 4) and `distill_alpha` (alpha_d) become goal probabilities:
# with c = value_p_curgoal, p_traj = (1 - c) * alpha and p_random = (1 - c) * (1 - alpha) (config.py).
cgcivl:
  # --- the paper (Table 2, Appendix C.3) ---
  batch_size: 1024
  actor_hidden_dims: [256, 256]
  value_hidden_dims: [512, 512, 512]
  lr: 0.0003
  tau: 0.005
  eta: 0.01                 # penalty coefficient
  train_steps: 1000000      # 2M / 3M on three datasets (per_dataset.yaml)
  goal_alpha: 0.9           # alpha of Eq. 4: 0.9 on navigate, 0.5 on stitch datasets (per_dataset.yaml)
  distill_alpha: 0.8        # alpha_d of the distillation pairs
  # --- HIQL's, as OGBench runs it (CGCIVL's code base) ---
  discount: 0.99
  gc_negative: true
  layer_norm: true
  const_std: true
  rep_dim: 10
  high_alpha: 3.0
  low_alpha: 3.0
  value_p_curgoal: 0.2      # c: current-state goals, as HIQL (Eq. 4 has none; its p_traj includes m = t)
  value_geom_sample: true   # HIQL's geometric future offsets; Eq. 4's p_traj is uniform (set false for it)
  distill_geom_sample: true
  actor_p_curgoal: 0.0
  actor_p_trajgoal: 1.0
  actor_p_randomgoal: 0.0
  actor_geom_sample: false
  latent_dim: 512           # theta_d's IQE head: QRL's in OGBench (512 = 64 components x 8)
  iqe_dim_per_component: 8
  # --- open in the paper: chosen once, here, with the reason ---
  expectile: 0.7            # HIQL's expectile (the implementation CGCIVL extends), not GCIVL's 0.9
  subgoal_steps: 25         # HIQL's per-dataset subgoal steps (per_dataset.yaml copies HIQL's overrides)
  # The next five were chosen together, once, by value accuracy alone (REPRODUCTION.md, "CGCIVL's
  # open choices"): grid candidate cand-d, the lowest Section 3 error of the six that keep every value
  # within the discount floor (config/select.yaml, paper_figs/select/selection.md). No task was evaluated.
  rho: 1.0                  # Eq. 13's alignment weight: as heavy as the TD term (rho 0.1 was less accurate)
  penalty_phi: linear       # phi(V) = V, Eq. 12 literally; with the bounded V_d its gradient on d, eta gamma^d
                            #   ln(1/gamma), already fades for far pairs (softplus: s softplus(o + V / s))
  penalty_phi_scale: 100.0  # s, o: read only when penalty_phi is softplus (s: the cap of convex_distance)
  penalty_phi_offset: 5.0
  distill_mask_low: -0.5    # a symmetric dead zone on V_v - V_d (Appendix C.2's range): pairs within half a
  distill_mask_high: 0.5    #   step are not distilled; one-sided [0, 1] biased V_d low and ratcheted V_v down
  dist_value: discounted    # V_d = -(1 - gamma^d) / (1 - gamma): bounded by the floor like V_v (neg_distance: -d)
  distill_form: regression  # Eq. 12's distillation as a squared error (as written), or `constrained`: the penalty
                            #   minimised subject to E[relu(V_v - V_d)^2] <= distill_eps on the distillation pairs
  distill_eps: 0.1          #   (a Lagrange multiplier holds it, as QRL's; read only when constrained)
  split_by_trajectory: false  # true: distil on in-trajectory pairs only, align V_v on cross-trajectory ones only
  policy_value: theta_v     # advantages for Eq. 14/15 from V_theta_v (Section 4.3.2), or theta_d
  td_bootstrap: target      # V_k of Eq. 11/13 (unnamed in the paper): theta_v's Polyak target, as HIQL's, or theta_d
  flat_alpha: 10.0          # `nohf`'s flat AWR temperature: GCIVL's (OGBench's tuned value for the same advantage)
  hierarchical: true        # false = the `nohf` ablation
  quasimetric_distillation: true  # false = the `noqd` ablation
