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
figures:                  # the paper's figures at this scale (provisional sweep sizes, issue 10)
  fig1: {method: gcivl, datasets: [pointmaze-large-navigate-v0, pointmaze-large-stitch-v0], alphas: [0.1, 0.5, 0.9, 1.0]}
  fig3: {dataset: pointmaze-giant-stitch-v0, variant: alpha0.7, methods: [gcivl, cgcivl], seed: 0, task: 1}
  fig4: {datasets: [pointmaze-large-navigate-v0, pointmaze-large-stitch-v0], alphas: [0.1, 0.5, 0.9, 1.0]}
  fig5: {datasets: [pointmaze-large-navigate-v0, pointmaze-large-stitch-v0], etas: [0.0, 0.01, 1.0]}
  fig6: {datasets: [pointmaze-large-navigate-v0, pointmaze-giant-navigate-v0, pointmaze-large-stitch-v0,
                    pointmaze-giant-stitch-v0]}
