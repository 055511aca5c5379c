"""The results schema and loaders: one tidy pandas frame for any set of runs.

eval.parquet holds one row per (step, task, episode) with columns method, dataset, variant, seed, step,
task_id, episode, success (0/1), episode_length; the run's metadata (hyperparameters, config hash, versions,
commit) is in the file's schema metadata. See results/README.md.
"""
from __future__ import annotations

import pandas as pd


EVAL_COLUMNS = ["method", "dataset", "variant", "seed", "step", "task_id", "episode", "success", "episode_length"]


def final_success(eval_frame: pd.DataFrame, final_evals: int) -> float:
    """Mean success (0..1) over the last `final_evals` evaluation steps, tasks weighted equally."""
    steps = sorted(eval_frame["step"].unique())[-final_evals:]
    last = eval_frame[eval_frame["step"].isin(steps)]
    return float(last.groupby(["step", "task_id"])["success"].mean().mean())


def load_evals(paths) -> pd.DataFrame:
    frames = [pd.read_parquet(p) for p in paths]
    if not frames:
        return pd.DataFrame(columns=EVAL_COLUMNS)
    return pd.concat(frames, ignore_index=True)


def final_successes(evals: pd.DataFrame, final_evals: int) -> pd.DataFrame:
    """One row per run: method, dataset, variant, seed, success (percent)."""
    keys = ["method", "dataset", "variant", "seed"]
    rows = [{**dict(zip(keys, k)), "success": 100.0 * final_success(g, final_evals)}
            for k, g in evals.groupby(keys, sort=True)]
    return pd.DataFrame(rows, columns=keys + ["success"])
