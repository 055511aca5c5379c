"""Train one cell (method x dataset x variant x seed): init, compiled chunks of updates, evaluation, Parquet.

The hot path is one jitted function per chunk of `log_interval` updates: batch sampling and the update
run inside a `lax.scan` on device, and the host only sees the chunk's mean metrics. `train_chunk` is pure
in (state, key, data), so seeds can be vmapped over it.
"""
from __future__ import annotations

import functools
import time
from pathlib import Path

import flax.serialization
import jax
import jax.numpy as jnp
import numpy as np
import pandas as pd
from tqdm import tqdm

from cgcivl import io, sampling
from cgcivl.data import format as fmt
from cgcivl.results import final_success
from cgcivl.agents import batch_spec, make_agent
from cgcivl.config import Cell
from cgcivl.evaluate import Evaluator


class DivergenceError(RuntimeError):
    """A loss or parameter became NaN or Inf; no result is written for the run."""


def all_finite(tree) -> jax.Array:
    leaves = jax.tree_util.tree_leaves(tree)
    return jnp.stack([jnp.all(jnp.isfinite(x)) for x in leaves]).all()


def train_chunk(agent, batch_spec, length, state, key, data):
    """`length` updates, each on a fresh batch sampled on device; returns the chunk's mean metrics."""
    def one_update(carry, _):
        state, key = carry
        key, k_batch = jax.random.split(key)
        batch = sampling.sample_batch(k_batch, data, batch_spec)
        state, info = agent.update(state, batch)
        return (state, key), info

    (state, key), infos = jax.lax.scan(one_update, (state, key), None, length=length)
    metrics = jax.tree_util.tree_map(lambda x: x.mean(0), infos)
    metrics["params_finite"] = all_finite(state.params).astype(jnp.float32)
    return state, key, metrics


def check_finite(metrics: dict, step: int) -> None:
    for name, value in metrics.items():
        if not np.isfinite(value) or (name == "params_finite" and value != 1.0):
            what = "a parameter" if name == "params_finite" else f"loss '{name}' = {value}"
            raise DivergenceError(f"training diverged at step {step}: {what} is not finite")


def load_params(agent, data, run_dir):
    """The final parameters a run saved (params.msgpack), restored into `agent`'s structure."""
    example = data.observations[:1]
    template = agent.init(jax.random.PRNGKey(0), example, example).params
    return flax.serialization.from_bytes(template, (Path(run_dir) / "params.msgpack").read_bytes())


def train_cell(cell: Cell, hp: dict, dataset_path, out_dir, config_hash: str = "", show_progress: bool = True):
    """Train and evaluate one cell; write params.msgpack (final parameters), train.parquet, eval.parquet and
    run.json into `out_dir` (run.json last: its presence marks a finished run)."""
    out_dir = Path(out_dir)
    start = time.perf_counter()
    evaluator = Evaluator(cell.dataset, hp["eval_episodes"], hp["eval_tasks"])
    env = evaluator.envs[0]
    fmt.validate_file(dataset_path, ob_dim=env.observation_space.shape[0], act_dim=env.action_space.shape[0])
    data = sampling.load(dataset_path)
    action_dim = data.actions.shape[1]
    agent = make_agent(cell.method, hp, action_dim)
    spec = batch_spec(agent)

    key = jax.random.PRNGKey(cell.seed)
    k_init, k_train = jax.random.split(key)
    example = data.observations[:1]
    state = jax.jit(agent.init)(k_init, example, example)
    chunk = jax.jit(functools.partial(train_chunk, agent, spec, hp["log_interval"]), donate_argnums=(0,))
    t0 = time.perf_counter()
    chunk = chunk.lower(state, k_train, data).compile()  # compile once, outside the timed loop
    compile_time = time.perf_counter() - t0
    act = jax.jit(lambda params, obs, goals: agent.act(params, obs, goals, jax.random.PRNGKey(0), 0.0))

    train_rows, eval_rows = [], []
    train_time = eval_time = 0.0
    key = k_train
    with tqdm(total=hp["train_steps"], desc=f"{cell.method} {cell.dataset} s{cell.seed}", unit="step",
              disable=not show_progress, mininterval=5.0) as bar:
        for step in range(hp["log_interval"], hp["train_steps"] + 1, hp["log_interval"]):
            t0 = time.perf_counter()
            state, key, metrics = chunk(state, key, data)
            metrics = {k: float(v) for k, v in jax.device_get(metrics).items()}
            train_time += time.perf_counter() - t0
            check_finite(metrics, step)
            train_rows.append({"step": step, **metrics})
            bar.update(hp["log_interval"])
            bar.set_postfix(value_loss=f"{metrics.get('value_loss', float('nan')):.3g}", refresh=False)
            if step % hp["eval_interval"] == 0:
                t0 = time.perf_counter()
                params = state.params
                policy = lambda obs, goals: act(params, obs, goals)  # noqa: E731
                for row in evaluator.run(policy, cell.seed, step):
                    eval_rows.append({"step": step, **row})
                eval_time += time.perf_counter() - t0
    evaluator.close()

    ids = {"method": cell.method, "dataset": cell.dataset, "variant": cell.variant, "seed": cell.seed}
    eval_frame = pd.DataFrame([{**ids, **r} for r in eval_rows])
    train_frame = pd.DataFrame(train_rows)
    meta = {"cell": ids, "hyperparameters": hp, "config_hash": config_hash, **io.provenance()}
    io.save_bytes(out_dir / "params.msgpack", flax.serialization.to_bytes(jax.device_get(state.params)))
    io.save_parquet(out_dir / "train.parquet", train_frame, meta)
    io.save_parquet(out_dir / "eval.parquet", eval_frame, meta)
    run = {**meta, "dataset_path": str(Path(dataset_path).resolve()),
           "final_success": final_success(eval_frame, hp["final_evals"]),
           "wall_time_s": time.perf_counter() - start, "compile_time_s": compile_time, "train_time_s": train_time, "eval_time_s": eval_time,
           "train_steps_per_s": hp["train_steps"] / train_time, "finished": io.utc_now()}
    io.save_json(out_dir / "run.json", run)
    return run
