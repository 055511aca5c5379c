"""An exact small problem for CGCIVL's mechanism (Section 4): what expectile TD gets wrong on it, and what
the quasimetric, the penalty and the alignment each change.

    python -m cgcivl.analysis.exact --out exact_problem.csv --report exact_problem.md [--steps 6000] [--seeds 0 1 2]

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
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from cgcivl.io import cli_description

GAMMA = 0.9
FLOOR = -1.0 / (1.0 - GAMMA)
NUM_STATES = 20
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


def goal_weights(p_cur: float, p_traj: float, p_rand: float, copies: int = 10,
                 discount: float = GAMMA) -> tuple[np.ndarray, np.ndarray]:
    """(hit, miss), each [row, g]: the probability that a TD batch pairs row (of `_rows()`) with goal state g
    and the goal *row* is the row itself (reward 0, mask 0: cgcivl.sampling's success) or another row (reward
    -1, bootstrapped), as the sampler draws goals: the row itself (p_cur), a later row of its trajectory at a
    geometric offset clipped at the trajectory's last source row (p_traj), or a uniformly random row of the
    `copies` copies (p_rand)."""
    rows = _rows()
    total, hit = np.zeros((len(rows), NUM_STATES)), np.zeros((len(rows), NUM_STATES))
    freq = np.bincount([s for s, _, _, _ in rows], minlength=NUM_STATES) / len(rows)
    offsets = np.arange(1, 2000)
    prob = (1.0 - discount) * discount ** (offsets - 1)
    for i, (s, _, name, p) in enumerate(rows):
        states = TRAJECTORIES[name]
        last = len(states) - 2
        total[i, s] += p_cur
        np.add.at(total[i], [states[min(p + o, last)] for o in offsets], p_traj * prob)
        total[i] += p_rand * freq
        hit[i, s] = p_cur + (p_traj if p == last else 0.0) + p_rand / (copies * len(rows))
    return hit, total - hit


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
                   iters: int = 200, copies: int = 10) -> np.ndarray:
    """[s, g]: the exact fixed point of goal-conditioned expectile TD (Eq. 11) on the problem, every pair a
    table entry: V(s, g) is the `expectile` of the targets of the rows leaving s, each weighted by how often
    the sampler pairs it with g (`goal_weights`): 0 where the goal row is the row itself, r + gamma V(s', g)
    otherwise (so V(s, s) is learned too, a little below 0). A state never a source (19) keeps `untrained`
    (a network's output there is whatever its neighbours make it; 0 is where a fresh one starts)."""
    rows = _rows()
    hit, miss = goal_weights(p_cur, p_traj, p_rand, copies)
    src, nxt = np.array([r[0] for r in rows]), np.array([r[1] for r in rows])
    values = np.full((NUM_STATES, NUM_STATES), float(untrained))
    np.fill_diagonal(values, 0.0)
    leaving = {s: np.flatnonzero(src == s) for s in np.unique(src)}
    for _ in range(iters):
        new = values.copy()
        for s, out in leaving.items():
            targets = np.concatenate([-1.0 + GAMMA * values[nxt[out]], np.zeros((len(out), NUM_STATES))])
            v = _expectile(targets, np.concatenate([miss[out], hit[out]]), expectile)
            new[s, np.isfinite(v)] = v[np.isfinite(v)]
        values = new
    return values


def class_errors(pairs: pd.DataFrame, value_names) -> pd.DataFrame:
    """Mean error V - V* and mean |V - V*| per value and pair class (and the mean |V_theta_v - V_theta_d| where
    both exist, in both columns)."""
    rows = []
    for name in value_names:
        err = pairs[name] - pairs.v_true
        rows += [{"value": name, "pair_class": k, "error_mean": float(err[pairs.pair_class == k].mean()),
                  "abs_error_mean": float(err[pairs.pair_class == k].abs().mean())} for k in CLASSES]
    if {"V_theta_v", "V_theta_d"} <= set(value_names):
        gap = (pairs.V_theta_v - pairs.V_theta_d).abs()
        rows += [{"value": "|V_v - V_d|", "pair_class": k, "error_mean": float(gap[pairs.pair_class == k].mean()),
                  "abs_error_mean": float(gap[pairs.pair_class == k].mean())} for k in CLASSES]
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
    from cgcivl.analysis import in_process_trainer

    data = sampling.from_ogbench(dataset(copies))
    agent, state, chunk = in_process_trainer(method, hp, data, steps, seed)
    state, _, metrics = chunk(state, jax.random.PRNGKey(seed + 1), data)
    if float(metrics["params_finite"]) != 1.0:
        raise RuntimeError(f"{method} diverged on the exact problem")
    pairs = truth()
    eye = jnp.eye(NUM_STATES)
    for name, v in agent.goal_values(state.params, eye[pairs.source.to_numpy()], eye[pairs.goal.to_numpy()]).items():
        pairs[name] = np.asarray(v)
    return pairs


# The readings measured, each CGCIVL with overrides: the 2 x 2 of the quasimetric and the penalty (at the
# paper's eta, at two weaker ones and at one strong enough to move the island), the other readings of
# Eqs. 12-13, and the readings of the scale-or-reading screen (config/scale_or_reading.yaml: r1-r5), each
# with the variant without theta_d that has its penalty and TD.
STRONG_ETA = 0.5
WEAK_ETAS = (0.001, 0.003)
NO_QD = {"quasimetric_distillation": False}
CONVEX_PHI = {"penalty_phi": "convex_distance", "penalty_phi_scale": -FLOOR}  # capped at the floor's distance
VARIANTS = {
    "td_alone": {**NO_QD, "eta": 0.0},
    "penalty_on_v": NO_QD,
    "quasimetric_no_penalty": {"eta": 0.0},
    "cgcivl": {},
    **{f"penalty_on_v_eta{eta:g}": {**NO_QD, "eta": eta} for eta in WEAK_ETAS},
    **{f"cgcivl_eta{eta:g}": {"eta": eta} for eta in WEAK_ETAS},
    "penalty_on_v_strong_eta": {**NO_QD, "eta": STRONG_ETA},
    "cgcivl_strong_eta": {"eta": STRONG_ETA},
    "constrained": {"distill_form": "constrained", "eta": STRONG_ETA},
    "split": {"split_by_trajectory": True},
    "split_strong_eta": {"split_by_trajectory": True, "eta": STRONG_ETA},
    "split_constrained": {"split_by_trajectory": True, "distill_form": "constrained", "eta": STRONG_ETA},
    "r1_expectile": {"expectile": 0.9},
    "penalty_on_v_expectile": {**NO_QD, "expectile": 0.9},
    "r2_tight": {"distill_form": "constrained", "split_by_trajectory": True, "policy_value": "theta_d"},
    "r3_convex": {"dist_value": "neg_distance", **CONVEX_PHI},
    "penalty_on_v_convex": {**NO_QD, **CONVEX_PHI},
    "r4_band": {"distill_mask_low": 0.0, "distill_mask_high": 1.0, "rho": 0.1},
    "r5_td_from_d": {"td_bootstrap": "theta_d"},
}
# Without theta_d and with the same penalty (and TD): what Prop. 4.4's lift is measured against.
SAME_PENALTY_WITHOUT_QD = {"cgcivl": "penalty_on_v", "quasimetric_no_penalty": "td_alone",
                           **{f"cgcivl_eta{eta:g}": f"penalty_on_v_eta{eta:g}" for eta in WEAK_ETAS},
                           "cgcivl_strong_eta": "penalty_on_v_strong_eta", "constrained": "penalty_on_v_strong_eta",
                           "split": "penalty_on_v", "split_strong_eta": "penalty_on_v_strong_eta",
                           "split_constrained": "penalty_on_v_strong_eta", "r1_expectile": "penalty_on_v_expectile",
                           "r2_tight": "penalty_on_v", "r3_convex": "penalty_on_v_convex", "r4_band": "penalty_on_v",
                           "r5_td_from_d": "penalty_on_v"}
# The claims' tolerances, in value units (one step costs 1; the floor is -10).
TOLERANCE = {"in_trajectory_loss": 0.5, "island_share": 0.5, "lift": 0.25, "alignment": 0.5, "below_floor": 0.5}


def measure(variants: dict = VARIANTS, steps: int = 6000, seeds=(0,)) -> pd.DataFrame:
    """Per variant, seed, value and pair class: the mean error and mean |error| on the problem after `steps`
    updates, and each value's minimum over all pairs (pair_class `min_value`, in `error_mean`)."""
    frames = []
    for seed in seeds:
        for name, overrides in variants.items():
            pairs = train_values("cgcivl", problem_hp("cgcivl", **overrides), steps, seed)
            values = [v for v in ("V_theta_v", "V_theta_d") if v in pairs]
            minima = pd.DataFrame({"value": values, "pair_class": "min_value",
                                   "error_mean": [float(pairs[v].min()) for v in values]})
            frames.append(pd.concat([class_errors(pairs, values), minima]).assign(variant=name, seed=seed))
    return pd.concat(frames, ignore_index=True)[["variant", "seed", "value", "pair_class", "error_mean",
                                                 "abs_error_mean"]]


def claims(table: pd.DataFrame) -> pd.DataFrame:
    """What Section 4 says of each part, checked on every variant with theta_d in `table` (seed means of
    `measure`) at the problem's alpha (0.5) and the variant's eta: checks of the claims at those settings, not
    of the propositions' statements that some eta exists. The claim, the numbers it compares, and whether it
    holds within TOLERANCE.
      in_trajectory (Prop. 4.2)  V_v's in-trajectory error no more than in_trajectory_loss below TD alone's;
      island (Props. 4.2, 4.3)   V_v's island error at most island_share of TD alone's;
      lift (Prop. 4.4)           V_d's mean |error| on cross pairs at least `lift` below V_v's with the same
                                 penalty and no theta_d (SAME_PENALTY_WITHOUT_QD): nearer the truth, so that
                                 over-estimating cross pairs is no lift;
      alignment (Eq. 13)         mean |V_v - V_d| at most `alignment` on every class;
      floor                      no value more than below_floor under the floor."""
    if "td_alone" not in set(table.variant):
        raise ValueError("exact claims: every claim is read against 'td_alone', which the table lacks")
    mean = table.groupby(["variant", "value", "pair_class"]).error_mean.mean()
    abs_mean = table.groupby(["variant", "value", "pair_class"]).abs_error_mean.mean()
    td = lambda k: mean["td_alone", "V_theta_v", k]  # noqa: E731
    rows = []
    for variant, baseline in SAME_PENALTY_WITHOUT_QD.items():
        if variant not in mean.index.get_level_values(0) or baseline not in mean.index.get_level_values(0):
            continue
        m = lambda value, k: mean[variant, value, k]  # noqa: E731
        checks = {
            "in_trajectory": (m("V_theta_v", "in_trajectory"), td("in_trajectory") - TOLERANCE["in_trajectory_loss"], ">="),
            "island": (m("V_theta_v", "island"), TOLERANCE["island_share"] * td("island"), "<="),
            "lift": (abs_mean[variant, "V_theta_d", "cross"], abs_mean[baseline, "V_theta_v", "cross"] - TOLERANCE["lift"],
                     "<="),
            "alignment": (max(m("|V_v - V_d|", k) for k in CLASSES), TOLERANCE["alignment"], "<="),
            "floor": (min(m(v, "min_value") for v in ("V_theta_v", "V_theta_d")), FLOOR - TOLERANCE["below_floor"], ">="),
        }
        for claim, (measured, bound, op) in checks.items():
            holds = measured >= bound if op == ">=" else measured <= bound
            rows.append({"variant": variant, "claim": claim, "measured": measured, "bound": f"{op} {bound:.3g}",
                         "holds": bool(holds)})
    return pd.DataFrame(rows)


def overrides_text(overrides: dict) -> str:
    """A variant's overrides as `key=value` (numbers in their shortest form), or 'none'."""
    return ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in overrides.items()) or "none"


def render_markdown(table: pd.DataFrame, exact_td: pd.DataFrame, steps: int) -> str:
    """The problem's tables: mean error and mean |error| per variant, value and class (seeds' mean and
    spread), the exact TD fixed point above them, then the claims."""
    from cgcivl import io

    seeds = sorted(table.seed.unique())

    def error_rows(column: str, sign: str) -> list:
        stats = table.groupby(["variant", "value", "pair_class"], sort=False)[column].agg(["mean", "std"])
        fmt = lambda m, s: f"{m:{sign}.2f}" + (f" ± {s:.2f}" if len(seeds) > 1 else "")  # noqa: E731
        exact = exact_td.set_index("pair_class")[column]
        rows = [["td_fixed_point (exact)", "V", *(f"{exact[k]:{sign}.2f}" for k in CLASSES)]]
        for (variant, value), g in stats.groupby(level=[0, 1], sort=False):
            g = g.droplevel([0, 1])
            rows.append([variant, value, *(fmt(g.loc[k, "mean"], g.loc[k, "std"]) for k in CLASSES)])
        return rows

    verdict = claims(table)
    wide = verdict.pivot(index="variant", columns="claim", values="holds").reindex(
        [v for v in SAME_PENALTY_WITHOUT_QD if v in set(verdict.variant)])
    lines = ["# CGCIVL's mechanism on the exact problem (cgcivl.analysis.exact)", "",
             f"Mean error V - V* per pair class ({steps} updates, seeds {', '.join(map(str, seeds))}: mean ± std over "
             f"seeds; for |V_v - V_d| the mean gap). The first row is expectile TD's exact fixed point under the "
             f"same goal sampling. Variants (overrides of CGCIVL's defaults): "
             + "; ".join(f"{k}: {overrides_text(v)}" for k, v in VARIANTS.items() if k in set(table.variant)) + ".", ""]
    lines += io.markdown_table(["variant", "value", *CLASSES], error_rows("error_mean", "+"))
    lines += ["", "Mean |V - V*| per pair class (the same runs; for |V_v - V_d| the mean gap again):", ""]
    lines += io.markdown_table(["variant", "value", *CLASSES], error_rows("abs_error_mean", ""))
    lines += ["", "Section 4's claims checked at the problem's alpha (0.5) and each variant's eta (0.001, 0.003, the "
              "paper's 0.01, 0.5): checks at these settings, not of the propositions' statements that some eta "
              "exists (cgcivl.analysis.exact.claims; the lift on mean |error| of cross pairs; tolerances "
              + ", ".join(f"{k} {v:g}" for k, v in TOLERANCE.items()) + "): yes where the claim holds.", ""]
    lines += io.markdown_table(["variant", *wide.columns], [[v, *("yes" if x else "no" for x in r)] for v, r in wide.iterrows()])
    lines += ["", "Measured against the bounds:", ""]
    lines += io.markdown_table(["variant", "claim", "measured", "bound", "holds"],
                               [[r.variant, r.claim, f"{r.measured:.3g}", r.bound, "yes" if r.holds else "no"]
                                for r in verdict.itertuples()])
    return "\n".join(lines) + "\n"


def exact_td_errors() -> pd.DataFrame:
    """`class_errors` of expectile TD's exact fixed point under CGCIVL's goal sampling on the problem."""
    hp = problem_hp("cgcivl")
    if not hp["value_geom_sample"]:
        raise ValueError("exact TD fixed point: goal_weights draws geometric future offsets (value_geom_sample: true)")
    exact = td_fixed_point(hp["value_p_curgoal"], hp["value_p_trajgoal"], hp["value_p_randomgoal"], hp["expectile"])
    pairs = truth()
    pairs["V"] = exact[pairs.source, pairs.goal]
    return class_errors(pairs, ["V"])


def write_table(out_csv, steps: int = 6000, seeds=(0, 1, 2), variants: dict = VARIANTS) -> pd.DataFrame:
    """Measure every variant and write the tidy table (CSV)."""
    from cgcivl import io

    table = measure(variants, steps, seeds)
    with io.atomic_path(out_csv) as tmp:
        table.to_csv(tmp, index=False)
    return table


def write_report(table_csv, out_md, steps: int) -> str:
    """The rendering of `write_table`'s CSV (trained for `steps` updates), with expectile TD's exact fixed point
    and the claims."""
    from cgcivl import io

    text = render_markdown(pd.read_csv(table_csv), exact_td_errors(), steps)
    with io.atomic_path(out_md) as tmp:
        Path(tmp).write_text(text)
    return text


def check_variants(names) -> None:
    """ValueError unless every name is one of VARIANTS and, where any is named, td_alone (every claim's
    reference) is among them."""
    if unknown := [n for n in names if n not in VARIANTS]:
        raise ValueError(f"{unknown} unknown; allowed {list(VARIANTS)}")
    if names and "td_alone" not in names:
        raise ValueError(f"{list(names)} lack 'td_alone', which every claim is read against")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=cli_description(__doc__))
    parser.add_argument("--steps", type=int, default=6000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), help=f"of {list(VARIANTS)}")
    parser.add_argument("--out", required=True, help="the tidy table (.csv)")
    parser.add_argument("--report", help="also render it with the claims here (.md)")
    args = parser.parse_args(argv)
    try:
        check_variants(args.variants)
    except ValueError as err:
        print(f"error: variants {err}", file=sys.stderr)
        return 2
    write_table(args.out, args.steps, args.seeds, {k: VARIANTS[k] for k in args.variants})
    if args.report:
        print(write_report(args.out, args.report, args.steps))
    return 0


if __name__ == "__main__":
    sys.exit(main())
