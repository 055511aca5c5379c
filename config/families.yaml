# Table 1 beyond the point mazes: one row of each other family the 2-core machine can train, at the default
# scale (config/config.yaml: 75k steps, batch 128, 128-wide two-layer networks, 10 episodes per task),
# OGBench's protocol for the datasets and its per-dataset hyperparameters for the baselines, the paper's for
# CGCIVL (config/per_dataset.yaml). Rows: a stitch row of another robot (needs the ant expert, rule
# `expert`), the paper's two largest manipulation margins, and a row where the paper's CGCIVL loses (a
# control). Humanoid rows stay out: their expert is about a month of a 2-core CPU (README, "Locomotion experts").
# Cost (estimated from measured rates, then measured): README, "Scales".
#   snakemake --cores 2 table1 --configfile config/families.yaml     # Table 1 of these rows
#   snakemake --cores 2 all --configfile config/families.yaml        # and learning curves, provenance, tables
name: families
methods: [gcbc, gcivl, gciql, qrl, crl, hiql, cgcivl]
datasets:
  - antmaze-large-stitch-v0
  - cube-single-play-v0
  - scene-play-v0
  - puzzle-3x3-play-v0
variants: [default]
seeds: [0, 1, 2]
data:
  episode_scale: 1.0
  seed: 0
run:
  log_interval: 1000
  eval_interval: 15000     # 5 points per learning curve
  train_threads: 1
  pin_cores: true
  progress: true
eval:
  tasks: [1, 2, 3, 4, 5]
  final_evals: 2          # 60k and 75k steps, as the default scale
overrides:
  all:                    # the default scale's
    train_steps: 75000
    batch_size: 128
    value_hidden_dims: [128, 128]
    actor_hidden_dims: [128, 128]
    latent_dim: 128
    eval_episodes: 10
figures:
  curves: {datasets: [antmaze-large-stitch-v0, cube-single-play-v0, scene-play-v0, puzzle-3x3-play-v0]}
report:
  records: true           # reports read the committed records under paper_figs/families/ (cgcivl.records)
