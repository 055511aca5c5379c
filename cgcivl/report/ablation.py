"""What each part of a method contributes, read from its ablation runs: per dataset and variant, the Section 3
value analysis of the policy's value (errors per pair class, advantage signs) and, beside it, the success the
runs reached. Means and spreads over the seeds; the success column is reported, never used to choose.

    ablation.csv  one row per run: its scores (`run_scores`) and final success
    ablation.md   per dataset, one row per method and variant: mean ± std over its seeds
"""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from cgcivl import io
from cgcivl.results import RUN_KEYS, load_finals

POLICY_VALUES = ("V_theta_v", "V", "minus_d")  # the value the policy reads, where the run does not say (CGCIVL's
# theta_v at policy_value: theta_v; HIQL's, GCIVL's, GCIQL's V; QRL's -d)


BASELINE_NAMES = {"gcbc": "GCBC", "gcivl": "GCIVL", "gciql": "GCIQL", "qrl": "QRL", "crl": "CRL", "hiql": "HIQL"}


def policy_value(method: str, hp: dict) -> str:
    """The name (in a Section 3 summary) of the value `method`'s policy reads with hyperparameters `hp`."""
    if method == "cgcivl":
        return "V_theta_d" if hp["policy_value"] == "theta_d" else "V_theta_v"
    return "minus_d" if method == "qrl" else "V"
# The advantage-sign columns shown: (step, goal class, band)
SIGNS = {"signs subgoal, cross far": ("subgoal", "connected", "far"), "signs subgoal, all": ("subgoal", "all", "all"),
         "signs transition, cross far": ("transition", "connected", "far"),
         "signs transition, all": ("transition", "all", "all")}
ERRORS = {"|error| in-traj": ("in_trajectory", "abs_error_mean"), "|error| cross": ("connected", "abs_error_mean"),
          "error cross": ("connected", "error_mean"), "below floor, cross": ("connected", "below_floor_fraction")}
COLUMNS = [*ERRORS, *SIGNS, "success"]


def run_scores(summary: pd.DataFrame, value: str | None = None) -> dict:
    """One run's numbers for the policy's value (`value`, else the first of POLICY_VALUES it has), from its
    Section 3 summary (cgcivl.analysis.pairs.analyse)."""
    value = value or next((v for v in POLICY_VALUES if v in set(summary.value)), None)
    if value is None or value not in set(summary.value):
        raise ValueError(f"ablation: run {summary.run.iloc[0]} has none of the policy values {list(POLICY_VALUES)}; "
                         f"it has {sorted(set(summary.value))}")
    rows = summary[summary.value == value]
    classes = rows[rows.step.isna()].set_index("pair_class") if "step" in rows else rows.set_index("pair_class")
    out = {name: float(classes.loc[k, col]) for name, (k, col) in ERRORS.items()}
    signs = rows[rows.pair_class == "advantage_sign"].set_index(["step", "goal_class", "band"]).sign_accuracy
    out.update({name: float(signs.get(key, float("nan"))) for name, key in SIGNS.items()})
    return {"value": value, **out}


def ablation_rows(analysis_paths, run_paths, final_evals: int, policy_values: dict | None = None) -> pd.DataFrame:
    """One row per run: method, dataset, variant, seed, its `run_scores` and its final success in percent
    (`cgcivl.results.load_finals` of its eval.parquet or committed rows, the config's `final_evals`).
    `policy_values`: {"<method>/<variant>": the value its policy reads}, where known (`policy_value`)."""
    scores = []
    for path in analysis_paths:
        summary = pd.read_csv(path)
        method, dataset, variant, seed = summary.run.iloc[0].split("/")
        value = (policy_values or {}).get(f"{method}/{variant}")
        scores.append({"method": method, "dataset": dataset, "variant": variant, "seed": int(seed),
                       **run_scores(summary, value)})
    order = pd.DataFrame(scores)
    return order.merge(load_finals(run_paths, final_evals), on=RUN_KEYS, how="left", validate="one_to_one")


def render_markdown(runs: pd.DataFrame, title: str, about: str, descriptions: dict[str, str]) -> str:
    stats = runs.groupby(["dataset", "method", "variant"], sort=False)[COLUMNS].agg(["mean", "std"])
    seeds = runs.groupby(["dataset", "method", "variant"], sort=False).seed.nunique()
    fmt = lambda m, s, col: (f"{m:.3f}" if "signs" in col or "floor" in col else f"{m:.1f}") + (  # noqa: E731
        "" if pd.isna(s) else (f" ± {s:.3f}" if "signs" in col or "floor" in col else f" ± {s:.1f}"))
    lines = [f"# {title}", "", about, "",
             "Section 3 on each run's last parameters, for the value the policy reads (CGCIVL: V_theta_v, or "
             "V_theta_d where its policy reads it; HIQL: V; QRL: -d, in undiscounted steps): "
             "mean |error| on in-trajectory and cross-trajectory connected pairs, the mean error and the share more "
             "than the analysis's margin below the floor on the latter; the share of advantages with the true sign "
             "(subgoal s_t -> s_t+k and transition s -> s', cross-trajectory goals beyond the median distance, and "
             "all goals). Success: each run's Table 1 number (%), beside the values, choosing nothing. Mean ± std "
             "over seeds.", ""]
    for dataset, block in stats.groupby(level=0, sort=False):
        lines += [f"## {dataset}", ""]
        body = []
        for (_, method, variant), r in block.iterrows():
            what = (f"OGBench's {BASELINE_NAMES.get(method, method)}" if method != "cgcivl" and variant == "default"
                    else descriptions.get(variant, ""))
            body.append([method, variant, what, str(seeds[(dataset, method, variant)]),
                         *(fmt(r[(c, "mean")], r[(c, "std")], c) for c in COLUMNS)])
        lines += io.markdown_table(["method", "variant", "what", "seeds", *COLUMNS], body) + [""]
    return "\n".join(lines)


def write_ablation(analysis_paths, run_paths, final_evals: int, out_prefix, title: str, about: str,
                   descriptions: dict[str, str], policy_values: dict | None = None) -> pd.DataFrame:
    """`<out_prefix>.csv` (per run) and `.md` (per variant), each written atomically. `analysis_paths` and
    `run_paths` name the same runs."""
    if not analysis_paths:
        raise ValueError("ablation report: no runs to report")
    runs = ablation_rows(analysis_paths, run_paths, final_evals, policy_values)
    out_prefix = Path(out_prefix)
    with io.atomic_path(out_prefix.with_suffix(".csv")) as tmp:
        runs.to_csv(tmp, index=False, float_format="%.5g")
    with io.atomic_path(out_prefix.with_suffix(".md")) as tmp:
        Path(tmp).write_text(render_markdown(runs, title, about, descriptions))
    return runs
