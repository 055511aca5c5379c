# Low-level locomotion experts for the ant and humanoid mazes (rule `expert`, cgcivl/data/sac.py):
# SAC in OGBench's directional envs online-<kind>-xy-v0, with OGBench's published settings
# (../shared/reference/README.md, "Experts"). A config file can override any key per kind under
# `experts:` (smoke and tests shrink train_steps and the networks).
#
# Choices of this project where the reference is silent (each a key):
#   backup_entropy: true        - the standard soft backup of Haarnoja et al. (2018)
#   init_temperature: 1.0       - the usual initial alpha
#   buffer_size: 1M             - every ant transition fits; the humanoid keeps the last 1M
#   env_steps_per_chunk         - host env steps between compiled update scans (the acting policy lags the
#                                 learner by at most this many steps)
#   gate                        - the direction-following check that gates the expert's use: mean velocity
#                                 along `directions` evenly spaced commanded directions over `steps` steps
#                                 of the deterministic policy must reach `min_speed` (distance units / s).
#                                 Thresholds: an ant maze cell is 4 units and a 1000-step (100 s) navigate
#                                 episode crosses several, so 1.0 u/s; the humanoid (2000 steps = 50 s per
#                                 episode) 0.5 u/s. A standing or flailing policy scores about 0.
#                                 `smoke: true` (config/smoke.yaml) records the check and passes anyway.
ant:
  train_steps: 400000
  seed_steps: 10000
  update_every: 1
  lr: 1.0e-4
  batch_size: 256
  actor_hidden_dims: [256, 256]
  critic_hidden_dims: [256, 256]
  critic_layer_norm: false
  q_aggregation: min
  discount: 0.99
  tau: 0.005
  target_entropy_multiplier: -0.5
  backup_entropy: true
  init_temperature: 1.0
  buffer_size: 1000000
  env_steps_per_chunk: 10
  log_interval: 10000
  seed: 0
  gate: {directions: 8, steps: 100, min_speed: 1.0, smoke: false}
humanoid:
  train_steps: 40000000
  seed_steps: 10000
  update_every: 4
  lr: 1.0e-4
  batch_size: 256
  actor_hidden_dims: [256, 256]
  critic_hidden_dims: [1024, 1024, 1024]
  critic_layer_norm: true
  q_aggregation: mean
  discount: 0.99
  tau: 0.005
  target_entropy_multiplier: -0.5
  backup_entropy: true
  init_temperature: 1.0
  buffer_size: 1000000
  env_steps_per_chunk: 40
  log_interval: 100000
  seed: 0
  gate: {directions: 8, steps: 200, min_speed: 0.5, smoke: false}
