# The paper's protocol: OGBench's full dataset sizes, the agents' published hyperparameters untouched,
# 8 seeds, evaluation every 100k steps with 50 episodes per task, the mean of the last three
# evaluations as a run's number. Meant for a GPU cluster (workflow/profiles/slurm). The ant and humanoid
# mazes are collected with SAC experts trained by the pipeline (rule expert, OGBench's settings,
# config/experts.yaml): the humanoid's 40M steps are days of GPU time (README).
name: paper
methods: [gcbc, gcivl, gciql, qrl, crl, hiql, cgcivl]
datasets:
  - pointmaze-medium-navigate-v0
  - pointmaze-large-navigate-v0
  - pointmaze-giant-navigate-v0
  - pointmaze-medium-stitch-v0
  - pointmaze-large-stitch-v0
  - pointmaze-giant-stitch-v0
  - antmaze-medium-navigate-v0
  - antmaze-large-navigate-v0
  - antmaze-giant-navigate-v0
  - antmaze-medium-stitch-v0
  - antmaze-large-stitch-v0
  - antmaze-giant-stitch-v0
  - humanoidmaze-medium-navigate-v0
  - humanoidmaze-large-navigate-v0
  - humanoidmaze-giant-navigate-v0
  - humanoidmaze-medium-stitch-v0
  - humanoidmaze-large-stitch-v0
  - humanoidmaze-giant-stitch-v0
  - cube-single-play-v0
  - cube-double-play-v0
  - cube-triple-play-v0
  - cube-quadruple-play-v0
  - scene-play-v0
  - puzzle-3x3-play-v0
  - puzzle-4x4-play-v0
  - puzzle-4x5-play-v0
  - puzzle-4x6-play-v0
variants: [default]
seeds: [0, 1, 2, 3, 4, 5, 6, 7]
data:
  episode_scale: 1.0
  seed: 0
run:
  log_interval: 5000
  eval_interval: 100000
  train_threads: 4
  progress: true
eval:
  tasks: [1, 2, 3, 4, 5]
  final_evals: 3
overrides: {}
figures:
  # Fig. 1: GCIVL on pointmaze-large navigate / stitch over alpha; Fig. 3: pointmaze-giant-stitch at
  # alpha 0.7 (the paper's caption); Figs. 4, 5: one navigate and one stitch maze (the paper names
  # neither; pointmaze-large as in Fig. 1); Fig. 6: the four mazes of its caption. Sweep values: those the
  # text names (alpha 0.7, 0.9, 1.0; eta 0.0, 1.0) plus an even spread.
  fig1: {method: gcivl, datasets: [pointmaze-large-navigate-v0, pointmaze-large-stitch-v0],
         alphas: [0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0]}
  fig3: {dataset: pointmaze-giant-stitch-v0, variant: alpha0.7, methods: [gcivl, cgcivl], seed: 0, task: 1}
  fig4: {datasets: [pointmaze-large-navigate-v0, pointmaze-large-stitch-v0], alphas: [0.1, 0.3, 0.5, 0.7, 0.9, 1.0]}
  fig5: {datasets: [pointmaze-large-navigate-v0, pointmaze-large-stitch-v0], etas: [0.0, 0.001, 0.01, 0.1, 1.0]}
  fig6: {datasets: [pointmaze-large-navigate-v0, pointmaze-giant-navigate-v0, pointmaze-large-stitch-v0,
                    pointmaze-giant-stitch-v0]}
