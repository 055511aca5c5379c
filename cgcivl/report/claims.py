"""The paper's claim "CGCIVL beats each baseline" as statistics rather than a reading of means: for each
Table 1 row, each group of rows (environment and dataset type, where it has several), and all rows run,
the probability of improvement P(CGCIVL > baseline) of Agarwal et al. (2021) with its 95% stratified-
bootstrap interval (cgcivl.report.stats), over the datasets both methods ran.

A verdict reads the interval only: "CGCIVL better" when it lies above 0.5, "baseline better" when below,
"no clear difference" when it contains 0.5.
"""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from cgcivl import io
from cgcivl.report.stats import probability_of_improvement
from cgcivl.report.table1 import METHOD_LABELS, METHODS, paper_table, split_name

CLAIMANT = "cgcivl"
SCOPE_ORDER = {"dataset": 0, "group": 1, "all": 2}
COLUMNS = ["scope_kind", "scope", "n_datasets", "baseline", "cgcivl_runs", "baseline_runs", "probability",
           "ci_low", "ci_high", "verdict"]


def verdict(low: float, high: float) -> str:
    if low > 0.5:
        return "CGCIVL better"
    if high < 0.5:
        return "baseline better"
    return "no clear difference"


def _scopes(datasets: list[str]) -> list[tuple[str, str, list[str]]]:
    """(kind, name, datasets): every dataset, every (environment, type) group of several, then all."""
    scopes = [("dataset", d, [d]) for d in datasets]
    groups: dict[str, list[str]] = {}
    for d in datasets:
        groups.setdefault(" ".join(split_name(d)), []).append(d)
    scopes += [("group", name, members) for name, members in groups.items() if len(members) > 1]
    if len(datasets) > 1:
        scopes.append(("all", "all rows", datasets))
    return scopes


def claims_frame(runs: pd.DataFrame, reps: int = 2000) -> pd.DataFrame:
    """One row per (scope, baseline) where CGCIVL and the baseline both ran the scope's datasets."""
    paper_order = list(dict.fromkeys(paper_table()["dataset"]))
    rows = []
    for baseline in [m for m in METHODS if m != CLAIMANT]:
        pair = runs[runs["method"].isin([CLAIMANT, baseline])]
        scores = {key: cell["success"].to_numpy() for key, cell in pair.groupby(["method", "dataset"])}
        both = pair.groupby("dataset")["method"].nunique()
        datasets = sorted(both.index[both == 2], key=lambda d: (paper_order + [d]).index(d))
        for kind, name, members in _scopes(datasets):
            strata = {m: [scores[m, d] for d in members] for m in (CLAIMANT, baseline)}
            point, low, high = probability_of_improvement(strata[CLAIMANT], strata[baseline], reps=reps)
            rows.append({"scope_kind": kind, "scope": name, "n_datasets": len(members), "baseline": baseline,
                         "cgcivl_runs": sum(map(len, strata[CLAIMANT])),
                         "baseline_runs": sum(map(len, strata[baseline])), "probability": point,
                         "ci_low": low, "ci_high": high, "verdict": verdict(low, high)})
    return pd.DataFrame(rows, columns=COLUMNS)


def to_markdown(frame: pd.DataFrame, title: str) -> str:
    lines = [f"# {title}", "",
             "P(CGCIVL > baseline): the probability that a CGCIVL run beats a baseline run on the same dataset "
             "(ties count one half), averaged over the scope's datasets, with a 95% stratified-bootstrap "
             "interval (2000 resamples of each method's seeds within each dataset; Agarwal et al., 2021). "
             "Above 0.5 with the whole interval above 0.5: CGCIVL better (↑); whole interval below: the baseline "
             "better (↓); otherwise no clear difference. Only datasets both methods ran count. With few "
             "seeds the interval understates the uncertainty: where every pair of runs agrees, every resample "
             "does too, and the interval is a point.", ""]
    if frame.empty:
        return "\n".join(lines + ["No dataset was run by CGCIVL and a baseline both."]) + "\n"
    baselines = list(dict.fromkeys(frame["baseline"]))
    frame = frame.sort_values("scope_kind", key=lambda k: k.map(SCOPE_ORDER), kind="stable")
    mark = {"CGCIVL better": " ↑", "baseline better": " ↓", "no clear difference": ""}
    body = []
    for (kind, scope), cells in frame.groupby(["scope_kind", "scope"], sort=False):
        by = cells.set_index("baseline")
        body.append([scope if kind == "dataset" else f"**{scope}** ({by.n_datasets.max()} datasets)"] + [
            f"{by.probability[b]:.2f} [{by.ci_low[b]:.2f}, {by.ci_high[b]:.2f}]{mark[by.verdict[b]]}" if b in by.index
            else "not run" for b in baselines])
    lines += io.markdown_table(["Scope"] + [f"vs {METHOD_LABELS[b]}" for b in baselines], body)
    runs = frame[frame.scope_kind == "dataset"]
    lines += ["", f"Runs per dataset: CGCIVL {io.span(runs.cgcivl_runs)}, baselines {io.span(runs.baseline_runs)}."]
    return "\n".join(lines) + "\n"


def write_claims(runs: pd.DataFrame, out_prefix, title: str) -> pd.DataFrame:
    """`<out_prefix>.csv` and `.md` from `default_runs`, each written atomically."""
    frame = claims_frame(runs)
    out_prefix = Path(out_prefix)
    with io.atomic_path(out_prefix.with_suffix(".csv")) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.4f")
    with io.atomic_path(out_prefix.with_suffix(".md")) as tmp:
        tmp.write_text(to_markdown(frame, title))
    return frame
