# Scale or reading: why CGCIVL's 98 on pointmaze-large-stitch-v0 does not reproduce here, read by a rule
# declared before the first run (REPRODUCTION.md, "Scale or reading"; the rule's numbers in `screen` below).
# Seeds 6-8 (neither Table 1's 0-2 nor the mechanism's 3-5), evaluation every 25k steps with the default
# scale's 10 episodes per task, a run's number the mean of its last two evaluations, and the Section 3
# value analysis on every run's last parameters.
#   1. readings, 200k steps, the default sizes (batch 128, 128x128 networks, latent 128), beside CGCIVL as
#      configured (`default`, the baseline A) and QRL (and HIQL, CGCIVL's base) on the same seeds and steps:
#        r1-expectile  expectile 0.9 (GCIVL's, the base the text names; Appendix A's tau -> 1)
#        r2-tight      the constrained distillation split by trajectory, the policies reading V_theta_d
#        r3-convex     V_d = -d with Appendix C.2's "max phi(d)": phi increasing and convex in d, capped at
#                      d = 1 / (1 - gamma) (the discount floor's distance)
#        r4-band       a one-sided band (V_d may sit up to one step below V_v, never above) with rho 0.1
#        r5-td-from-d  TD bootstrapped from V_theta_d (Eq. 10's V in Q-minus; Eq. 13's unnamed V_k)
#        eta0, eta0.001, eta0.1, eta1   the eta response (Ablation 2) beside A's 0.01
#   2. scale, 75k steps (the default scale's), CGCIVL, HIQL and QRL, each beside `size-default`:
#        size-d  batch 1024, the default networks
#        size-e  the paper's networks (value 512x3; actor 512x3, CGCIVL's 256x2; latent 512), batch 128
#        size-f  the paper's size (both), seed 6 only; CGCIVL and QRL only, as the rule says where a run's
#                estimate passes 10 hours (CGCIVL's: 13.5 h, BENCHMARKS.md "Cells of a config")
#   snakemake --cores 2 screen --configfile config/scale_or_reading.yaml   # -> paper_figs/scale_or_reading/
name: scale_or_reading
methods: [qrl, hiql, cgcivl]
datasets: [pointmaze-large-stitch-v0]
seeds: [6, 7, 8]
variants: [default, r1-expectile, r2-tight, r3-convex, r4-band, r5-td-from-d, eta0, eta0.001, eta0.1, eta1,
           size-default, size-d, size-e, size-f]
named_variants:
  r1-expectile: {methods: [cgcivl], overrides: {expectile: 0.9},
                 description: "R1: expectile 0.9 (GCIVL's; Appendix A's tau -> 1)"}
  r2-tight: {methods: [cgcivl], overrides: {distill_form: constrained, split_by_trajectory: true, policy_value: theta_d},
             description: "R2: constrained distillation split by trajectory, policies on V_theta_d"}
  r3-convex: {methods: [cgcivl], overrides: {dist_value: neg_distance, penalty_phi: convex_distance, penalty_phi_scale: 100.0},
              description: "R3: V_d = -d, penalty -phi(d), phi convex in d, capped at d = 100"}
  r4-band: {methods: [cgcivl], overrides: {distill_mask_low: 0.0, distill_mask_high: 1.0, rho: 0.1},
            description: "R4: one-sided band [0, 1] on V_v - V_d, rho 0.1"}
  r5-td-from-d: {methods: [cgcivl], overrides: {td_bootstrap: theta_d},
                 description: "R5: TD bootstrapped from V_theta_d"}
  size-default: {methods: [qrl, hiql, cgcivl], overrides: {train_steps: 75000},
                 description: "75k steps, the default sizes"}
  size-d: {methods: [qrl, hiql, cgcivl], overrides: {train_steps: 75000, batch_size: 1024},
           description: "D: 75k steps, batch 1024, the default networks"}
  size-e: {methods: [qrl, hiql, cgcivl], overrides: {train_steps: 75000, value_hidden_dims: [512, 512, 512]},
           method_overrides: {qrl: {actor_hidden_dims: [512, 512, 512], latent_dim: 512},
                              hiql: {actor_hidden_dims: [512, 512, 512]},
                              cgcivl: {actor_hidden_dims: [256, 256], latent_dim: 512}},
           description: "E: 75k steps, the paper's networks, batch 128"}
  size-f: {methods: [qrl, cgcivl], seeds: [6],
           overrides: {train_steps: 75000, batch_size: 1024, value_hidden_dims: [512, 512, 512]},
           method_overrides: {qrl: {actor_hidden_dims: [512, 512, 512], latent_dim: 512},
                              cgcivl: {actor_hidden_dims: [256, 256], latent_dim: 512}},
           description: "F: 75k steps, the paper's networks and batch 1024 (seed 6)"}
data:
  episode_scale: 1.0
  seed: 0
run:
  log_interval: 1000
  eval_interval: 25000
  checkpoint_interval: 5000    # a killed job loses at most 5k steps where results/ is kept (size-f CGCIVL: ~55 min)
  train_threads: 1
  pin_cores: true
  progress: true
eval:
  tasks: [1, 2, 3, 4, 5]
  final_evals: 2          # 175k and 200k for the readings; 50k and 75k for the scale cells
overrides:
  all:                    # the default scale's sizes (config/config.yaml); the readings' 200k steps
    train_steps: 200000
    batch_size: 128
    value_hidden_dims: [128, 128]
    actor_hidden_dims: [128, 128]
    latent_dim: 128
    eval_episodes: 10
analysis:                 # Section 3 pairs: 200 sources x 32 goals, the same for every run (as the mechanism's)
  sources: 200
  goals_per_source: 32
  seed: 0
  floor_margin: 5.0
  tie_steps: 1.0
exact:                    # the exact problem (rule exact_problem): the new readings beside their baselines
  steps: 6000
  seeds: [0, 1, 2]
  variants: [td_alone, penalty_on_v, cgcivl, r1_expectile, penalty_on_v_expectile, r2_tight, r3_convex,
             penalty_on_v_convex, r4_band, r5_td_from_d]
screen:                   # the rule, declared before the first maze run (REPRODUCTION.md, "Scale or reading")
  baseline: default       # A: a reading's effect is its mean success minus A's (same seeds and steps)
  readings: [r1-expectile, r2-tight, r3-convex, r4-band, r5-td-from-d, eta0, eta0.001, eta0.1, eta1]
  scale_baseline: size-default  # a scale cell's effect: minus this cell of the same method and seeds
  scale: [size-d, size-e, size-f]
  method: cgcivl          # whose effects decide the outcome
  large: 20.0             # points of success: an effect of at least this is large
  none: 10.0              # under this (in absolute value): no effect
report:
  records: true           # reports read the committed records under paper_figs/scale_or_reading/
