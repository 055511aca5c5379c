"""A trained agent's value V(s, g) and policy action over a point maze, for one evaluation goal (Fig. 3).

States are a grid of `points_per_cell`^2 points in every empty maze cell (a point maze's observation is its
xy); the goal is the evaluation task's goal observation. The value is the one the agent's policy is
extracted from: the first entry of `agent.goal_values` (GCIVL's V, CGCIVL's V_theta_v). The maze layout
travels in the Parquet's metadata, so the figure needs nothing but this file.
"""
from __future__ import annotations

import json
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np
import pandas as pd

from cgcivl import config as C
from cgcivl import io


def grid_points(maze, points_per_cell: int) -> np.ndarray:
    """Points spread evenly inside every empty cell, [N, 2] xy."""
    unit = maze._maze_unit
    offsets = (np.arange(points_per_cell) + 0.5) / points_per_cell - 0.5
    points = []
    for i, j in zip(*np.nonzero(maze.maze_map == 0)):
        x, y = maze.ij_to_xy((i, j))
        points += [(x + dx * unit, y + dy * unit) for dx in offsets for dy in offsets]
    return np.asarray(points, np.float32)


def maze_layout(maze) -> dict:
    """Everything needed to draw the walls: the map (1 = wall) and the cell-to-xy transform."""
    return {"maze_map": maze.maze_map.astype(int).tolist(), "unit": float(maze._maze_unit),
            "offset_x": float(maze._offset_x), "offset_y": float(maze._offset_y)}


def value_map(run_dir, task_id: int, points_per_cell: int = 4) -> tuple[pd.DataFrame, dict]:
    from ogbench.utils import load_dataset

    from cgcivl import sampling
    from cgcivl.agents import make_agent
    from cgcivl.evaluate import make_eval_env
    from cgcivl.train import load_params

    run_dir = Path(run_dir)
    run = json.loads((run_dir / "run.json").read_text())
    cell, hp = run["cell"], C.recorded_hyperparameters(run)
    if not cell["dataset"].startswith("pointmaze"):
        raise ValueError(f"{run_dir}: value maps need a point maze (observation = xy), not {cell['dataset']}")
    dataset = load_dataset(run["dataset_path"], compact_dataset=False)
    agent = make_agent(cell["method"], hp, dataset["actions"].shape[1])
    params = load_params(agent, sampling.from_ogbench(dataset), run_dir)
    env = make_eval_env(cell["dataset"])
    _, info = env.reset(seed=0, options=dict(task_id=task_id))
    maze = env.unwrapped
    points = grid_points(maze, points_per_cell)
    goals = np.repeat(np.asarray(info["goal"], np.float32)[None], len(points), axis=0)
    values = agent.goal_values(params, jnp.asarray(points), jnp.asarray(goals))
    value_name = next(iter(values))
    actions = agent.act(params, jnp.asarray(points), jnp.asarray(goals), jax.random.PRNGKey(0), 0.0)
    actions = np.clip(np.asarray(actions), -1, 1)
    frame = pd.DataFrame({"x": points[:, 0], "y": points[:, 1], "value": np.asarray(values[value_name]),
                          "action_x": actions[:, 0], "action_y": actions[:, 1]})
    meta = {"cell": cell, "task_id": task_id, "value_name": value_name,
            "goal_xy": [float(v) for v in np.asarray(info["goal"])[:2]], "maze": maze_layout(maze),
            "run_git_commit": run.get("git_commit"), **io.provenance()}
    env.close()
    return frame, meta


def write_value_map(run_dir, task_id: int, out_path, points_per_cell: int = 4) -> None:
    frame, meta = value_map(run_dir, task_id, points_per_cell)
    io.save_parquet(out_path, frame, meta)
