"""What a rendered report came from: one tidy row per run, and one record of how the runs were made.

    runs.csv         method, dataset, variant, seed, success (%, the final evaluations' mean), the run's
                     steps, timings (s) and git commit: every number of the tables and figures, per run
    runs/<method>/<dataset>/<variant>/seed<k>.csv
                     one run's success (%) at every evaluation step, each row with the run's final success,
                     steps, timings, commit and config hash: small, so committed as each long run finishes
    runs/<method>/<dataset>/<variant>/seed<k>.json
                     a copy of the run's run.json beside them, for provenance once results/ is gone
    provenance.json  the config, the commits, package versions and machines the runs recorded, and their
                     summed compute time

Read only from the runs' own files (eval.parquet and the run.json beside it, or the committed rows and
the copy of run.json beside them), never from the config alone, so a report cannot claim a provenance its
runs do not carry.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import pandas as pd

from cgcivl import io
from cgcivl.results import RUN_KEYS, final_successes, is_run_rows, load_evals, load_finals, read_run_rows, run_curves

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


def write_run_rows(eval_path, final_evals: int, out) -> pd.DataFrame:
    """One finished run's tidy rows (its curve, with runs_frame's columns on every row), written atomically."""
    evals = load_evals([eval_path])
    summary = runs_frame(final_successes(evals, final_evals), [run_record(eval_path)])
    curve = run_curves(evals).rename(columns={"success": "success_at_step"})
    rows = curve.merge(summary, on=RUN_KEYS, how="left", validate="many_to_one")
    with io.atomic_path(Path(out)) as tmp:
        rows.to_csv(tmp, index=False, float_format="%.4f")
    return rows


def keep_or_write_run_rows(eval_path, final_evals: int, out) -> None:
    """Rule run_rows: a finished run's rows from its eval.parquet, or, where committed rows stand for the
    run (`eval_path` None: the rule then has no input), those rows checked and kept as they are. Snakemake
    may still run the rule there (its recorded input set changed when results/ went), so that case must
    leave the committed file intact (the rule marks it update(): not deleted before the job)."""
    if eval_path is None:
        read_run_rows(out)
    else:
        write_run_rows(eval_path, final_evals, out)


def portable_record(record: dict, root) -> dict:
    """A run's record as it is committed: its dataset named relative to the checkout `root` (one outside
    it by its file name) instead of the absolute path of the machine that trained it, which names that
    machine's directories and means nothing in a clone elsewhere."""
    path = Path(record["dataset_path"])
    if not path.is_absolute():
        return record
    root = Path(root).resolve()
    portable = path.relative_to(root) if path.is_relative_to(root) else Path(path.name)
    return {**record, "dataset_path": portable.as_posix()}


def keep_or_copy_record(source, out, root=None) -> None:
    """Rules run_json and analysis_rows: a run's record copied atomically beside its rows, or, where the
    committed copy stands for the run (`source` None), kept as it is (as `keep_or_write_run_rows`). With
    `root` (rule run_json), the source is a run.json and its copy is made portable (`portable_record`)."""
    if source is None:
        if not Path(out).exists():
            raise FileNotFoundError(f"{out}: no committed copy, and no run to copy it from")
    elif root is None:
        io.save_bytes(out, Path(source).read_bytes())
    else:
        io.save_json(out, portable_record(json.loads(Path(source).read_text()), root))


def keep_or_write_expert_record(expert_dir, out) -> None:
    """Rule expert_record: a trained expert's record, gate and curve in one JSON (sac.expert_record), or,
    where the committed one stands (`expert_dir` None), that one kept."""
    if expert_dir is None:
        if not Path(out).exists():
            raise FileNotFoundError(f"{out}: no committed expert record, and no expert to write it from")
        return
    from cgcivl.data.sac import expert_record

    io.save_json(out, expert_record(expert_dir))


def rows_stand_for_run(rows_path, eval_path, config_hash: str) -> bool:
    """Whether a run's committed rows stand for the run, so that a report reads them instead of training it
    again: they exist, the run's own eval.parquet is not here (results/ does not outlive the machine; where
    it is, the rows are written from it afresh) and every row carries `config_hash`, the hash of the
    hyperparameters the config now gives the cell (rows of other hyperparameters are stale)."""
    rows_path, eval_path = Path(rows_path), Path(eval_path)
    if not rows_path.exists() or eval_path.exists():
        return False
    hashes = pd.read_csv(rows_path, usecols=["config_hash"], dtype=str)["config_hash"]
    return set(hashes) == {config_hash}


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
        "rendered_by": io.provenance(),
        "rendered": io.utc_now(),
    }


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


def main(argv=None) -> int:
    """Rules run_rows, run_json and analysis_rows, as one shell command each: a `run:` block would be a new
    Snakemake process per job, parsing the whole workflow again (~8 s, for a copy that takes milliseconds)."""
    parser = argparse.ArgumentParser(description="Write, or keep where it stands, one run's committed record.")
    commands = parser.add_subparsers(dest="command", required=True)
    rows = commands.add_parser("keep-rows", help="its tidy rows, from its eval.parquet (keep_or_write_run_rows)")
    rows.add_argument("out")
    rows.add_argument("--final-evals", type=int, required=True)
    rows.add_argument("--eval", help="the run's eval.parquet; absent: committed rows stand for the run")
    copy = commands.add_parser("keep-copy", help="a copy of one of its files (keep_or_copy_record)")
    copy.add_argument("out")
    copy.add_argument("--source", help="the file to copy; absent: the committed copy stands for the run")
    copy.add_argument("--run-record-of", metavar="ROOT",
                      help="the source is a run.json of a run in checkout ROOT: its copy names paths within ROOT")
    expert = commands.add_parser("keep-expert", help="an expert's record, gate and curve (keep_or_write_expert_record)")
    expert.add_argument("out")
    expert.add_argument("--expert-dir", help="the expert's directory; absent: the committed record stands")
    args = parser.parse_args(argv)
    if args.command == "keep-rows":  # an empty value (a rule without input) is an absent one
        keep_or_write_run_rows(args.eval or None, args.final_evals, args.out)
    elif args.command == "keep-expert":
        keep_or_write_expert_record(args.expert_dir or None, args.out)
    else:
        keep_or_copy_record(args.source or None, args.out, args.run_record_of or None)
    return 0


if __name__ == "__main__":
    sys.exit(main())
