# The default scale: what `snakemake --cores 2 table1` runs on a 2-core CPU machine.
# Chosen by measurement (the arithmetic and every deviation from the paper's protocol are in
# REPRODUCTION.md, "The default scale"): the six pointmaze datasets at OGBench's full size, 3 seeds, OGBench's
# per-method and per-dataset hyperparameters with 3/40 of the steps (75k: chosen from the measured
# training speed, REPRODUCTION.md), an eighth of the batch and networks a quarter as wide and two layers
# deep. `table1` on a 2-core machine, measured: README ("Quick start").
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
  eval_interval: 15000     # 5 points per learning curve
  train_threads: 1
  pin_cores: true      # each job on a core of its own (BENCHMARKS.md: 2 pinned jobs train fastest)
  progress: true
eval:
  tasks: [1, 2, 3, 4, 5]
  final_evals: 2          # mean of the evaluations at 80% and 100% of training (60k, 75k; OGBench: 80/90/100%)
overrides:
  all:
    train_steps: 75000      # paper: 1M (CGCIVL 2M/3M on three non-pointmaze datasets)
    batch_size: 128         # paper: 1024
    value_hidden_dims: [128, 128]   # paper: [512, 512, 512]
    actor_hidden_dims: [128, 128]   # paper: [512, 512, 512]; CGCIVL's [256, 256]
    latent_dim: 128         # QRL's, CRL's and CGCIVL's IQE/contrastive latent; paper: 512
    eval_episodes: 10       # per task; paper: 50
figures:                  # the paper's figures at this scale
  # 3 seeds per sweep point: with one, every gap in Figs. 4-6 sat inside one Table 1 cell's seed spread.
  seeds: [0, 1, 2]
  fig1: {method: gcivl, datasets: [pointmaze-large-navigate-v0, pointmaze-large-stitch-v0], alphas: [0.1, 0.5, 0.9, 1.0]}
  fig3: {dataset: pointmaze-giant-stitch-v0, variant: alpha0.7, methods: [gcivl, cgcivl], seed: 0, task: 1}
  fig4: {datasets: [pointmaze-large-navigate-v0, pointmaze-large-stitch-v0], alphas: [0.1, 0.5, 0.9, 1.0]}
  fig5: {datasets: [pointmaze-large-navigate-v0, pointmaze-large-stitch-v0], etas: [0.0, 0.01, 1.0]}
  fig6: {datasets: [pointmaze-large-navigate-v0, pointmaze-giant-navigate-v0, pointmaze-large-stitch-v0,
                    pointmaze-giant-stitch-v0]}
  curves: {datasets: [pointmaze-medium-navigate-v0, pointmaze-large-navigate-v0, pointmaze-giant-navigate-v0,
                      pointmaze-medium-stitch-v0, pointmaze-large-stitch-v0, pointmaze-giant-stitch-v0]}
analysis:                 # Section 3's value analysis (section3.md), as the paper's: large-stitch, seed 0
  report_seeds: [0]
  report_datasets: [pointmaze-large-stitch-v0]
report:                   # rule reproduction sets the 50k-step default run's Table 1 beside this one
  previous: {table1: paper_figs/default/before-fix/table1.csv,
             label: "the 50k-step default run (before CGCIVL's open choices were chosen by value accuracy)"}
