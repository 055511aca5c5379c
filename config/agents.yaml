# OGBench's published default hyperparameters per baseline (ogbench_agent_defaults.json),
# held as data. Visual-only keys (encoder, frame_stack, p_aug) and bookkeeping keys are left out:
# every Table 1 dataset is state-based. `train_steps` is OGBench's 1M gradient steps.
# Per-dataset overrides live in per_dataset.yaml; scale overrides in each config file.
#
# Where the paper and OGBench disagree, the baselines follow OGBench, because the baseline columns of the
# paper's Table 1 are OGBench's published results: the paper's Table 2 gives a (256, 256) policy MLP, but
# that is CGCIVL's; OGBench's baselines use (512, 512, 512) actors, kept here. Likewise the baselines keep
# OGBench's goal-sampling probabilities rather than the paper's alpha (which only CGCIVL uses).

gcbc:
  actor_geom_sample: false
  actor_hidden_dims: [512, 512, 512]
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  batch_size: 1024
  const_std: true
  discount: 0.99
  gc_negative: true
  lr: 0.0003
  train_steps: 1000000
  value_geom_sample: false
  value_p_curgoal: 0.0
  value_p_randomgoal: 0.0
  value_p_trajgoal: 1.0
gcivl:
  actor_geom_sample: false
  actor_hidden_dims: [512, 512, 512]
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  alpha: 10.0
  batch_size: 1024
  const_std: true
  discount: 0.99
  expectile: 0.9
  gc_negative: true
  layer_norm: true
  lr: 0.0003
  tau: 0.005
  train_steps: 1000000
  value_geom_sample: true
  value_hidden_dims: [512, 512, 512]
  value_p_curgoal: 0.2
  value_p_randomgoal: 0.3
  value_p_trajgoal: 0.5
gciql:
  actor_geom_sample: false
  actor_hidden_dims: [512, 512, 512]
  actor_loss: ddpgbc
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  alpha: 0.3
  batch_size: 1024
  const_std: true
  discount: 0.99
  expectile: 0.9
  gc_negative: true
  layer_norm: true
  lr: 0.0003
  tau: 0.005
  train_steps: 1000000
  value_geom_sample: true
  value_hidden_dims: [512, 512, 512]
  value_p_curgoal: 0.2
  value_p_randomgoal: 0.3
  value_p_trajgoal: 0.5
qrl:
  actor_geom_sample: false
  actor_hidden_dims: [512, 512, 512]
  actor_loss: ddpgbc
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  alpha: 0.003
  batch_size: 1024
  const_std: true
  discount: 0.99
  eps: 0.05
  gc_negative: false
  iqe_dim_per_component: 8  # OGBench's QRL: 512-dim latent = 64 components of 8 intervals
  latent_dim: 512
  layer_norm: true
  lr: 0.0003
  quasimetric_type: iqe
  train_steps: 1000000
  value_geom_sample: true
  value_hidden_dims: [512, 512, 512]
  value_p_curgoal: 0.0
  value_p_randomgoal: 1.0
  value_p_trajgoal: 0.0
crl:
  actor_geom_sample: false
  actor_log_q: true  # OGBench's CRL default: the DDPG+BC term maximises log Q (not in the defaults JSON)
  actor_hidden_dims: [512, 512, 512]
  actor_loss: ddpgbc
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  alpha: 0.1
  batch_size: 1024
  const_std: true
  discount: 0.99
  gc_negative: false
  latent_dim: 512
  layer_norm: true
  lr: 0.0003
  train_steps: 1000000
  value_geom_sample: true
  value_hidden_dims: [512, 512, 512]
  value_p_curgoal: 0.0
  value_p_randomgoal: 0.0
  value_p_trajgoal: 1.0
hiql:
  actor_geom_sample: false
  actor_hidden_dims: [512, 512, 512]
  actor_p_curgoal: 0.0
  actor_p_randomgoal: 0.0
  actor_p_trajgoal: 1.0
  batch_size: 1024
  const_std: true
  discount: 0.99
  expectile: 0.7
  gc_negative: true
  high_alpha: 3.0
  layer_norm: true
  low_actor_rep_grad: false
  low_alpha: 3.0
  lr: 0.0003
  rep_dim: 10
  subgoal_steps: 25
  tau: 0.005
  train_steps: 1000000
  value_geom_sample: true
  value_hidden_dims: [512, 512, 512]
  value_p_curgoal: 0.2
  value_p_randomgoal: 0.3
  value_p_trajgoal: 0.5
