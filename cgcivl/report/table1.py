"""Table 1 from Parquet: per dataset x method, mean and std over seeds of each run's final success, beside
the paper's value and the difference. Cells the config did not run are marked "not run", never filled.

The std is NumPy's population std (ddof=0) over seeds, 0 for a single seed.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from cgcivl import io
from cgcivl.config import CONFIG_DIR
from cgcivl.results import final_successes, load_evals

METHODS = ["gcbc", "gcivl", "gciql", "qrl", "crl", "hiql", "cgcivl"]
METHOD_LABELS = {"gcbc": "GCBC", "gcivl": "GCIVL", "gciql": "GCIQL", "qrl": "QRL", "crl": "CRL",
                 "hiql": "HIQL", "cgcivl": "CGCIVL"}
COLUMNS = ["env", "dataset_type", "dataset", "method", "n_seeds", "success_mean", "success_std",
           "paper_mean", "paper_std", "diff", "status"]


def paper_table() -> pd.DataFrame:
    """The paper's Table 1 (the labelled reference column), in the paper's row order."""
    return pd.read_csv(CONFIG_DIR / "reference" / "paper_table1.csv")


def split_name(dataset: str) -> tuple[str, str]:
    """'pointmaze-large-stitch-v0' -> ('pointmaze-large', 'stitch')."""
    parts = dataset.split("-")
    return "-".join(parts[:-2]), parts[-2]


def table1_frame(eval_paths, final_evals: int) -> pd.DataFrame:
    """Tidy Table 1: one row per dataset x method of the paper's table (success in percent)."""
    evals = load_evals(eval_paths)
    runs = final_successes(evals[evals["variant"] == "default"], final_evals)
    stats = runs.groupby(["dataset", "method"])["success"].agg(
        n_seeds="count", success_mean="mean", success_std=lambda x: float(np.std(x, ddof=0)))
    paper = paper_table().rename(columns={"success_mean": "paper_mean", "success_std": "paper_std"})
    frame = paper.join(stats, on=["dataset", "method"])
    frame["n_seeds"] = frame["n_seeds"].fillna(0).astype(int)
    frame["diff"] = frame["success_mean"] - frame["paper_mean"]
    frame["status"] = np.where(frame["n_seeds"] > 0, "run", "not run")
    frame[["env", "dataset_type"]] = [split_name(d) for d in frame["dataset"]]
    order = {m: i for i, m in enumerate(METHODS)}
    frame["_row"] = frame["dataset"].map({d: i for i, d in enumerate(dict.fromkeys(paper["dataset"]))})
    frame = frame.sort_values(["_row", "method"], key=lambda s: s.map(order) if s.name == "method" else s)
    return frame[COLUMNS].reset_index(drop=True)


def _cell_md(row) -> str:
    paper = f"{row.paper_mean:.0f} ± {row.paper_std:.0f}"
    if row.status != "run":
        return f"not run ({paper})"
    return f"{row.success_mean:.1f} ± {row.success_std:.1f} ({paper}, {row.diff:+.1f})"


def to_markdown(frame: pd.DataFrame, title: str) -> str:
    lines = [f"# {title}", "",
             "Success rate (%) over OGBench's five evaluation tasks: ours as mean ± std over seeds, then "
             "(paper mean ± std, ours − paper). Cells this config did not run say so.", ""]
    header = ["Environment", "Type", "Dataset"] + [METHOD_LABELS[m] for m in METHODS]
    lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for dataset, rows in frame.groupby("dataset", sort=False):
        cells = {r.method: _cell_md(r) for r in rows.itertuples()}
        first = rows.iloc[0]
        lines.append("| " + " | ".join([first.env, first.dataset_type, dataset] + [cells[m] for m in METHODS]) + " |")
    seeds = frame.loc[frame.status == "run", "n_seeds"]
    lines += ["", f"Runs: {int(seeds.sum())} over {len(seeds)} cells."]
    return "\n".join(lines) + "\n"


def _cell_tex(row) -> str:
    paper = f"{row.paper_mean:.0f}"
    if row.status != "run":
        return f"-- ({paper})"
    return f"{row.success_mean:.1f}$\\pm${row.success_std:.1f} ({paper})"


def to_latex(frame: pd.DataFrame) -> str:
    cols = "lll" + "c" * len(METHODS)
    lines = [f"\\begin{{tabular}}{{{cols}}}", "\\toprule",
             " & ".join(["Environment", "Type", "Dataset"] + [METHOD_LABELS[m] for m in METHODS]) + " \\\\",
             "\\midrule"]
    for dataset, rows in frame.groupby("dataset", sort=False):
        cells = {r.method: _cell_tex(r) for r in rows.itertuples()}
        first = rows.iloc[0]
        name = dataset.replace("_", "\\_")
        lines.append(" & ".join([first.env, first.dataset_type, name] + [cells[m] for m in METHODS]) + " \\\\")
    lines += ["\\bottomrule", "\\end{tabular}"]
    return "\n".join(lines) + "\n"


def write_table1(eval_paths, final_evals: int, out_prefix, title: str) -> pd.DataFrame:
    frame = table1_frame(eval_paths, final_evals)
    out_prefix = Path(out_prefix)
    with io.atomic_path(out_prefix.with_suffix(".csv")) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.4f")
    with io.atomic_path(out_prefix.with_suffix(".md")) as tmp:
        tmp.write_text(to_markdown(frame, title))
    with io.atomic_path(out_prefix.with_suffix(".tex")) as tmp:
        tmp.write_text(to_latex(frame))
    return frame
