"""Manipspace play datasets (cube, scene, puzzle) collected by OGBench's protocol.

One PlanOracle per task kind (cube: cube; scene: cube, button, drawer, window; puzzle: button with the
gripper always closed), with the protocol's noise and noise smoothing. The env, in data-collection mode,
names the current task in `info['privileged/target_task']`; when the oracle is done, `set_new_target`
draws the next target (cube stacking with the episode's p_stack) and the matching oracle is reset.
Scene episodes in which the cube leaves the visible area are discarded and collected again.
"""
from __future__ import annotations

import gymnasium
import numpy as np

# Cube stacking probability per episode: U(low, high) by the number of cubes; 0.5 elsewhere.
P_STACK_RANGES = {"single": (0.0, 0.0), "double": (0.0, 0.25), "triple": (0.05, 0.35), "quadruple": (0.1, 0.5)}
SCENE_BLOCK_XYZ = slice(14, 17)  # the cube's position in scene's qpos


def make_collection_env(env_name: str, max_episode_steps: int):
    import ogbench.manipspace  # noqa: F401  (registers the envs)

    return gymnasium.make(env_name, terminate_at_goal=False, mode="data_collection",
                          max_episode_steps=max_episode_steps)


def make_oracles(env, env_name: str, noise: float, noise_smoothing: float) -> dict:
    from ogbench.manipspace.oracles.plan.button_plan import ButtonPlanOracle
    from ogbench.manipspace.oracles.plan.cube_plan import CubePlanOracle
    from ogbench.manipspace.oracles.plan.drawer_plan import DrawerPlanOracle
    from ogbench.manipspace.oracles.plan.window_plan import WindowPlanOracle

    kw = dict(env=env, noise=noise, noise_smoothing=noise_smoothing)
    if env_name.startswith("cube"):
        return {"cube": CubePlanOracle(**kw)}
    if env_name.startswith("scene"):
        return {"cube": CubePlanOracle(**kw), "button": ButtonPlanOracle(**kw),
                "drawer": DrawerPlanOracle(**kw), "window": WindowPlanOracle(**kw)}
    if env_name.startswith("puzzle"):
        return {"button": ButtonPlanOracle(gripper_always_closed=True, **kw)}
    raise ValueError(f"{env_name}: not a manipspace play env (cube-*, scene-*, puzzle-*)")


def episode_p_stack(env_name: str) -> float:
    for size, (low, high) in P_STACK_RANGES.items():
        if env_name.startswith(f"cube-{size}"):
            return float(np.random.uniform(low, high))
    return 0.5


def scene_episode_ok(qpos: np.ndarray) -> bool:
    """OGBench's scene health check: the cube never leaves the visible area."""
    xyz = qpos[:, SCENE_BLOCK_XYZ]
    out_back = (xyz[:, 1] >= 0.29).any()
    out_front = ((xyz[:, 1] <= -0.3) & ((xyz[:, 2] < 0.06) | (xyz[:, 2] > 0.08))).any()
    return not (out_back or out_front)


def collect_episode(env, oracles: dict, env_name: str, p_random_action: float) -> dict[str, list]:
    ob, info = env.reset()
    p_stack = episode_p_stack(env_name)
    oracle = oracles[info["privileged/target_task"]]
    oracle.reset(ob, info)
    steps = {"observations": [], "actions": [], "qpos": [], "qvel": []}
    with_buttons = "prev_button_states" in info
    if with_buttons:
        steps["button_states"] = []
    done = False
    while not done:
        if np.random.rand() < p_random_action:
            action = env.action_space.sample()
        else:
            action = np.asarray(oracle.select_action(ob, info))
        action = np.clip(action, -1.0, 1.0)
        next_ob, _, terminated, truncated, info = env.step(action)
        done = terminated or truncated
        if oracle.done:
            target_ob, target_info = env.unwrapped.set_new_target(p_stack=p_stack)
            oracle = oracles[target_info["privileged/target_task"]]
            oracle.reset(target_ob, target_info)
        steps["observations"].append(ob)
        steps["actions"].append(action)
        steps["qpos"].append(info["prev_qpos"])
        steps["qvel"].append(info["prev_qvel"])
        if with_buttons:
            steps["button_states"].append(info["prev_button_states"])
        ob = next_ob
    return steps


def collect(protocol: dict, num_episodes: int, low_level_policy=None, progress=None) -> list[dict]:
    """`num_episodes` play episodes; the global NumPy RNG must be seeded by the caller."""
    env_name = protocol["env_name"]
    env = make_collection_env(env_name, protocol["max_episode_steps"])
    env.reset(seed=int(np.random.randint(2**31)))
    env.action_space.seed(int(np.random.randint(2**31)))
    oracles = make_oracles(env, env_name, protocol["action_noise"], protocol["noise_smoothing"])
    episodes = []
    while len(episodes) < num_episodes:
        episode = collect_episode(env, oracles, env_name, protocol.get("p_random_action", 0.0))
        if env_name.startswith("scene") and not scene_episode_ok(np.asarray(episode["qpos"])):
            continue
        episodes.append(episode)
        if progress is not None:
            progress(len(episode["observations"]))
    env.close()
    return episodes
