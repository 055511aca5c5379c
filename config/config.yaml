# The default scale: what `snakemake --cores 2 table1` runs on a 2-core CPU machine.
# PROVISIONAL until issue 10 chooses it by measurement: the six pointmaze datasets at OGBench's full size,
# 3 seeds, OGBench's per-method and per-dataset hyperparameters with fewer steps and smaller networks.
name: default
methods: [gcbc, gcivl, gciql, qrl, crl, hiql, cgcivl]
datasets:
  - pointmaze-medium-navigate-v0
  - pointmaze-large-navigate-v0
  - pointmaze-giant-navigate-v0
  - pointmaze-medium-stitch-v0
  - pointmaze-large-stitch-v0
  - pointmaze-giant-stitch-v0
variants: [default]
seeds: [0, 1, 2]
data:
  episode_scale: 1.0
  seed: 0
run:
  log_interval: 1000
  eval_interval: 10000
  train_threads: 1
  progress: true
eval:
  tasks: [1, 2, 3, 4, 5]
  final_evals: 3
overrides:
  all:
    train_steps: 50000
    batch_size: 256
    value_hidden_dims: [256, 256]
    actor_hidden_dims: [256, 256]
    eval_episodes: 10
