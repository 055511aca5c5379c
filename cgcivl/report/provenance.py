"""What a rendered report came from: one tidy row per run, and one record of how the runs were made.

    runs.csv         method, dataset, variant, seed, success (%, the final evaluations' mean), the run's
                     steps, timings (s) and git commit: every number of the tables and figures, per run
    provenance.json  the config, the commits, package versions and machines the runs recorded, and their
                     summed compute time

Read only from the runs' own files (eval.parquet and the run.json beside it, or their committed records,
cgcivl.records), never from the config alone, so a report cannot claim a provenance its
runs do not carry.
"""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from cgcivl import io
from cgcivl.results import RUN_KEYS, is_run_rows, load_finals

TIMINGS = ("wall_time_s", "compile_time_s", "train_time_s", "eval_time_s")


def run_record(run_path) -> dict:
    """The run.json of a run: beside its eval.parquet, or its copy beside its committed rows
    (seed<k>.json by seed<k>.csv); a run without one is not finished."""
    run_path = Path(run_path)
    path = run_path.with_suffix(".json") if is_run_rows(run_path) else run_path.with_name("run.json")
    if not path.exists():
        raise FileNotFoundError(f"{path}: missing; {run_path} is not from a finished run")
    return json.loads(path.read_text())


def runs_frame(success: pd.DataFrame, records: list[dict]) -> pd.DataFrame:
    """One row per run (`success`: the runs' final success, results.final_successes): its cell, final
    success (%), train steps, timings and commit."""
    rows = []
    for record in records:
        rows.append({**{k: record["cell"][k] for k in RUN_KEYS},
                     "train_steps": record["hyperparameters"]["train_steps"],
                     **{k: record[k] for k in TIMINGS},
                     "git_commit": record["git_commit"], "config_hash": record["config_hash"]})
    meta = pd.DataFrame(rows, columns=RUN_KEYS + ["train_steps", *TIMINGS, "git_commit", "config_hash"])
    frame = success.merge(meta, on=RUN_KEYS, how="outer", validate="one_to_one")
    return frame.sort_values(RUN_KEYS).reset_index(drop=True)


def provenance(records: list[dict], config: dict) -> dict:
    """The config of this report and what its runs recorded of themselves, deduplicated."""
    def distinct(key):
        return sorted({json.dumps(r[key], sort_keys=True) for r in records})

    return {
        "config": config,
        "runs": len(records),
        "git_commits": [json.loads(c) for c in distinct("git_commit")],
        "versions": [json.loads(v) for v in distinct("versions")],
        "machines": [json.loads(m) for m in distinct("machine")],
        "compute_s": {k: round(sum(r[k] for r in records), 1) for k in TIMINGS},
        "first_run_finished": min((r["finished"] for r in records), default=None),
        "last_run_finished": max((r["finished"] for r in records), default=None),
        "training_code": training_code(records),
        # what rendered it: the commit that last changed the rendering code and configs (so that a commit
        # adding only these outputs leaves it true) and the packages; no clock and no machine, so that a
        # render of the same records by the same code writes the same file
        "rendered_by": {"code": io.code_commit(), "versions": io.package_versions()},
    }


def training_code(records: list[dict]) -> dict:
    """The training code behind the runs (`io.made_by_code`) against this checkout's: its fingerprint, the
    runs per fingerprint ("unknown" where a record does not tell), and the runs made by other code."""
    here = io.code_fingerprint()
    made = [(io.made_by_code(r) or "unknown", "/".join(str(r["cell"][k]) for k in RUN_KEYS)) for r in records]
    counts = {}
    for fp, _ in made:
        counts[fp] = counts.get(fp, 0) + 1
    return {"checkout": here, "files": list(io.TRAINING_CODE), "runs_per_fingerprint": dict(sorted(counts.items())),
            "runs_by_other_code": sorted(run for fp, run in made if fp != here)}


def write_provenance(run_paths, final_evals: int, config: dict, out_dir) -> pd.DataFrame:
    """runs.csv and provenance.json in out_dir, each written atomically (`run_paths`: eval.parquet files or
    committed rows, each with its run.json as `run_record` finds it)."""
    out_dir = Path(out_dir)
    records = [run_record(p) for p in run_paths]  # read once, before anything is written
    frame = runs_frame(load_finals(run_paths, final_evals), records)
    with io.atomic_path(out_dir / "runs.csv") as tmp:
        frame.to_csv(tmp, index=False, float_format="%.4f")
    io.save_json(out_dir / "provenance.json", provenance(records, config))
    return frame
