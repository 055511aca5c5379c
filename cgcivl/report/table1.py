"""Table 1 from Parquet, in the paper's layout: per environment and dataset type, the dataset rows and
their average, the seven methods as columns. A cell is mean +- std over seeds of each run's final success,
beside the paper's value and the difference; cells the config did not run are marked "not run", never
filled. Bold marks a cell within 95% of its row's best (the paper's rule), among the cells run here.
A second table gives each method's interquartile mean over all its runs with a 95% stratified-bootstrap
interval (strata: datasets).

The std is NumPy's population std (ddof=0) over seeds, 0 for a single seed. A group average exists for a
method only when every dataset of the group ran for it.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from cgcivl import io
from cgcivl.config import CONFIG_DIR
from cgcivl.report.stats import iqm, stratified_bootstrap_ci
from cgcivl.results import load_finals

METHODS = ["gcbc", "gcivl", "gciql", "qrl", "crl", "hiql", "cgcivl"]
METHOD_LABELS = {"gcbc": "GCBC", "gcivl": "GCIVL", "gciql": "GCIQL", "qrl": "QRL", "crl": "CRL",
                 "hiql": "HIQL", "cgcivl": "CGCIVL"}
COLUMNS = ["row", "env", "dataset_type", "dataset", "method", "n_seeds", "success_mean", "success_std",
           "paper_mean", "paper_std", "diff", "bold", "status"]
BOLD_FRACTION = 0.95  # the paper's rule: within 95% of the row's best


def paper_table() -> pd.DataFrame:
    """The paper's Table 1 (the labelled reference column), in the paper's row order."""
    return pd.read_csv(CONFIG_DIR / "reference" / "paper_table1.csv")


def split_name(dataset: str) -> tuple[str, str]:
    """'pointmaze-large-stitch-v0' -> ('pointmaze', 'stitch'); 'cube-double-play-v0' -> ('cube', 'play')."""
    parts = dataset.split("-")
    return parts[0], parts[-2]


def default_runs(run_paths, final_evals: int) -> pd.DataFrame:
    """One row per default-variant run (`run_paths`: eval.parquet files or committed run rows): method,
    dataset, variant, seed, success (percent)."""
    runs = load_finals(run_paths, final_evals)
    return runs[runs["variant"] == "default"].reset_index(drop=True)


def bold_cells(frame: pd.DataFrame) -> pd.Series:
    """True where a run cell is within BOLD_FRACTION of the best run cell of its row (best > 0)."""
    best = frame.groupby("dataset")["success_mean"].transform("max")
    return (frame["status"] == "run") & (best > 0) & (frame["success_mean"] >= BOLD_FRACTION * best)


def dataset_rows(runs: pd.DataFrame) -> pd.DataFrame:
    stats = runs.groupby(["dataset", "method"])["success"].agg(
        n_seeds="count", success_mean="mean", success_std=lambda x: float(np.std(x, ddof=0)))
    paper = paper_table().rename(columns={"success_mean": "paper_mean", "success_std": "paper_std"})
    frame = paper.join(stats, on=["dataset", "method"])
    frame["n_seeds"] = frame["n_seeds"].fillna(0).astype(int)
    frame["diff"] = frame["success_mean"] - frame["paper_mean"]
    frame["status"] = np.where(frame["n_seeds"] > 0, "run", "not run")
    frame["row"] = "dataset"
    frame[["env", "dataset_type"]] = [split_name(d) for d in frame["dataset"]]
    frame["bold"] = bold_cells(frame)
    return frame


def average_rows(frame: pd.DataFrame) -> pd.DataFrame:
    """The paper's "average performance" row of each (environment, type) group with several datasets."""
    rows = []
    for (env, kind), group in frame.groupby(["env", "dataset_type"], sort=False):
        if group["dataset"].nunique() < 2:
            continue
        for method, cells in group.groupby("method", sort=False):
            complete = (cells["status"] == "run").all()
            rows.append({"row": "average", "env": env, "dataset_type": kind, "dataset": "average",
                         "method": method, "n_seeds": int(cells["n_seeds"].min()),
                         "success_mean": cells["success_mean"].mean() if complete else np.nan,
                         "success_std": np.nan, "paper_mean": cells["paper_mean"].mean(), "paper_std": np.nan,
                         "bold": False, "status": "run" if complete else "not run"})
    avg = pd.DataFrame(rows)
    avg["diff"] = avg["success_mean"] - avg["paper_mean"]
    return avg


def table1_frame(runs: pd.DataFrame) -> pd.DataFrame:
    """Tidy Table 1 of `default_runs`: dataset rows and group averages, in the paper's order (success in
    percent)."""
    frame = dataset_rows(runs)
    frame = pd.concat([frame, average_rows(frame)], ignore_index=True)
    group_order = {g: i for i, g in enumerate(dict.fromkeys(zip(frame["env"], frame["dataset_type"])))}
    dataset_order = {d: i for i, d in enumerate(dict.fromkeys(paper_table()["dataset"]))}
    frame["_group"] = [group_order[g] for g in zip(frame["env"], frame["dataset_type"])]
    frame["_row"] = frame["dataset"].map(dataset_order).fillna(len(dataset_order))  # averages last
    frame["_method"] = frame["method"].map({m: i for i, m in enumerate(METHODS)})
    frame = frame.sort_values(["_group", "_row", "_method"])
    return frame[COLUMNS].reset_index(drop=True)


ORDERED_METHODS = ["cgcivl", "gcivl", "hiql", "qrl"]  # the comparison the paper's claim rests on


def _beats(a: float, b: float, spread: float) -> str:
    """'yes' where a exceeds b by more than `spread`, 'no' where b exceeds a so, else 'tie'."""
    return "yes" if a - b > spread else "no" if b - a > spread else "tie"


def _relations(means: pd.Series, stds: pd.Series) -> dict[tuple[str, str], str]:
    """`_beats` of every ordered pair of methods, each pair's spread the larger of its two seed stds."""
    return {(a, b): _beats(means[a], means[b], max(stds[a], stds[b])) for a in means.index for b in means.index
            if a != b}


def _order(means: pd.Series, relations: dict[tuple[str, str], str]) -> str:
    """'CGCIVL > QRL ≈ HIQL > GCIVL': methods by mean; two neighbours are '≈' where `relations` (`_relations`)
    ties them, '>' otherwise."""
    ranked = means.sort_values(ascending=False, kind="stable").index
    text = METHOD_LABELS[ranked[0]]
    for prev, method in zip(ranked, ranked[1:]):
        text += (" ≈ " if relations[prev, method] == "tie" else " > ") + METHOD_LABELS[method]
    return text


def orderings(frame: pd.DataFrame, methods=ORDERED_METHODS) -> pd.DataFrame:
    """Per dataset row where all `methods` ran: the paper's order and ours (tie-aware, `_order`), whether
    they agree (every pair of methods in the same relation: better, worse or tied), and for each other
    method whether CGCIVL beats it in both (the paper's claim, pair by pair: yes, no, or tie when the gap
    is inside the two cells' seed spread)."""
    rows = []
    for dataset, cells in frame[frame["row"] == "dataset"].groupby("dataset", sort=False):
        cells = cells.set_index("method").reindex(methods)
        if not (cells["status"] == "run").all():
            continue
        paper, ours = (_relations(cells[mean], cells[std]) for mean, std in
                       (("paper_mean", "paper_std"), ("success_mean", "success_std")))
        row = {"dataset": dataset, "paper_order": _order(cells["paper_mean"], paper),
               "our_order": _order(cells["success_mean"], ours), "same_order": paper == ours}
        for other in methods[1:]:
            row[f"cgcivl_beats_{other}"] = f"paper {paper['cgcivl', other]} / ours {ours['cgcivl', other]}"
        rows.append(row)
    return pd.DataFrame(rows)


def iqm_frame(runs: pd.DataFrame, reps: int = 2000) -> pd.DataFrame:
    """Per method: IQM of all its `default_runs` (percent) and a 95% stratified-bootstrap interval."""
    rows = []
    for method in METHODS:
        mine = runs[runs["method"] == method]
        if mine.empty:
            rows.append({"method": method, "n_runs": 0, "n_datasets": 0, "iqm": np.nan, "ci_low": np.nan,
                         "ci_high": np.nan, "mean": np.nan})
            continue
        strata = [g["success"].to_numpy() for _, g in mine.groupby("dataset")]
        lo, hi = stratified_bootstrap_ci(strata, reps=reps)
        rows.append({"method": method, "n_runs": len(mine), "n_datasets": len(strata),
                     "iqm": iqm(mine["success"]), "ci_low": lo, "ci_high": hi, "mean": mine["success"].mean()})
    return pd.DataFrame(rows)


# ------------------------------------------------------------------------------------------- rendering
def _bold_md(text: str, bold: bool) -> str:
    return f"**{text}**" if bold else text


def _ours(row, pm: str) -> str:
    """Mean ± std over seeds; a cell of one seed has no spread and says so."""
    if row.n_seeds == 1:
        return f"{row.success_mean:.1f}, 1 seed"
    return f"{row.success_mean:.1f}{pm}{row.success_std:.1f}"


def _cell_md(row) -> str:
    if row.row == "average":
        if row.status != "run":
            return f"not run (paper: {row.paper_mean:.2f})"  # the number is the paper's alone
        return f"{row.success_mean:.1f} ({row.paper_mean:.2f})"
    paper = f"{row.paper_mean:.0f} ± {row.paper_std:.0f}"
    if row.status != "run":
        return f"not run (paper: {paper})"
    ours = _bold_md(_ours(row, " ± "), row.bold)
    return f"{ours} ({paper}, {row.diff:+.1f})"


def _label(row) -> str:
    return "average performance" if row.row == "average" else row.dataset


PAPER_SCALE = ("1M gradient steps (2M or 3M on three giant or humanoid datasets), batch 1024, 512x512x512 value "
               "MLPs, 8 seeds, OGBench's 50 episodes per task")
TABLE_NOTE = ("Success rate (%) over OGBench's five evaluation tasks: ours as mean ± std over seeds (a cell "
              "of one seed says so), then (paper mean ± std, ours − paper), the paper at its own scale: "
              f"{PAPER_SCALE}. Where this scale is smaller, the difference measures the scale as much as the "
              "replication. **Bold**: within 95% of the row's best among the cells run here. Average rows: "
              "mean over the group's datasets (the paper's average in parentheses), only where every dataset "
              "of the group ran. Rows this config did not run are left out (table1.csv keeps them, with the "
              "paper's values).")
IQM_NOTE = ("Interquartile mean of the runs' final success (%) per method, over every dataset it ran here, "
            "with a 95% stratified-bootstrap interval (2000 resamples of seeds within datasets).")
ORDERINGS_NOTE = ("CGCIVL, GCIVL, HIQL and QRL by mean success per dataset, in the paper and here, and whether "
                  "CGCIVL beats each of the others. Two methods tie (≈, 'tie') where the gap between their "
                  "means is no larger than the larger of their seed stds; table1_claims.md gives each pair's "
                  "probability of improvement with its interval.")


def table_lines(frame: pd.DataFrame) -> list[str]:
    """Table 1 as Markdown rows (the paper beside each cell) of the rows where any method ran, then the
    count of runs and of the rows left out."""
    body, left_out = [], []
    for _, rows in frame.groupby(["env", "dataset_type", "dataset"], sort=False):
        first = next(rows.itertuples())
        if not (rows["status"] == "run").any():
            left_out += [] if first.row == "average" else [first.dataset]
            continue
        cells = {r.method: _cell_md(r) for r in rows.itertuples()}
        body.append([first.env, first.dataset_type, _label(first)] + [cells[m] for m in METHODS])
    lines = io.markdown_table(["Environment", "Type", "Dataset"] + [METHOD_LABELS[m] for m in METHODS], body)
    seeds = frame.loc[(frame.status == "run") & (frame.row == "dataset"), "n_seeds"]
    lines += ["", f"Runs: {int(seeds.sum())} over {len(seeds)} cells."]
    if left_out:
        lines[-1] += f" Not run here: {io.counted(len(left_out), 'dataset')} of the paper's ({', '.join(left_out)})."
    return lines


def iqm_lines(iqm_table: pd.DataFrame) -> list[str]:
    return io.markdown_table(["Method", "Runs", "Datasets", "IQM", "95% interval", "Mean"], [
        [METHOD_LABELS[r.method], 0, 0, "not run", "", ""] if r.n_runs == 0 else
        [METHOD_LABELS[r.method], r.n_runs, r.n_datasets, f"{r.iqm:.1f}", f"[{r.ci_low:.1f}, {r.ci_high:.1f}]",
         f"{r.mean:.1f}"] for r in iqm_table.itertuples()])


def orderings_lines(frame: pd.DataFrame) -> list[str]:
    """The orderings table; no lines where no dataset ran all of ORDERED_METHODS."""
    order = orderings(frame)
    if not len(order):
        return []
    return io.markdown_table(
        ["Dataset", "Paper", "Ours", "Same order", "CGCIVL > GCIVL", "CGCIVL > HIQL", "CGCIVL > QRL"],
        [[r.dataset, r.paper_order, r.our_order, "yes" if r.same_order else "no", r.cgcivl_beats_gcivl,
          r.cgcivl_beats_hiql, r.cgcivl_beats_qrl] for r in order.itertuples()])


def to_markdown(frame: pd.DataFrame, iqm_table: pd.DataFrame, title: str, about: str = "") -> str:
    lines = [f"# {title}", "", *([f"{about}.", ""] if about else []), TABLE_NOTE, "", *table_lines(frame), "",
             "## Aggregate over all runs", "", IQM_NOTE, "", *iqm_lines(iqm_table)]
    order = orderings_lines(frame)
    if order:
        lines += ["", "## Orderings", "", ORDERINGS_NOTE, "", *order]
    return "\n".join(lines) + "\n"


def _cell_tex(row) -> str:
    if row.row == "average":
        ours = "--" if row.status != "run" else f"{row.success_mean:.1f}"
        return f"{ours} ({row.paper_mean:.1f})"
    if row.status != "run":
        return f"-- ({row.paper_mean:.0f})"
    ours = _ours(row, "$\\pm$")
    if row.bold:
        ours = "\\textbf{" + ours + "}"
    return f"{ours} ({row.paper_mean:.0f})"


def to_latex(frame: pd.DataFrame) -> str:
    """A booktabs tabular (\\usepackage{booktabs}): a rule between environment groups."""
    cols = "lll" + "c" * len(METHODS)
    lines = [f"\\begin{{tabular}}{{{cols}}}", "\\toprule",
             " & ".join(["Environment", "Type", "Dataset"] + [METHOD_LABELS[m] for m in METHODS]) + " \\\\",
             "\\midrule"]
    previous_group = None
    for (env, kind, _), rows in frame.groupby(["env", "dataset_type", "dataset"], sort=False):
        if previous_group is not None and (env, kind) != previous_group:
            lines.append("\\midrule")
        previous_group = (env, kind)
        cells = {r.method: _cell_tex(r) for r in rows.itertuples()}
        first = next(rows.itertuples())
        label = "\\textit{average}" if first.row == "average" else first.dataset
        lines.append(" & ".join([env, kind, label] + [cells[m] for m in METHODS]) + " \\\\")
    lines += ["\\bottomrule", "\\end{tabular}"]
    return "\n".join(lines) + "\n"


def write_table1(runs: pd.DataFrame, out_prefix, title: str, about: str = "") -> pd.DataFrame:
    """table1.{csv,md,tex} and table1_iqm.csv beside them from `default_runs`, each written atomically;
    `about` (`config.describe`) states the scale under the Markdown's title."""
    frame = table1_frame(runs)
    iqm_table = iqm_frame(runs)
    out_prefix = Path(out_prefix)
    with io.atomic_path(out_prefix.with_suffix(".csv")) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.4f")
    with io.atomic_path(out_prefix.parent / f"{out_prefix.name}_iqm.csv") as tmp:
        iqm_table.to_csv(tmp, index=False, float_format="%.4f")
    with io.atomic_path(out_prefix.with_suffix(".md")) as tmp:
        tmp.write_text(to_markdown(frame, iqm_table, title, about))
    with io.atomic_path(out_prefix.with_suffix(".tex")) as tmp:
        tmp.write_text(to_latex(frame))
    return frame
