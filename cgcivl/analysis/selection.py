"""Choosing open settings by value accuracy alone (the criterion is declared in REPRODUCTION.md before
the grid runs, and its numbers live in the config's `selection` block).

Every candidate (a variant) is trained on each selection dataset with task evaluation off and scored by
the Section 3 analysis (`cgcivl.analysis.pairs`) on the same pairs:
  - accuracy: mean |V - V*| over in-trajectory pairs and over cross-trajectory connected pairs, their mean,
    for the policy's value V_theta_v (V_theta_d reported beside it);
  - gates, on every dataset: at most `max_below_floor` of all pairs more than `floor_margin` (the
    analysis's, config `analysis`) below the
    discount floor -1 / (1 - gamma), for V_theta_v and V_theta_d; and where there are at least
    `min_unconnected` unconnected pairs, their mean error not above 0 (no over-estimation on average).
The chosen candidate passes every gate and has the lowest accuracy score averaged over the datasets.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from cgcivl import io
from cgcivl.analysis.pairs import CLASSES

POLICY_VALUE = "V_theta_v"


def run_scores(summary: pd.DataFrame) -> dict:
    """One run's numbers from its Section 3 summary (rows per value and pair class)."""
    out = {}
    for value, g in summary[summary.pair_class.isin(CLASSES)].groupby("value"):
        by = g.set_index("pair_class")
        tag = "v" if value == POLICY_VALUE else "d"
        out[f"abs_err_in_{tag}"] = by.loc["in_trajectory", "abs_error_mean"]
        out[f"abs_err_con_{tag}"] = by.loc["connected", "abs_error_mean"]
        out[f"err_con_{tag}"] = by.loc["connected", "error_mean"]
        out[f"below_floor_{tag}"] = float((by.below_floor_fraction.fillna(0) * by.pairs).sum() / by.pairs.sum())
        out[f"err_unc_{tag}"] = by.loc["unconnected", "error_mean"]
        out["unconnected_pairs"] = int(by.loc["unconnected", "pairs"])
    return out


def selection_table(rows: list[dict], criterion: dict) -> tuple[pd.DataFrame, pd.DataFrame, str | None]:
    """(per variant x dataset table, per variant verdict, chosen variant or None). `rows`: one dict per
    run with variant, dataset and `run_scores` (plus any diagnostics to show)."""
    runs = pd.DataFrame(rows)
    runs["score"] = (runs.abs_err_in_v + runs.abs_err_con_v) / 2
    checks = {"floor_v": runs.below_floor_v <= criterion["max_below_floor"]}
    if "below_floor_d" in runs:
        checks["floor_d"] = runs.below_floor_d.fillna(0) <= criterion["max_below_floor"]
    few = runs.unconnected_pairs < criterion["min_unconnected"]
    checks["unconnected"] = few | (runs.err_unc_v <= 0)
    for name, ok in checks.items():
        runs[f"pass_{name}"] = ok
    runs["passes"] = np.logical_and.reduce([runs[f"pass_{n}"] for n in checks])
    verdict = runs.groupby("variant").agg(datasets=("dataset", "nunique"), score=("score", "mean"),
                                          passes=("passes", "all")).reset_index()
    complete = verdict.datasets == runs.dataset.nunique()
    eligible = verdict[verdict.passes & complete]
    chosen = None if eligible.empty else str(eligible.sort_values(["score", "variant"]).variant.iloc[0])
    verdict["chosen"] = verdict.variant == chosen
    return runs, verdict.sort_values("score"), chosen


def render_markdown(runs: pd.DataFrame, verdict: pd.DataFrame, chosen: str | None, criterion: dict,
                    floor_margin: float, descriptions: dict[str, str], title: str) -> str:
    fmt = lambda x: "" if pd.isna(x) else (f"{x:.3f}" if abs(x) < 1 else f"{x:.1f}")  # noqa: E731
    lines = [f"# {title}", "",
             "Chosen by value accuracy alone (no task was evaluated): the Section 3 analysis of each run, "
             f"criterion as declared (max share more than {floor_margin:g} below the floor: "
             f"{criterion['max_below_floor']:g}; unconnected pairs not over-estimated where there are at least "
             f"{criterion['min_unconnected']}; score = mean over datasets of the mean |error| of V_theta_v on "
             "in-trajectory and connected pairs).", "",
             f"**Chosen: {chosen or 'none (no candidate passes every gate)'}**", ""]
    lines += io.markdown_table(["variant", "what", "score", "passes"], [
        [f"**{r.variant}**" if r.chosen else r.variant, descriptions.get(r.variant, ""), fmt(r.score),
         "yes" if r.passes else "no"] for r in verdict.itertuples()])
    cols = [c for c in ["abs_err_in_v", "abs_err_con_v", "err_con_v", "below_floor_v", "abs_err_in_d", "abs_err_con_d",
                        "below_floor_d", "unconnected_pairs", "err_unc_v", "gap_td", "gap_distill", "gap_random",
                        "vv_below_floor_random", "vd_below_floor_random"] if c in runs]
    lines += ["", "Per run (V_theta_v: _v, V_theta_d: _d; gap = V_v - V_d and below-floor shares from the last "
              "training chunk's diagnostics):", ""]
    lines += io.markdown_table(["variant", "dataset", *cols], [
        [r.variant, r.dataset, *(fmt(getattr(r, c)) for c in cols)]
        for r in runs.sort_values(["variant", "dataset"]).itertuples()])
    return "\n".join(lines) + "\n"


def variant_description(variant: str, named_variants: dict) -> str:
    """A variant's parts described: a named part by its description (else its overrides), a built-in
    part by its name."""
    parts = []
    for token in variant.split("_"):
        spec = named_variants.get(token)
        if spec is None:
            parts.append(token)
        else:
            parts.append(spec.get("description") or ", ".join(f"{k}={v}" for k, v in spec["overrides"].items()))
    return "; ".join(parts)
