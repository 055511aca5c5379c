"""Locomaze datasets (point, ant, humanoid mazes) collected by OGBench's protocol.

Each episode starts in a uniformly random empty cell. 'navigate' draws its goal from the non-hallway
cells and a new one each time the goal is reached; 'stitch' draws one goal at BFS distance exactly 4
cells from the start (the start itself if there is none) and keeps it. Each step commands the unit
vector from the agent's xy to the env's oracle subgoal. For the point maze that vector is the action; the
ant and humanoid take the deterministic action of a low-level SAC expert (cgcivl.data.sac) given their
proprioceptive state without xy followed by the direction, as OGBench's collection does. Gaussian noise of std `action_noise` is added and the action clipped to [-1, 1].
"""
from __future__ import annotations

from collections import deque

import gymnasium
import numpy as np

from cgcivl.config import expert_kind

STITCH_GOAL_DISTANCE = 4  # cells, OGBench's stitch protocol


def empty_cells(maze_map: np.ndarray) -> list[tuple[int, int]]:
    return [(i, j) for i in range(maze_map.shape[0]) for j in range(maze_map.shape[1]) if maze_map[i, j] == 0]


def is_hallway(maze_map: np.ndarray, i: int, j: int) -> bool:
    """A straight corridor cell: open on two opposite sides, walled on the other two."""
    vertical = maze_map[i - 1, j] == 0 and maze_map[i + 1, j] == 0 and maze_map[i, j - 1] == 1 and maze_map[i, j + 1] == 1
    horizontal = maze_map[i, j - 1] == 0 and maze_map[i, j + 1] == 0 and maze_map[i - 1, j] == 1 and maze_map[i + 1, j] == 1
    return bool(vertical or horizontal)


def navigate_goal_cells(maze_map: np.ndarray) -> list[tuple[int, int]]:
    return [c for c in empty_cells(maze_map) if not is_hallway(maze_map, *c)]


def bfs_distances(maze_map: np.ndarray, start: tuple[int, int]) -> dict[tuple[int, int], int]:
    dist = {start: 0}
    queue = deque([start])
    while queue:
        i, j = queue.popleft()
        for di, dj in ((-1, 0), (0, -1), (1, 0), (0, 1)):
            n = (i + di, j + dj)
            if maze_map[n] == 0 and n not in dist:
                dist[n] = dist[(i, j)] + 1
                queue.append(n)
    return dist


def stitch_goal_cell(maze_map, start) -> tuple[int, int]:
    candidates = [c for c, d in bfs_distances(maze_map, start).items() if d == STITCH_GOAL_DISTANCE]
    if not candidates:
        return start
    return candidates[np.random.randint(len(candidates))]


def make_collection_env(env_name: str, max_episode_steps: int):
    import ogbench.locomaze  # noqa: F401  (registers the envs)

    return gymnasium.make(env_name, terminate_at_goal=False, max_episode_steps=max_episode_steps)


def oracle_direction(env) -> np.ndarray:
    """Unit vector from the agent's xy towards the env's BFS oracle subgoal."""
    u = env.unwrapped
    xy = u.get_xy()
    subgoal_xy, _ = u.get_oracle_subgoal(xy, u.cur_goal_xy)
    direction = subgoal_xy - xy
    return direction / (np.linalg.norm(direction) + 1e-6)


def collect_episode(env, dataset_type: str, action_noise: float, low_level_policy=None) -> dict[str, list]:
    """One episode of `env`, as lists of per-step values (the observation before each step)."""
    u = env.unwrapped
    cells = empty_cells(u.maze_map)
    goal_cells = navigate_goal_cells(u.maze_map)
    init_ij = cells[np.random.randint(len(cells))]
    if dataset_type == "navigate":
        goal_ij = goal_cells[np.random.randint(len(goal_cells))]
    elif dataset_type == "stitch":
        goal_ij = stitch_goal_cell(u.maze_map, init_ij)
    else:
        raise ValueError(f"dataset_type {dataset_type!r}: allowed 'navigate', 'stitch'")

    ob, _ = env.reset(options=dict(task_info=dict(init_ij=init_ij, goal_ij=goal_ij)))
    steps = {"observations": [], "actions": [], "qpos": [], "qvel": []}
    done = False
    while not done:
        direction = oracle_direction(env)
        if low_level_policy is None:
            action = direction
        else:
            action = low_level_policy(np.concatenate([u.get_ob(ob_type="states")[2:], direction]))
        action = np.clip(action + np.random.normal(0.0, action_noise, size=action.shape), -1.0, 1.0)
        next_ob, _, terminated, truncated, info = env.step(action)
        done = terminated or truncated
        if info["success"] and dataset_type == "navigate":
            u.set_goal(goal_cells[np.random.randint(len(goal_cells))])
        steps["observations"].append(ob)
        steps["actions"].append(action)
        steps["qpos"].append(info["prev_qpos"])
        steps["qvel"].append(info["prev_qvel"])
        ob = next_ob
    return steps


def collect(protocol: dict, num_episodes: int, low_level_policy=None, progress=None) -> list[dict]:
    """`num_episodes` episodes under `protocol`; the global NumPy RNG must be seeded by the caller
    (OGBench's maze envs draw their start and goal noise from it). Ant and humanoid mazes load their
    expert from `protocol['expert_dir']` unless a `low_level_policy` is given."""
    if protocol["generator"] != "locomaze":
        raise ValueError(f"generator {protocol['generator']!r} is not a locomaze protocol")
    kind = expert_kind(protocol["env_name"])  # 'antmaze-medium-v0' -> 'ant'; None for point mazes
    if kind is not None and low_level_policy is None:
        if not protocol.get("expert_dir"):
            raise ValueError(f"{protocol['env_name']}: {kind} mazes need a low-level expert (expert_dir)")
        from cgcivl.data import sac

        low_level_policy = sac.load_policy(protocol["expert_dir"])
        if low_level_policy.record["kind"] != kind:
            raise ValueError(f"{protocol['env_name']}: expert {protocol['expert_dir']} is a "
                             f"{low_level_policy.record['kind']} expert, not {kind}")
    env = make_collection_env(protocol["env_name"], protocol["max_episode_steps"])
    env.reset(seed=int(np.random.randint(2**31)))
    env.action_space.seed(int(np.random.randint(2**31)))
    episodes = []
    for _ in range(num_episodes):
        episodes.append(collect_episode(env, protocol["dataset_type"], protocol["action_noise"], low_level_policy))
        if progress is not None:
            progress(len(episodes[-1]["observations"]))
    env.close()
    return episodes
