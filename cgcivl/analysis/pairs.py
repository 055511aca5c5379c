"""Section 3's claim, measured: how a trained run's values err on in-trajectory, cross-trajectory connected
and unconnected state-goal pairs.

    python -m cgcivl.analysis.pairs --run results/<name>/runs/<method>/<dataset>/<variant>/seed<k>

Ground truth is the dataset's own transition graph. States are discretised into cells (the first `dims`
coordinates, cell size = the median step length, so one hop is about one step); every transition s -> s'
is a directed edge cell(s) -> cell(s'). For a pair (s, g): `in_trajectory` if g is a later state of s's
trajectory, else `connected` if cell(g) is reachable from cell(s), else `unconnected`. The true value is
V*(s, g) = -(1 - gamma^d) / (1 - gamma) with d the hop distance, and -1 / (1 - gamma) when unreachable.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import jax.numpy as jnp
import numpy as np
import pandas as pd
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import shortest_path

CLASSES = ("in_trajectory", "connected", "unconnected")


def discretise(points: np.ndarray, cell_size: float) -> np.ndarray:
    return np.floor(points / cell_size).astype(np.int64)


def cell_graph(obs: np.ndarray, next_obs: np.ndarray, cell_size: float, dims: int):
    """(cell id of every row, cell id of every row's next state, adjacency) over the dataset's cells."""
    cells = np.concatenate([discretise(obs[:, :dims], cell_size), discretise(next_obs[:, :dims], cell_size)])
    _, ids = np.unique(cells, axis=0, return_inverse=True)
    ids = ids.reshape(-1)
    src, dst = ids[: len(obs)], ids[len(obs):]
    n = int(ids.max()) + 1
    keep = src != dst
    adjacency = csr_matrix((np.ones(keep.sum()), (src[keep], dst[keep])), shape=(n, n))
    return src, dst, adjacency


def sample_pairs(rng, traj_end: np.ndarray, num_sources: int, goals_per_source: int):
    """Source rows, and per source half future rows of its own trajectory and half uniform random rows."""
    n = len(traj_end)
    sources = rng.integers(0, n, num_sources)
    src = np.repeat(sources, goals_per_source)
    half = goals_per_source // 2
    future = rng.integers(src, traj_end[src] + 1).reshape(num_sources, goals_per_source)[:, :half]
    random = rng.integers(0, n, (num_sources, goals_per_source - half))
    return src, np.concatenate([future, random], axis=1).reshape(-1)


def classify_pairs(src, goal, traj_end, cell_of_row, adjacency, discount: float) -> pd.DataFrame:
    """One row per pair: its class, hop distance and true value."""
    sources = np.unique(cell_of_row[src])
    dist = shortest_path(adjacency, directed=True, unweighted=True, indices=sources)
    row_of = {c: i for i, c in enumerate(sources)}
    hops = dist[[row_of[c] for c in cell_of_row[src]], cell_of_row[goal]]
    same_traj = (goal >= src) & (goal <= traj_end[src])
    reachable = np.isfinite(hops)
    kind = np.where(same_traj, "in_trajectory", np.where(reachable, "connected", "unconnected"))
    v_true = np.where(reachable, -(1.0 - discount ** np.where(reachable, hops, 0.0)) / (1.0 - discount),
                      -1.0 / (1.0 - discount))
    return pd.DataFrame({"source": src, "goal": goal, "pair_class": kind, "hops": hops, "v_true": v_true})


def ranking(pairs: pd.DataFrame, value: str) -> dict:
    """Per source state with both kinds of goal: is every unconnected goal valued below every connected
    (in-trajectory or cross-trajectory) one? Also the fraction of (connected, unconnected) goal pairs of
    the same source that are ordered correctly."""
    strict, ordered, total, sources = 0, 0, 0, 0
    for _, g in pairs.groupby("source"):
        unc = g.loc[g.pair_class == "unconnected", value].to_numpy()
        con = g.loc[g.pair_class != "unconnected", value].to_numpy()
        if len(unc) == 0 or len(con) == 0:
            continue
        sources += 1
        strict += bool(unc.max() < con.min())
        ordered += int((con[:, None] > unc[None, :]).sum())
        total += con.size * unc.size
    return {"sources_compared": sources, "all_unconnected_below_connected": strict / max(sources, 1),
            "pairwise_order_correct": ordered / max(total, 1)}


def summarise(pairs: pd.DataFrame, value_names) -> pd.DataFrame:
    rows = []
    for name in value_names:
        for kind in CLASSES:
            g = pairs[pairs.pair_class == kind]
            err = g[name] - g.v_true
            rows.append({"value": name, "pair_class": kind, "pairs": len(g), "v_mean": g[name].mean(),
                         "v_true_mean": g.v_true.mean(), "error_mean": err.mean(),
                         "overestimate_fraction": (err > 0).mean() if len(g) else np.nan})
        rank = ranking(pairs, name)
        rows.append({"value": name, "pair_class": "ranking", **rank})
    return pd.DataFrame(rows)


def analyse(agent, params, dataset: dict, discount: float, cell_size: float | None = None, dims: int | None = None,
            num_sources: int = 200, goals_per_source: int = 32, seed: int = 0):
    """(per-pair frame, summary frame) for `agent` with `params` on an OGBench-format `dataset` dict
    (load_dataset(..., compact_dataset=False))."""
    obs, next_obs = dataset["observations"], dataset["next_observations"]
    dims = dims or min(obs.shape[1], 2)
    if cell_size is None:
        cell_size = float(np.median(np.linalg.norm(next_obs[:, :dims] - obs[:, :dims], axis=1)))
    terminal_locs = np.flatnonzero(dataset["terminals"] > 0)
    traj_end = terminal_locs[np.searchsorted(terminal_locs, np.arange(len(obs)))]
    cell_of_row, _, adjacency = cell_graph(obs, next_obs, cell_size, dims)
    rng = np.random.default_rng(seed)
    src, goal = sample_pairs(rng, traj_end, num_sources, goals_per_source)
    pairs = classify_pairs(src, goal, traj_end, cell_of_row, adjacency, discount)
    values = agent.goal_values(params, jnp.asarray(obs[src]), jnp.asarray(obs[goal]))
    for name, v in values.items():
        pairs[name] = np.asarray(v)
    summary = summarise(pairs, list(values))
    summary.attrs["cell_size"] = cell_size
    return pairs, summary


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--run", required=True, help="a run directory (with run.json and params.msgpack)")
    parser.add_argument("--cell-size", type=float, default=None, help="default: the median step length")
    parser.add_argument("--sources", type=int, default=200)
    parser.add_argument("--goals-per-source", type=int, default=32)
    parser.add_argument("--out", help="write the summary here (.csv), the pairs beside it (.pairs.parquet)")
    args = parser.parse_args(argv)
    from ogbench.utils import load_dataset

    from cgcivl import sampling
    from cgcivl.agents import make_agent
    from cgcivl.train import load_params

    run_dir = Path(args.run)
    if not (run_dir / "run.json").exists():
        print(f"error: {run_dir} has no run.json (not a finished run)", file=sys.stderr)
        return 2
    run = json.loads((run_dir / "run.json").read_text())
    hp, method = run["hyperparameters"], run["cell"]["method"]
    dataset = load_dataset(run["dataset_path"], compact_dataset=False)
    agent = make_agent(method, hp, dataset["actions"].shape[1])
    if not hasattr(agent, "goal_values"):
        print(f"error: {method} has no goal-conditioned value to analyse", file=sys.stderr)
        return 2
    params = load_params(agent, sampling.from_ogbench(dataset), run_dir)
    pairs, summary = analyse(agent, params, dataset, hp["discount"], args.cell_size,
                             num_sources=args.sources, goals_per_source=args.goals_per_source)
    print(f"# {method} {run['cell']['dataset']} {run['cell']['variant']} seed {run['cell']['seed']}, "
          f"cell size {summary.attrs['cell_size']:.3g}")
    print(summary.to_string(index=False, float_format=lambda x: f"{x:.3f}"))
    if args.out:
        from cgcivl import io

        with io.atomic_path(args.out) as tmp:
            summary.to_csv(tmp, index=False)
        io.save_parquet(Path(args.out).with_suffix(".pairs.parquet"), pairs, {"run": run["cell"]})
    return 0


if __name__ == "__main__":
    sys.exit(main())
