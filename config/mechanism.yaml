# What each part of CGCIVL contributes, measured by ablation at the default scale (REPRODUCTION.md,
# "CGCIVL's mechanism, measured"): the two large pointmaze datasets, seeds Table 1 does not use, the default
# scale's steps, batch, networks and evaluation (config/config.yaml). Each variant removes one part:
#   default     CGCIVL as it is (theta_d with its distillation and alignment, the penalty on V_d)
#   noqd_eta0   no theta_d and no penalty: HIQL's value trained on CGCIVL's goal sampling (alpha 0.5 on
#               stitch, 0.9 on navigate), so against HIQL (OGBench's sampling) it isolates the sampling
#   noqd        no theta_d, the penalty on V_v (Eq. 10 without the quasimetric)
#   eta0        theta_d without the penalty
# and HIQL itself on the same seeds. Every run is scored by the Section 3 value analysis with advantage
# signs; evaluation success is reported beside it and chooses nothing.
#   snakemake --cores 2 mechanism --configfile config/mechanism.yaml
name: mechanism
methods: [hiql, cgcivl]
datasets: [pointmaze-large-stitch-v0, pointmaze-large-navigate-v0]
variants: [default, noqd_eta0, noqd, eta0]
seeds: [3, 4, 5]
data:
  episode_scale: 1.0
  seed: 0
run:
  log_interval: 1000
  eval_interval: 15000
  train_threads: 1
  pin_cores: true
  progress: true
eval:
  tasks: [1, 2, 3, 4, 5]
  final_evals: 2
overrides:
  all:                      # the default scale's (config/config.yaml)
    train_steps: 75000
    batch_size: 128
    value_hidden_dims: [128, 128]
    actor_hidden_dims: [128, 128]
    latent_dim: 128
    eval_episodes: 10
analysis:                   # Section 3 pairs: 200 sources x 32 goals per dataset, the same for every run
  sources: 200
  goals_per_source: 32
  seed: 0
  floor_margin: 5.0
  tie_steps: 1.0
exact:                      # the exact small problem (rule exact_problem): the mechanism's readings, 3 seeds
  steps: 6000
  seeds: [0, 1, 2]
  variants: [td_alone, penalty_on_v, quasimetric_no_penalty, cgcivl, penalty_on_v_eta0.001, cgcivl_eta0.001,
             penalty_on_v_eta0.003, cgcivl_eta0.003, penalty_on_v_strong_eta, cgcivl_strong_eta, constrained, split,
             split_strong_eta, split_constrained]
report:
  records: true             # reports read the committed records under paper_figs/mechanism/ (cgcivl.records)
