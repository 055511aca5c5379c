# OGBench's data-collection protocol per dataset (ogbench_datasets.csv): the env to collect in,
# training episodes (validation adds num_train_episodes // 10), the episode length cap and action noise.
pointmaze-medium-navigate-v0: {env_name: pointmaze-medium-v0, generator: locomaze, dataset_type: navigate, num_train_episodes: 1000,
  max_episode_steps: 1001, action_noise: 0.5, behavior_policy: none (oracle subgoal direction)}
pointmaze-large-navigate-v0: {env_name: pointmaze-large-v0, generator: locomaze, dataset_type: navigate, num_train_episodes: 1000,
  max_episode_steps: 1001, action_noise: 0.5, behavior_policy: none (oracle subgoal direction)}
pointmaze-giant-navigate-v0: {env_name: pointmaze-giant-v0, generator: locomaze, dataset_type: navigate, num_train_episodes: 500,
  max_episode_steps: 2001, action_noise: 0.5, behavior_policy: none (oracle subgoal direction)}
pointmaze-medium-stitch-v0: {env_name: pointmaze-medium-v0, generator: locomaze, dataset_type: stitch, num_train_episodes: 5000,
  max_episode_steps: 201, action_noise: 0.5, behavior_policy: none (oracle subgoal direction)}
pointmaze-large-stitch-v0: {env_name: pointmaze-large-v0, generator: locomaze, dataset_type: stitch, num_train_episodes: 5000,
  max_episode_steps: 201, action_noise: 0.5, behavior_policy: none (oracle subgoal direction)}
pointmaze-giant-stitch-v0: {env_name: pointmaze-giant-v0, generator: locomaze, dataset_type: stitch, num_train_episodes: 5000,
  max_episode_steps: 201, action_noise: 0.5, behavior_policy: none (oracle subgoal direction)}
antmaze-medium-navigate-v0: {env_name: antmaze-medium-v0, generator: locomaze, dataset_type: navigate, num_train_episodes: 1000,
  max_episode_steps: 1001, action_noise: 0.2, behavior_policy: ant SAC expert}
antmaze-large-navigate-v0: {env_name: antmaze-large-v0, generator: locomaze, dataset_type: navigate, num_train_episodes: 1000,
  max_episode_steps: 1001, action_noise: 0.2, behavior_policy: ant SAC expert}
antmaze-giant-navigate-v0: {env_name: antmaze-giant-v0, generator: locomaze, dataset_type: navigate, num_train_episodes: 500,
  max_episode_steps: 2001, action_noise: 0.2, behavior_policy: ant SAC expert}
antmaze-medium-stitch-v0: {env_name: antmaze-medium-v0, generator: locomaze, dataset_type: stitch, num_train_episodes: 5000,
  max_episode_steps: 201, action_noise: 0.2, behavior_policy: ant SAC expert}
antmaze-large-stitch-v0: {env_name: antmaze-large-v0, generator: locomaze, dataset_type: stitch, num_train_episodes: 5000,
  max_episode_steps: 201, action_noise: 0.2, behavior_policy: ant SAC expert}
antmaze-giant-stitch-v0: {env_name: antmaze-giant-v0, generator: locomaze, dataset_type: stitch, num_train_episodes: 5000,
  max_episode_steps: 201, action_noise: 0.2, behavior_policy: ant SAC expert}
humanoidmaze-medium-navigate-v0: {env_name: humanoidmaze-medium-v0, generator: locomaze, dataset_type: navigate, num_train_episodes: 1000,
  max_episode_steps: 2001, action_noise: 0.2, behavior_policy: humanoid SAC expert}
humanoidmaze-large-navigate-v0: {env_name: humanoidmaze-large-v0, generator: locomaze, dataset_type: navigate, num_train_episodes: 1000,
  max_episode_steps: 2001, action_noise: 0.2, behavior_policy: humanoid SAC expert}
humanoidmaze-giant-navigate-v0: {env_name: humanoidmaze-giant-v0, generator: locomaze, dataset_type: navigate, num_train_episodes: 1000,
  max_episode_steps: 4001, action_noise: 0.2, behavior_policy: humanoid SAC expert}
humanoidmaze-medium-stitch-v0: {env_name: humanoidmaze-medium-v0, generator: locomaze, dataset_type: stitch, num_train_episodes: 5000,
  max_episode_steps: 401, action_noise: 0.2, behavior_policy: humanoid SAC expert}
humanoidmaze-large-stitch-v0: {env_name: humanoidmaze-large-v0, generator: locomaze, dataset_type: stitch, num_train_episodes: 5000,
  max_episode_steps: 401, action_noise: 0.2, behavior_policy: humanoid SAC expert}
humanoidmaze-giant-stitch-v0: {env_name: humanoidmaze-giant-v0, generator: locomaze, dataset_type: stitch, num_train_episodes: 10000,
  max_episode_steps: 401, action_noise: 0.2, behavior_policy: humanoid SAC expert}
cube-single-play-v0: {env_name: cube-single-v0, generator: manipspace, dataset_type: play, num_train_episodes: 1000, max_episode_steps: 1001,
  action_noise: 0.1, behavior_policy: ogbench PlanOracle(s), noise_smoothing: 0.5, p_random_action: 0}
cube-double-play-v0: {env_name: cube-double-v0, generator: manipspace, dataset_type: play, num_train_episodes: 1000, max_episode_steps: 1001,
  action_noise: 0.1, behavior_policy: ogbench PlanOracle(s), noise_smoothing: 0.5, p_random_action: 0}
cube-triple-play-v0: {env_name: cube-triple-v0, generator: manipspace, dataset_type: play, num_train_episodes: 3000, max_episode_steps: 1001,
  action_noise: 0.1, behavior_policy: ogbench PlanOracle(s), noise_smoothing: 0.5, p_random_action: 0}
cube-quadruple-play-v0: {env_name: cube-quadruple-v0, generator: manipspace, dataset_type: play, num_train_episodes: 5000,
  max_episode_steps: 1001, action_noise: 0.1, behavior_policy: ogbench PlanOracle(s), noise_smoothing: 0.5, p_random_action: 0}
scene-play-v0: {env_name: scene-v0, generator: manipspace, dataset_type: play, num_train_episodes: 1000, max_episode_steps: 1001,
  action_noise: 0.1, behavior_policy: ogbench PlanOracle(s), noise_smoothing: 0.5, p_random_action: 0}
puzzle-3x3-play-v0: {env_name: puzzle-3x3-v0, generator: manipspace, dataset_type: play, num_train_episodes: 1000, max_episode_steps: 1001,
  action_noise: 0.1, behavior_policy: ogbench PlanOracle(s), noise_smoothing: 0.5, p_random_action: 0}
puzzle-4x4-play-v0: {env_name: puzzle-4x4-v0, generator: manipspace, dataset_type: play, num_train_episodes: 1000, max_episode_steps: 1001,
  action_noise: 0.1, behavior_policy: ogbench PlanOracle(s), noise_smoothing: 0.5, p_random_action: 0}
puzzle-4x5-play-v0: {env_name: puzzle-4x5-v0, generator: manipspace, dataset_type: play, num_train_episodes: 3000, max_episode_steps: 1001,
  action_noise: 0.1, behavior_policy: ogbench PlanOracle(s), noise_smoothing: 0.5, p_random_action: 0}
puzzle-4x6-play-v0: {env_name: puzzle-4x6-v0, generator: manipspace, dataset_type: play, num_train_episodes: 5000, max_episode_steps: 1001,
  action_noise: 0.1, behavior_policy: ogbench PlanOracle(s), noise_smoothing: 0.5, p_random_action: 0}
