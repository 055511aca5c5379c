# The paper's step count on the row where its claim is sharpest: pointmaze-large-stitch-v0 at
# OGBench's full size, CGCIVL against GCIVL, HIQL and QRL, 3 seeds, **1M gradient steps** (the paper's), the
# default scale's batch and network sizes otherwise, OGBench's and the paper's per-method and per-dataset
# hyperparameters. A run's number is the mean of its last three evaluations (800k, 900k, 1M: the paper's
# rule). Cost on the 2-core machine, from measured rates: README ("Scales"); what it found: REPRODUCTION.md,
# "At the paper's step count".
#   snakemake --cores 2 table1 --configfile config/long.yaml     # the row (then `curves`, `section3_report`)
#   snakemake --cores 2 all --configfile config/long.yaml        # row, learning curves and value analysis
name: long
methods: [gcivl, qrl, hiql, cgcivl]
datasets: [pointmaze-large-stitch-v0]
variants: [default]
seeds: [0, 1, 2]
data:
  episode_scale: 1.0
  seed: 0
run:
  log_interval: 1000
  eval_interval: 100000    # 10 points per learning curve
  checkpoint_interval: 20000   # a killed job loses at most 20k steps (CGCIVL: ~7 min at 47 steps/s)
  train_threads: 1
  pin_cores: true      # each job on a core of its own (BENCHMARKS.md: 2 pinned jobs train fastest)
  progress: true
eval:
  tasks: [1, 2, 3, 4, 5]
  final_evals: 3          # mean of the evaluations at 800k, 900k and 1M steps (the paper's and OGBench's rule)
overrides:
  all:
    train_steps: 1000000    # the paper's
    batch_size: 128         # paper: 1024 (as the default scale)
    value_hidden_dims: [128, 128]   # paper: [512, 512, 512]
    actor_hidden_dims: [128, 128]   # paper: [512, 512, 512]; CGCIVL's [256, 256]
    latent_dim: 128         # QRL's and CGCIVL's IQE latent; paper: 512
    eval_episodes: 20       # per task; paper: 50
figures:
  curves: {datasets: [pointmaze-large-stitch-v0]}   # success vs gradient steps per method, mean and per seed
analysis:
  report_seeds: [0]       # Section 3's value analysis of each method's seed-0 run at 1M steps
report:
  records: true           # reports read the committed records under paper_figs/long/ (cgcivl.records)
