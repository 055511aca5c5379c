"""An exact small problem for CGCIVL's mechanism (Section 4): what expectile TD gets wrong on it, and what
the quasimetric, the penalty and the alignment each change.

    python -m cgcivl.analysis.exact [--steps 6000] [--out table.csv]

The dataset, 20 states observed as one-hot vectors, discount 0.9 (floor -1 / (1 - gamma) = -10):
  trajectory A  0 -> 1 -> 2 -> 3 -> 4 -> 5 -> 6 -> 7, then 7 -> 7 (a sink: the end of A stays put)
  trajectory B  8 -> 9 -> 3 -> 10 -> 11 -> 12 -> 13, then 13 -> 13 (crosses A at the junction 3)
  the island    14 -> 15 -> ... -> 19, 19 observed only as a next state (nothing follows it)
Each trajectory appears `copies` times. Pair classes over the 19 states that rows start from (source and
goal, goal != source):
  in_trajectory  g later on s's own trajectory;
  cross          g reachable from s only by stitching A and B at the junction (0-2 -> 10-13, 8-9 -> 4-7);
  island         s on the island and g not reachable (the pairs TD bootstraps from the state with no data);
  unconnected    every other unreachable pair (backward goals on A and B, A/B -> island).

Why TD errs here, by construction (`td_fixed_point` computes it exactly): a TD goal is a later state of the
row's own trajectory or (1 - alpha of the time) a random state. At the junction a cross goal is paired with
A's and B's transitions alike, and the expectile (tau < 1) of the good and the bad successor lies below the
good one: cross pairs are under-estimated, and the error flows back along A and B. On the island nothing is
known of state 19, so every island pair bootstraps from its untrained value and is over-estimated.

What the paper claims of each part (Section 4), checked by `claims`:
  Prop. 4.2/4.3  the penalty pushes the values of unconnected pairs (the island) down towards the floor;
  Prop. 4.4      the quasimetric V_d lifts the cross pairs towards their stitched values, via the triangle
                 inequality through the junction, above what the same penalty leaves without it;
  Eq. (13)       the alignment carries V_d's values into V_theta_v, the value the policy reads.
"""
from __future__ import annotations

import argparse
import functools
import sys

import numpy as np
import pandas as pd

GAMMA = 0.9
FLOOR = -1.0 / (1.0 - GAMMA)
NUM_STATES = 20
JUNCTION = 3
TRAJECTORIES = {"A": [0, 1, 2, 3, 4, 5, 6, 7, 7, 7], "B": [8, 9, 3, 10, 11, 12, 13, 13, 13],
                "island": [14, 15, 16, 17, 18, 19]}
CLASSES = ("in_trajectory", "cross", "island", "unconnected")
# The networks of the problem: small and fast, the agents' defaults otherwise (config/agents.yaml).
PROBLEM_HP = {"value_hidden_dims": [64, 64], "actor_hidden_dims": [64, 64], "batch_size": 256, "lr": 1e-3,
              "latent_dim": 32, "discount": GAMMA, "subgoal_steps": 2, "goal_alpha": 0.5}


def dataset(copies: int = 10) -> dict:
    """The problem's transitions in OGBench's non-compact form (load_dataset(..., compact_dataset=False))."""
    obs, nxt, terminals = [], [], []
    for _ in range(copies):
        for states in TRAJECTORIES.values():
            obs += states[:-1]
            nxt += states[1:]
            terminals += [0.0] * (len(states) - 2) + [1.0]
    one_hot = np.eye(NUM_STATES, dtype=np.float32)
    return {"observations": one_hot[obs], "next_observations": one_hot[nxt],
            "actions": np.ones((len(obs), 1), np.float32), "terminals": np.asarray(terminals, np.float32)}


def _rows():
    """(source state, next state, trajectory name, position) of one copy's transitions."""
    return [(states[p], states[p + 1], name, p) for name, states in TRAJECTORIES.items()
            for p in range(len(states) - 1)]


def shortest_paths() -> np.ndarray:
    """[s, g] steps of the shortest path over the dataset's transitions (inf where none)."""
    dist = np.full((NUM_STATES, NUM_STATES), np.inf)
    np.fill_diagonal(dist, 0.0)
    for s, s2, _, _ in _rows():
        if s != s2:
            dist[s, s2] = min(dist[s, s2], 1.0)
    for k in range(NUM_STATES):  # Floyd-Warshall: 20 states
        dist = np.minimum(dist, dist[:, [k]] + dist[[k], :])
    return dist


def truth() -> pd.DataFrame:
    """One row per (source state, goal state), goal != source, both states a row's observation (the goals a
    sampler can draw; 19 is none): class, steps, true value."""
    dist = shortest_paths()
    sources = sorted({s for s, _, _, _ in _rows()})
    later = {(s, g) for states in TRAJECTORIES.values() for i, s in enumerate(states) for g in states[i + 1:]}
    island = set(TRAJECTORIES["island"])
    rows = []
    for s in sources:
        for g in sources:
            if g == s:
                continue
            if (s, g) in later:
                kind = "in_trajectory"
            elif np.isfinite(dist[s, g]):
                kind = "cross"
            else:
                kind = "island" if s in island else "unconnected"
            hops = dist[s, g]
            v = -(1.0 - GAMMA ** hops) / (1.0 - GAMMA) if np.isfinite(hops) else FLOOR
            rows.append({"source": s, "goal": g, "pair_class": kind, "hops": hops, "v_true": v})
    return pd.DataFrame(rows)


def goal_weights(p_cur: float, p_traj: float, p_rand: float, discount: float = GAMMA) -> np.ndarray:
    """[row, g]: the probability that a TD batch pairs row (of `_rows()`) with goal g, as cgcivl.sampling
    draws it: the row's own state, a later state of its trajectory at a geometric offset (clipped at the
    trajectory's last source state), or the state of a uniformly random row."""
    rows = _rows()
    w = np.zeros((len(rows), NUM_STATES))
    freq = np.bincount([s for s, _, _, _ in rows], minlength=NUM_STATES) / len(rows)
    for i, (s, _, name, p) in enumerate(rows):
        states = TRAJECTORIES[name]
        last = len(states) - 2
        w[i, s] += p_cur
        offsets = np.arange(1, 2000)
        prob = (1.0 - discount) * discount ** (offsets - 1)
        np.add.at(w[i], [states[min(p + o, last)] for o in offsets], p_traj * prob)
        w[i] += p_rand * freq
    return w


def _expectile(targets, weights, tau: float, iters: int = 50) -> np.ndarray:
    """Per column, the `tau`-expectile of `targets` [rows, g] under `weights` [rows, g] (fixed-point
    iteration of its weighted-mean form); nan where a column has no weight."""
    with np.errstate(invalid="ignore", divide="ignore"):
        v = (weights * targets).sum(0) / weights.sum(0)
        for _ in range(iters):
            a = np.where(targets > v, tau, 1.0 - tau) * weights
            v = (a * targets).sum(0) / a.sum(0)
    return v


def td_fixed_point(p_cur: float, p_traj: float, p_rand: float, expectile: float, untrained: float = 0.0,
                   iters: int = 200) -> np.ndarray:
    """[s, g]: the exact fixed point of goal-conditioned expectile TD (Eq. 11) on the problem, every pair a
    table entry: V(s, g) is the `expectile` of r + gamma V(s', g) over the rows leaving s, weighted by how
    often the sampler pairs each row with g. A state never a source (19) keeps `untrained` (a network's
    output there is whatever its neighbours make it; 0 is where a fresh one starts)."""
    rows = _rows()
    weights = goal_weights(p_cur, p_traj, p_rand)
    src, nxt = np.array([r[0] for r in rows]), np.array([r[1] for r in rows])
    values = np.full((NUM_STATES, NUM_STATES), float(untrained))
    np.fill_diagonal(values, 0.0)
    leaving = {s: np.flatnonzero(src == s) for s in np.unique(src)}
    for _ in range(iters):
        new = values.copy()
        for s, out in leaving.items():
            v = _expectile(-1.0 + GAMMA * values[nxt[out]], weights[out], expectile)
            trained = np.isfinite(v) & (np.arange(NUM_STATES) != s)
            new[s, trained] = v[trained]
        values = new
    return values


def class_errors(pairs: pd.DataFrame, value_names) -> pd.DataFrame:
    """Mean error V - V* per value and pair class (and the mean |V_theta_v - V_theta_d| where both exist)."""
    rows = []
    for name in value_names:
        err = pairs[name] - pairs.v_true
        rows += [{"value": name, "pair_class": k, "error_mean": float(err[pairs.pair_class == k].mean())}
                 for k in CLASSES]
    if {"V_theta_v", "V_theta_d"} <= set(value_names):
        gap = (pairs.V_theta_v - pairs.V_theta_d).abs()
        rows += [{"value": "|V_v - V_d|", "pair_class": k, "error_mean": float(gap[pairs.pair_class == k].mean())}
                 for k in CLASSES]
    return pd.DataFrame(rows)


def problem_hp(method: str, **overrides) -> dict:
    """`method`'s defaults (config/agents.yaml) at the problem's sizes, with `overrides`, goal mixtures
    re-derived from the alphas."""
    from cgcivl import config as C

    hp = {**C.agent_defaults()[method], **{k: v for k, v in PROBLEM_HP.items() if k in C.agent_defaults()[method]}}
    hp.update(overrides)
    C.apply_goal_alphas(hp)
    return hp


def train_values(method: str, hp: dict, steps: int, seed: int = 0, copies: int = 10) -> pd.DataFrame:
    """Train `method` with `hp` on the problem for `steps` updates; its values on every pair of `truth()`."""
    import jax
    import jax.numpy as jnp

    from cgcivl import sampling
    from cgcivl.agents import batch_spec, make_agent
    from cgcivl.train import train_chunk

    data = sampling.from_ogbench(dataset(copies))
    agent = make_agent(method, hp, action_dim=1)
    state = agent.init(jax.random.PRNGKey(seed), data.observations[:1], data.observations[:1])
    chunk = jax.jit(functools.partial(train_chunk, agent, batch_spec(agent), steps))
    state, _, metrics = chunk(state, jax.random.PRNGKey(seed + 1), data)
    if float(metrics["params_finite"]) != 1.0:
        raise RuntimeError(f"{method} diverged on the exact problem")
    pairs = truth()
    eye = jnp.eye(NUM_STATES)
    for name, v in agent.goal_values(state.params, eye[pairs.source.to_numpy()], eye[pairs.goal.to_numpy()]).items():
        pairs[name] = np.asarray(v)
    return pairs


# The readings measured, each CGCIVL with overrides: the ablations of the four parts and the
# formulations beside them. `eta` strong enough that the penalty moves the island (see `claims`).
STRONG_ETA = 0.5
VARIANTS = {
    "td_alone": {"quasimetric_distillation": False, "eta": 0.0},
    "penalty_on_v": {"quasimetric_distillation": False},
    "penalty_on_v_strong_eta": {"quasimetric_distillation": False, "eta": STRONG_ETA},
    "quasimetric_no_penalty": {"eta": 0.0},
    "cgcivl": {},
    "cgcivl_strong_eta": {"eta": STRONG_ETA},
    "constrained": {"distill_form": "constrained", "eta": STRONG_ETA},
    "constrained_alpha_d1": {"distill_form": "constrained", "eta": STRONG_ETA, "distill_alpha": 1.0},
    "split": {"split_by_trajectory": True},
    "split_strong_eta": {"split_by_trajectory": True, "eta": STRONG_ETA},
    "split_constrained": {"split_by_trajectory": True, "distill_form": "constrained", "eta": STRONG_ETA},
}


def measure(variants: dict = VARIANTS, steps: int = 6000, seed: int = 0) -> pd.DataFrame:
    """Per variant, value and pair class: the mean error on the problem after `steps` updates."""
    frames = []
    for name, overrides in variants.items():
        pairs = train_values("cgcivl", problem_hp("cgcivl", **overrides), steps, seed)
        values = [v for v in ("V_theta_v", "V_theta_d") if v in pairs]
        frames.append(class_errors(pairs, values).assign(variant=name))
    return pd.concat(frames, ignore_index=True)[["variant", "value", "pair_class", "error_mean"]]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--steps", type=int, default=6000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", help="write the table here (.csv)")
    args = parser.parse_args(argv)
    hp = problem_hp("cgcivl")
    exact = td_fixed_point(hp["value_p_curgoal"], hp["value_p_trajgoal"], hp["value_p_randomgoal"], hp["expectile"])
    pairs = truth()
    pairs["V_td_exact"] = exact[pairs.source, pairs.goal]
    table = pd.concat([class_errors(pairs, ["V_td_exact"]).assign(variant="td_fixed_point"),
                       measure(steps=args.steps, seed=args.seed)], ignore_index=True)
    wide = table.pivot_table(index=["variant", "value"], columns="pair_class", values="error_mean", sort=False)
    print(wide[list(CLASSES)].to_string(float_format=lambda x: f"{x:+.2f}"))
    if args.out:
        from cgcivl import io

        with io.atomic_path(args.out) as tmp:
            table.to_csv(tmp, index=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
