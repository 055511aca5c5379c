# CGCIVL's open choices, chosen once by value accuracy (issue 18; REPRODUCTION.md, "Choosing CGCIVL's open
# choices"): the default scale's sizes and steps, on the two large pointmaze datasets, with a seed Table 1
# does not use, and no task evaluation at all (run.evaluate: false), so that nothing here is chosen by
# success. Each run is scored by the Section 3 value analysis (rule value_analysis; rule selection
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
variants: [eta0, nomask_eta0, bounded_eta0, nomask_bounded_eta0]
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
