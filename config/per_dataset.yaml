# OGBench's per-dataset overrides of the defaults in agents.yaml (ogbench_hyperparameters.csv):
# the flags behind the baseline numbers of the paper's Table 1. `eval_episodes` is episodes per task.
# CGCIVL per dataset: alpha by dataset type (0.9 navigate, 0.5 stitch: Appendix C.3; 0.5 play, open:
# play data is stitched from many short task segments, as stitch data is), the paper's longer runs, and
# HIQL's per-dataset flags (discount, subgoal steps, temperatures, actor goals) where CGCIVL builds on HIQL.
pointmaze-medium-navigate-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 0.003, eval_episodes: 50}
  qrl: {alpha: 0.0003, eval_episodes: 50}
  crl: {alpha: 0.03, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.9, eval_episodes: 50}
pointmaze-large-navigate-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 0.003, eval_episodes: 50}
  qrl: {alpha: 0.0003, eval_episodes: 50}
  crl: {alpha: 0.03, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.9, eval_episodes: 50}
pointmaze-giant-navigate-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, discount: 0.995, eval_episodes: 50}
  gciql: {alpha: 0.003, discount: 0.995, eval_episodes: 50}
  qrl: {alpha: 0.0003, discount: 0.995, eval_episodes: 50}
  crl: {alpha: 0.03, discount: 0.995, eval_episodes: 50}
  hiql: {discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.9, eval_episodes: 50}
pointmaze-medium-stitch-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 10.0, eval_episodes: 50}
  gciql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.003, eval_episodes: 50}
  qrl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.0003, eval_episodes: 50}
  crl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.03, eval_episodes: 50}
  hiql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.5, eval_episodes: 50}
pointmaze-large-stitch-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 10.0, eval_episodes: 50}
  gciql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.003, eval_episodes: 50}
  qrl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.0003, eval_episodes: 50}
  crl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.03, eval_episodes: 50}
  hiql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.5, eval_episodes: 50}
pointmaze-giant-stitch-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 10.0, discount: 0.995, eval_episodes: 50}
  gciql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.003, discount: 0.995, eval_episodes: 50}
  qrl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.0003, discount: 0.995, eval_episodes: 50}
  crl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.03, discount: 0.995, eval_episodes: 50}
  hiql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.5, eval_episodes: 50}
antmaze-medium-navigate-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 0.3, eval_episodes: 50}
  qrl: {alpha: 0.003, eval_episodes: 50}
  crl: {alpha: 0.1, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.9, eval_episodes: 50}
antmaze-large-navigate-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 0.3, eval_episodes: 50}
  qrl: {alpha: 0.003, eval_episodes: 50}
  crl: {alpha: 0.1, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.9, eval_episodes: 50}
antmaze-giant-navigate-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, discount: 0.995, eval_episodes: 50}
  gciql: {alpha: 0.3, discount: 0.995, eval_episodes: 50}
  qrl: {alpha: 0.003, discount: 0.995, eval_episodes: 50}
  crl: {alpha: 0.1, discount: 0.995, eval_episodes: 50}
  hiql: {discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.9, eval_episodes: 50}
antmaze-medium-stitch-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 10.0, eval_episodes: 50}
  gciql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.3, eval_episodes: 50}
  qrl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.003, eval_episodes: 50}
  crl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.1, eval_episodes: 50}
  hiql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.5, eval_episodes: 50}
antmaze-large-stitch-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 10.0, eval_episodes: 50}
  gciql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.3, eval_episodes: 50}
  qrl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.003, eval_episodes: 50}
  crl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.1, eval_episodes: 50}
  hiql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.5, eval_episodes: 50}
antmaze-giant-stitch-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 10.0, discount: 0.995, eval_episodes: 50}
  gciql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.3, discount: 0.995, eval_episodes: 50}
  qrl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.003, discount: 0.995, eval_episodes: 50}
  crl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.1, discount: 0.995, eval_episodes: 50}
  hiql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, eval_episodes: 50}
  cgcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, goal_alpha: 0.5, train_steps: 2000000,
    eval_episodes: 50}
humanoidmaze-medium-navigate-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, discount: 0.995, eval_episodes: 50}
  gciql: {alpha: 0.1, discount: 0.995, eval_episodes: 50}
  qrl: {alpha: 0.001, discount: 0.995, eval_episodes: 50}
  crl: {alpha: 0.1, discount: 0.995, eval_episodes: 50}
  hiql: {discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, eval_episodes: 50}
  cgcivl: {discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, goal_alpha: 0.9, eval_episodes: 50}
humanoidmaze-large-navigate-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, discount: 0.995, eval_episodes: 50}
  gciql: {alpha: 0.1, discount: 0.995, eval_episodes: 50}
  qrl: {alpha: 0.001, discount: 0.995, eval_episodes: 50}
  crl: {alpha: 0.1, discount: 0.995, eval_episodes: 50}
  hiql: {discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, eval_episodes: 50}
  cgcivl: {discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, goal_alpha: 0.9, eval_episodes: 50}
humanoidmaze-giant-navigate-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, discount: 0.995, eval_episodes: 50}
  gciql: {alpha: 0.1, discount: 0.995, eval_episodes: 50}
  qrl: {alpha: 0.001, discount: 0.995, eval_episodes: 50}
  crl: {alpha: 0.1, discount: 0.995, eval_episodes: 50}
  hiql: {discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, eval_episodes: 50}
  cgcivl: {discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, goal_alpha: 0.9, train_steps: 3000000, eval_episodes: 50}
humanoidmaze-medium-stitch-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 10.0, discount: 0.995, eval_episodes: 50}
  gciql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.1, discount: 0.995, eval_episodes: 50}
  qrl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.001, discount: 0.995, eval_episodes: 50}
  crl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.1, discount: 0.995, eval_episodes: 50}
  hiql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, eval_episodes: 50}
  cgcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, goal_alpha: 0.5,
    eval_episodes: 50}
humanoidmaze-large-stitch-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 10.0, discount: 0.995, eval_episodes: 50}
  gciql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.1, discount: 0.995, eval_episodes: 50}
  qrl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.001, discount: 0.995, eval_episodes: 50}
  crl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.1, discount: 0.995, eval_episodes: 50}
  hiql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, eval_episodes: 50}
  cgcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, goal_alpha: 0.5,
    eval_episodes: 50}
humanoidmaze-giant-stitch-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 10.0, discount: 0.995, eval_episodes: 50}
  gciql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.1, discount: 0.995, eval_episodes: 50}
  qrl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.001, discount: 0.995, eval_episodes: 50}
  crl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, alpha: 0.1, discount: 0.995, eval_episodes: 50}
  hiql: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, eval_episodes: 50}
  cgcivl: {actor_p_randomgoal: 0.5, actor_p_trajgoal: 0.5, discount: 0.995, high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 100, goal_alpha: 0.5,
    train_steps: 3000000, eval_episodes: 50}
cube-single-play-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 1.0, eval_episodes: 50}
  qrl: {alpha: 0.3, eval_episodes: 50}
  crl: {alpha: 3.0, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, goal_alpha: 0.5, eval_episodes: 50}
cube-double-play-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 1.0, eval_episodes: 50}
  qrl: {alpha: 0.3, eval_episodes: 50}
  crl: {alpha: 3.0, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, goal_alpha: 0.5, eval_episodes: 50}
cube-triple-play-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 1.0, eval_episodes: 50}
  qrl: {alpha: 0.3, eval_episodes: 50}
  crl: {alpha: 3.0, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, goal_alpha: 0.5, eval_episodes: 50}
cube-quadruple-play-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 1.0, eval_episodes: 50}
  qrl: {alpha: 0.3, eval_episodes: 50}
  crl: {alpha: 3.0, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, goal_alpha: 0.5, eval_episodes: 50}
scene-play-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 1.0, eval_episodes: 50}
  qrl: {alpha: 0.3, eval_episodes: 50}
  crl: {alpha: 3.0, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, goal_alpha: 0.5, eval_episodes: 50}
puzzle-3x3-play-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 1.0, eval_episodes: 50}
  qrl: {alpha: 0.3, eval_episodes: 50}
  crl: {alpha: 3.0, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, goal_alpha: 0.5, eval_episodes: 50}
puzzle-4x4-play-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 1.0, eval_episodes: 50}
  qrl: {alpha: 0.3, eval_episodes: 50}
  crl: {alpha: 3.0, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, goal_alpha: 0.5, eval_episodes: 50}
puzzle-4x5-play-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 1.0, eval_episodes: 50}
  qrl: {alpha: 0.3, eval_episodes: 50}
  crl: {alpha: 3.0, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, goal_alpha: 0.5, eval_episodes: 50}
puzzle-4x6-play-v0:
  gcbc: {eval_episodes: 50}
  gcivl: {alpha: 10.0, eval_episodes: 50}
  gciql: {alpha: 1.0, eval_episodes: 50}
  qrl: {alpha: 0.3, eval_episodes: 50}
  crl: {alpha: 3.0, eval_episodes: 50}
  hiql: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, eval_episodes: 50}
  cgcivl: {high_alpha: 3.0, low_alpha: 3.0, subgoal_steps: 10, goal_alpha: 0.5, eval_episodes: 50}
