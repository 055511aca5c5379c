"""Section 3's claim, measured: how a trained run's values err on in-trajectory, cross-trajectory connected
and unconnected state-goal pairs.

    python -m cgcivl.analysis.pairs --run results/<name>/runs/<method>/<dataset>/<variant>/seed<k>

Ground truth is the dataset's own transition graph (Definition 3.2). States are discretised into square
cells (the first `dims` coordinates); every transition s -> s' is a directed edge cell(s) -> cell(s') of
cost 1. For a pair (s, g): `in_trajectory` if g is a later state of s's trajectory, else `connected` if
cell(g) is reachable from cell(s), else `unconnected`. The true value is V*(s, g) = -(1 - gamma^d) / (1 -
gamma) with d the shortest path in steps, and -1 / (1 - gamma) when unreachable.

The cell size decides the answer both ways: a large cell lets a path jump inside a cell for free (too few
steps), a small one leaves transitions unjoined (detours, pairs that look unconnected). `ground_truth`
measures the mean distance of the pairs at cell sizes of 2, 1, 1/2, 1/4 and 1/8 median step lengths and
takes the size where the answer changes least against its neighbours; that change is the truth's stated
error (`truth_error`, relative). On pointmaze-large-stitch the plateau is at half a median step (REPRODUCTION.md).

The policies read value *differences* (Eqs. 14, 15): the advantage V(x, g) - V(s, g) of a step x of the
dataset from s, either its next state s' (the low level's and a flat policy's advantage) or the subgoal
s_{t+k} of the same trajectory (the high level's). `advantage_signs` scores, per pair (s, g) of the sample,
whether sign(V(x, g) - V(s, g)) agrees with sign(D(s, g) - D(x, g)), D the shortest path of the truth
below; pairs whose |D(s, g) - D(x, g)| is under `tie_steps` (near-ties, inside the truth's resolution) and
pairs with D infinite are left out. Goals are "near" or "far" by D(s, g) against the sample's median.

The pairs and their truth depend on the dataset only, so they are computed once per dataset
(`write_ground_truth`, rule `pair_truth`) and every run on it is scored on the same pairs.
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

from cgcivl.io import cli_description

CLASSES = ("in_trajectory", "connected", "unconnected")
CELL_FACTORS = (2.0, 1.0, 0.5, 0.25, 0.125)  # candidate cell sizes, in median step lengths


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


def trajectory_ends(terminals: np.ndarray) -> np.ndarray:
    """Per row, the row of the last transition of its trajectory."""
    terminal_locs = np.flatnonzero(terminals > 0)
    return terminal_locs[np.searchsorted(terminal_locs, np.arange(len(terminals)))]


def sample_pairs(rng, traj_end: np.ndarray, num_sources: int, goals_per_source: int):
    """Source rows, and per source half future rows of its own trajectory and half uniform random rows."""
    n = len(traj_end)
    sources = rng.integers(0, n, num_sources)
    src = np.repeat(sources, goals_per_source)
    half = goals_per_source // 2
    future = rng.integers(src, traj_end[src] + 1).reshape(num_sources, goals_per_source)[:, :half]
    random = rng.integers(0, n, (num_sources, goals_per_source - half))
    return src, np.concatenate([future, random], axis=1).reshape(-1)


def cell_distances(from_cells, to_cells, adjacency) -> np.ndarray:
    """Shortest path in steps from each of `from_cells` to the matching `to_cells`; inf if none."""
    sources = np.unique(from_cells)
    dist = shortest_path(adjacency, directed=True, unweighted=True, indices=sources)
    row_of = {c: i for i, c in enumerate(sources)}
    return dist[[row_of[c] for c in from_cells], to_cells]


def hop_distances(src, goal, obs, next_obs, cell_size: float, dims: int) -> np.ndarray:
    """Shortest path in steps from cell(src row) to cell(goal row) over the transition graph; inf if none."""
    cell_of_row, _, adjacency = cell_graph(obs, next_obs, cell_size, dims)
    return cell_distances(cell_of_row[src], cell_of_row[goal], adjacency)


def step_distances(src, goal, traj_end, obs, next_obs, cell_size: float, dims: int, subgoal_steps: int) -> dict:
    """The two steps a policy's advantage reads from each source row, and their distances to the goal row:
    `next_hops` from s' (the row's next state), `subgoal` (the row min(t + k, last row of the trajectory):
    HIQL's low-level subgoal, and its high-level target for goals beyond it; for an in-trajectory goal nearer
    than k steps the high level targets the goal itself, which this step passes, so there the true sign is
    negative) and `subgoal_hops` from its state."""
    cell_of_row, cell_of_next, adjacency = cell_graph(obs, next_obs, cell_size, dims)
    subgoal = np.minimum(src + subgoal_steps, traj_end[src])
    return {"next_hops": cell_distances(cell_of_next[src], cell_of_row[goal], adjacency), "subgoal": subgoal,
            "subgoal_hops": cell_distances(cell_of_row[subgoal], cell_of_row[goal], adjacency)}


def true_value(hops: np.ndarray, discount: float) -> np.ndarray:
    reachable = np.isfinite(hops)
    return np.where(reachable, -(1.0 - discount ** np.where(reachable, hops, 0.0)) / (1.0 - discount),
                    -1.0 / (1.0 - discount))


def classify_pairs(src, goal, traj_end, hops, discount: float) -> pd.DataFrame:
    """One row per pair: its class, hop distance and true value."""
    same_traj = (goal >= src) & (goal <= traj_end[src])
    kind = np.where(same_traj, "in_trajectory", np.where(np.isfinite(hops), "connected", "unconnected"))
    return pd.DataFrame({"source": src, "goal": goal, "pair_class": kind, "hops": hops,
                         "v_true": true_value(hops, discount)})


def choose_cell_size(sizes, hops_by_size) -> tuple[int, pd.DataFrame]:
    """(index of the chosen size, the sweep as a table). Sizes in decreasing order; each size's mean hop
    distance is taken over the pairs reachable at every size, and its change is the larger relative
    difference to its neighbours; the interior size with the smallest change wins."""
    common = np.all([np.isfinite(h) for h in hops_by_size], axis=0)
    means = np.array([h[common].mean() for h in hops_by_size])
    change = np.full(len(sizes), np.nan)
    for i in range(1, len(sizes) - 1):
        change[i] = max(abs(means[i] - means[i - 1]), abs(means[i + 1] - means[i])) / means[i]
    sweep = pd.DataFrame({"cell_size": sizes, "mean_hops": means, "relative_change": change,
                          "unreachable": [int((~np.isfinite(h)).sum()) for h in hops_by_size]})
    return int(np.nanargmin(change)), sweep


def ground_truth(dataset: dict, discount: float, cell_size: float | None = None, dims: int | None = None,
                 num_sources: int = 200, goals_per_source: int = 32, seed: int = 0, subgoal_steps: int = 25):
    """(pairs frame, info) for an OGBench-format `dataset` dict (load_dataset(..., compact_dataset=False)).
    Without `cell_size`, the size is chosen by `choose_cell_size` over CELL_FACTORS median step lengths and
    info says the sweep and the truth's relative error. Each pair also carries the distances from its
    source's next state and subgoal `subgoal_steps` ahead (`step_distances`), for `advantage_signs`."""
    obs, next_obs = dataset["observations"], dataset["next_observations"]
    dims = dims or min(obs.shape[1], 2)
    traj_end = trajectory_ends(dataset["terminals"])
    src, goal = sample_pairs(np.random.default_rng(seed), traj_end, num_sources, goals_per_source)
    median_step = float(np.median(np.linalg.norm(next_obs[:, :dims] - obs[:, :dims], axis=1)))
    if cell_size is not None:
        hops, info = hop_distances(src, goal, obs, next_obs, cell_size, dims), {"truth_error": None, "sweep": None}
    else:
        sizes = [f * median_step for f in CELL_FACTORS]
        all_hops = [hop_distances(src, goal, obs, next_obs, c, dims) for c in sizes]
        best, sweep = choose_cell_size(sizes, all_hops)
        cell_size, hops = sizes[best], all_hops[best]
        info = {"truth_error": float(sweep.relative_change[best]), "sweep": sweep.to_dict("records")}
    info.update(cell_size=float(cell_size), median_step=median_step, dims=dims, discount=discount,
                num_sources=num_sources, goals_per_source=goals_per_source, seed=seed, subgoal_steps=subgoal_steps)
    pairs = classify_pairs(src, goal, traj_end, hops, discount)
    steps = step_distances(src, goal, traj_end, obs, next_obs, cell_size, dims, subgoal_steps)
    return pairs.assign(**steps), info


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


def summarise(pairs: pd.DataFrame, value_names, floor: float, floor_margin: float = 5.0) -> pd.DataFrame:
    """Per value and pair class: mean value and truth, mean error and mean |error|, the share over-estimated,
    and the share more than `floor_margin` below the discount floor; plus the ranking row."""
    rows = []
    for name in value_names:
        for kind in CLASSES:
            g = pairs[pairs.pair_class == kind]
            err = g[name] - g.v_true
            rows.append({"value": name, "pair_class": kind, "pairs": len(g), "v_mean": g[name].mean(),
                         "v_true_mean": g.v_true.mean(), "error_mean": err.mean(), "abs_error_mean": err.abs().mean(),
                         "overestimate_fraction": (err > 0).mean() if len(g) else np.nan,
                         "below_floor_fraction": (g[name] < floor - floor_margin).mean() if len(g) else np.nan})
        rank = ranking(pairs, name)
        rows.append({"value": name, "pair_class": "ranking", **rank})
    return pd.DataFrame(rows)


STEPS = {"transition": "next_hops", "subgoal": "subgoal_hops"}  # the step x of each advantage, by its distance
GOAL_CLASSES = ("in_trajectory", "connected", "all")
BANDS = ("near", "far", "all")


def step_value(name: str, step: str) -> str:
    """The per-pair column of value `name` at the step's state x: V(x, g)."""
    return f"{name}@{step}"


def advantage_signs(pairs: pd.DataFrame, value_names, tie_steps: float = 1.0) -> pd.DataFrame:
    """Per value, step (`transition`: s -> s'; `subgoal`: s_t -> s_{t+k}), goal class (in-trajectory,
    cross-trajectory connected, both) and band (goals nearer or farther than the median D(s, g) of the
    sample's finite pairs, or all): the share of pairs whose advantage V(x, g) - V(s, g) has the sign of
    D(s, g) - D(x, g). Pairs with an infinite distance or |D(s, g) - D(x, g)| < `tie_steps` are left out."""
    hops = pairs.hops.to_numpy()
    finite = np.isfinite(hops)
    far_from = float(np.median(hops[finite])) if finite.any() else np.nan
    bands = {"near": hops <= far_from, "far": hops > far_from, "all": np.ones(len(pairs), bool)}
    classes = {"all": pairs.pair_class.isin(["in_trajectory", "connected"]).to_numpy(),
               **{k: (pairs.pair_class == k).to_numpy() for k in GOAL_CLASSES[:2]}}
    rows = []
    for name in value_names:
        for step, hops_col in STEPS.items():
            step_hops = pairs[hops_col].to_numpy()
            with np.errstate(invalid="ignore"):  # inf - inf: left out below
                true_gain = hops - step_hops
                valid = finite & np.isfinite(step_hops) & (np.abs(true_gain) >= tie_steps)
            agree = np.sign(pairs[step_value(name, step)].to_numpy() - pairs[name].to_numpy()) == np.sign(true_gain)
            for goal_class in GOAL_CLASSES:
                for band in BANDS:
                    keep = valid & classes[goal_class] & bands[band]
                    rows.append({"value": name, "pair_class": "advantage_sign", "step": step, "goal_class": goal_class,
                                 "band": band, "pairs": int(keep.sum()), "far_from_hops": far_from,
                                 "sign_accuracy": float(agree[keep].mean()) if keep.any() else np.nan})
    return pd.DataFrame(rows)


def analyse(agent, params, dataset: dict, discount: float, truth: pd.DataFrame | None = None,
            floor_margin: float = 5.0, tie_steps: float = 1.0, **truth_kw):
    """(per-pair frame, summary frame) for `agent` with `params`: its values on the pairs of `truth` (from
    `ground_truth`, computed here with `truth_kw` if not given), at each pair's source, next state and
    subgoal; the summary holds `summarise`'s rows and `advantage_signs`'."""
    if truth is None:
        truth, info = ground_truth(dataset, discount, **truth_kw)
    else:
        info = {}
    if missing := sorted({"next_hops", "subgoal", "subgoal_hops"} - set(truth.columns)):
        raise ValueError(f"the ground truth has no {missing}: it was written before advantage signs; "
                         f"write it again (rule pair_truth)")
    pairs = truth.copy()
    pairs["v_true"] = true_value(pairs.hops.to_numpy(), discount)  # the run's discount
    obs, goals = dataset["observations"], jnp.asarray(dataset["observations"][pairs.goal.to_numpy()])
    states = {None: obs[pairs.source.to_numpy()], "transition": dataset["next_observations"][pairs.source.to_numpy()],
              "subgoal": obs[pairs.subgoal.to_numpy()]}
    names = []
    for step, x in states.items():
        for name, v in agent.goal_values(params, jnp.asarray(x), goals).items():
            pairs[name if step is None else step_value(name, step)] = np.asarray(v)
            names += [name] if step is None else []
    summary = pd.concat([summarise(pairs, names, -1.0 / (1.0 - discount), floor_margin),
                         advantage_signs(pairs, names, tie_steps)], ignore_index=True)
    summary.attrs.update(info)
    return pairs, summary


def write_ground_truth(dataset_path, out, discount: float, **kw) -> dict:
    """The pairs of one dataset with their truth, as Parquet (the info in its metadata); returns the info."""
    from ogbench.utils import load_dataset

    from cgcivl import io

    pairs, info = ground_truth(load_dataset(str(dataset_path), compact_dataset=False), discount, **kw)
    io.save_parquet(out, pairs, {"ground_truth": info, "dataset": str(Path(dataset_path).name)})
    return info


def read_ground_truth(path) -> tuple[pd.DataFrame, dict]:
    from cgcivl import io

    return pd.read_parquet(path), io.parquet_metadata(path).get("ground_truth", {})


def analyse_run(run_dir, truth_path=None, out=None, floor_margin: float = 5.0, tie_steps: float = 1.0,
                **truth_kw) -> pd.DataFrame:
    """The Section 3 summary of a finished run (run.json and params.msgpack in `run_dir`), on the pairs of
    `truth_path` if given (else computed here with `truth_kw`); written to `out` (.csv, pairs beside it as
    .pairs.parquet) if given."""
    from ogbench.utils import load_dataset

    from cgcivl import config as C
    from cgcivl import io, sampling
    from cgcivl.agents import make_agent
    from cgcivl.train import load_params

    run_dir = Path(run_dir)
    run = json.loads((run_dir / "run.json").read_text())
    hp, method = C.recorded_hyperparameters(run), run["cell"]["method"]
    dataset = load_dataset(run["dataset_path"], compact_dataset=False)
    agent = make_agent(method, hp, dataset["actions"].shape[1])
    if not hasattr(agent, "goal_values"):
        raise ValueError(f"{method} has no goal-conditioned value to analyse")
    params = load_params(agent, sampling.from_ogbench(dataset), run_dir)
    truth, info = read_ground_truth(truth_path) if truth_path else (None, {})
    pairs, summary = analyse(agent, params, dataset, hp["discount"], truth, floor_margin, tie_steps, **truth_kw)
    summary.attrs.update(info)
    summary.insert(0, "run", "/".join(str(run["cell"][k]) for k in ("method", "dataset", "variant", "seed")))
    for key in ("cell_size", "truth_error"):
        summary[key] = summary.attrs.get(key)
    if out:
        with io.atomic_path(out) as tmp:
            summary.to_csv(tmp, index=False)
        io.save_parquet(Path(out).with_suffix(".pairs.parquet"), pairs, {"run": run["cell"]})
    return summary


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=cli_description(__doc__))
    parser.add_argument("--run", required=True, help="a run directory (with run.json and params.msgpack)")
    parser.add_argument("--truth", help="a ground-truth file of rule pair_truth (default: computed here)")
    parser.add_argument("--cell-size", type=float, default=None,
                        help="a fixed cell size (default: chosen by the sweep, see the module docstring)")
    parser.add_argument("--sources", type=int, default=200)
    parser.add_argument("--goals-per-source", type=int, default=32)
    parser.add_argument("--subgoal-steps", type=int, default=25, help="k of the subgoal advantages (HIQL's)")
    parser.add_argument("--tie-steps", type=float, default=1.0, help="near-ties left out of the advantage signs")
    parser.add_argument("--out", help="write the summary here (.csv), the pairs beside it (.pairs.parquet)")
    args = parser.parse_args(argv)
    run_dir = Path(args.run)
    if not (run_dir / "run.json").exists():
        print(f"error: {run_dir} has no run.json (not a finished run)", file=sys.stderr)
        return 2
    try:
        summary = analyse_run(run_dir, args.truth, args.out, tie_steps=args.tie_steps, cell_size=args.cell_size,
                              num_sources=args.sources, goals_per_source=args.goals_per_source,
                              subgoal_steps=args.subgoal_steps)
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    print(f"# {summary.run.iloc[0]}, cell size {summary.attrs['cell_size']:.3g}"
          + (f" (truth error {summary.attrs['truth_error']:.1%})" if summary.attrs.get("truth_error") else ""))
    print(summary.drop(columns=["run"]).to_string(index=False, float_format=lambda x: f"{x:.3f}", line_width=110))
    return 0


if __name__ == "__main__":
    sys.exit(main())
