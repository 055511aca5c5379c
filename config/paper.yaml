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
