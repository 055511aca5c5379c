# CGCIVL's open choices, chosen once by value accuracy (REPRODUCTION.md, "CGCIVL's open choices,
# chosen by value accuracy"): the default scale's sizes and steps, on the two large pointmaze datasets,
# with a seed Table 1 does not use, and no task evaluation at all (run.evaluate: false), so that nothing
# here is chosen by success. Each run is scored by the Section 3 value analysis (rule value_analysis; rule selection
# gathers the table and applies the criterion declared in REPRODUCTION.md).
name: select
methods: [cgcivl]
datasets: [pointmaze-large-stitch-v0, pointmaze-large-navigate-v0]
seeds: [10]
named_variants:
  # --- the cause study (at eta = 0): the mask and the form of V_d, on and off ---
  nomask: {methods: [cgcivl], overrides: {distill_mask_low: null, distill_mask_high: null},
           description: "no distillation mask (every pair distilled)"}
  bounded: {methods: [cgcivl], overrides: {dist_value: discounted},
            description: "V_d = -(1 - gamma^d) / (1 - gamma), bounded by the discount floor"}
  # --- the grid (at the paper's eta = 0.01), declared in REPRODUCTION.md before it ran: mask band, V_d's
  #     form, rho and phi, each candidate spelled out in full ---
  cand-a: {methods: [cgcivl], description: "the first run's choices: one-sided mask [0, 1], V_d = -d, rho 1, phi softplus(100, 5)",
           overrides: {eta: 0.01, distill_mask_low: 0.0, distill_mask_high: 1.0, dist_value: neg_distance, rho: 1.0,
                       penalty_phi: softplus, penalty_phi_scale: 100.0, penalty_phi_offset: 5.0}}
  cand-b: {methods: [cgcivl], description: "no mask, V_d = -d, rho 1, phi softplus(100, 5)",
           overrides: {eta: 0.01, distill_mask_low: null, distill_mask_high: null, dist_value: neg_distance, rho: 1.0,
                       penalty_phi: softplus, penalty_phi_scale: 100.0, penalty_phi_offset: 5.0}}
  cand-c: {methods: [cgcivl], description: "no mask, bounded V_d, rho 1, phi linear (Eq. 12 literally)",
           overrides: {eta: 0.01, distill_mask_low: null, distill_mask_high: null, dist_value: discounted, rho: 1.0,
                       penalty_phi: linear}}
  cand-d: {methods: [cgcivl], description: "symmetric mask [-0.5, 0.5], bounded V_d, rho 1, phi linear",
           overrides: {eta: 0.01, distill_mask_low: -0.5, distill_mask_high: 0.5, dist_value: discounted, rho: 1.0,
                       penalty_phi: linear}}
  cand-e: {methods: [cgcivl], description: "no mask, bounded V_d, rho 0.1, phi linear",
           overrides: {eta: 0.01, distill_mask_low: null, distill_mask_high: null, dist_value: discounted, rho: 0.1,
                       penalty_phi: linear}}
  cand-f: {methods: [cgcivl], description: "no mask, bounded V_d, rho 1, phi softplus(10, 5) (knee at V = -50)",
           overrides: {eta: 0.01, distill_mask_low: null, distill_mask_high: null, dist_value: discounted, rho: 1.0,
                       penalty_phi: softplus, penalty_phi_scale: 10.0, penalty_phi_offset: 5.0}}
variants: [cand-a, cand-b, cand-c, cand-d, cand-e, cand-f]
# The cause study ran first, on pointmaze-large-stitch-v0 only, by its output paths: variants eta0,
# nomask_eta0, bounded_eta0 and nomask_bounded_eta0 (REPRODUCTION.md, "What was wrong").
data:
  episode_scale: 1.0
  seed: 0
run:
  log_interval: 1000
  eval_interval: 10000      # checkpoints only: nothing is evaluated
  evaluate: false
  train_threads: 1
  progress: true
eval:
  tasks: [1, 2, 3, 4, 5]
  final_evals: 1
overrides:
  all:                      # the default scale (config/config.yaml)
    train_steps: 50000
    batch_size: 128
    value_hidden_dims: [128, 128]
    actor_hidden_dims: [128, 128]
    latent_dim: 128
    eval_episodes: 10
analysis:                   # Section 3 pairs: 200 sources x 32 goals per dataset, the same for every run
  sources: 200
  goals_per_source: 32
  seed: 0
  floor_margin: 5.0         # "below the floor" = more than 5 below -1 / (1 - gamma)
selection:                  # the criterion declared in REPRODUCTION.md before the grid ran
  max_below_floor: 0.01
  min_unconnected: 10
