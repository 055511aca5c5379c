"""The results schema and loaders: one tidy pandas frame for any set of runs.

eval.parquet holds one row per (step, task, episode) with columns method, dataset, variant, seed, step,
task_id, episode, success (0/1), episode_length; the run's metadata (hyperparameters, config hash, versions,
commit) is in the file's schema metadata. See results/README.md.

A run's committed rows (cgcivl.records: its success at every evaluation step and its final success) stand in
for its eval.parquet once results/ is gone; `load_curves` and `load_finals` read either kind of file, by its
suffix.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import pandas as pd

from cgcivl import io


RUN_KEYS = ["method", "dataset", "variant", "seed"]  # what names a run
# Decimals of a percent kept of a success rate, and the precision the committed records are written at
# (cgcivl.records.write_run_rows). Rounding here makes equal rates equal whatever order their means were
# summed in (7.999... and 8.0 would be no tie for table1_claims' probabilities), and a render from runs the
# same as one from their records.
SUCCESS_DECIMALS = 4
EVAL_COLUMNS = RUN_KEYS + ["step", "task_id", "episode", "success", "episode_length"]


def final_success(eval_frame: pd.DataFrame, final_evals: int) -> float:
    """Mean success (0..1) over the last `final_evals` evaluation steps, tasks weighted equally."""
    steps = sorted(eval_frame["step"].unique())[-final_evals:]
    last = eval_frame[eval_frame["step"].isin(steps)]
    return float(last.groupby(["step", "task_id"])["success"].mean().mean())


def load_evals(paths) -> pd.DataFrame:
    frames = [pd.read_parquet(p) for p in paths]
    if not frames:
        return pd.DataFrame(columns=EVAL_COLUMNS)
    return pd.concat(frames, ignore_index=True)


def final_successes(evals: pd.DataFrame, final_evals: int) -> pd.DataFrame:
    """One row per run: method, dataset, variant, seed, success (percent)."""
    rows = [{**dict(zip(RUN_KEYS, k)), "success": round(100.0 * final_success(g, final_evals), SUCCESS_DECIMALS)}
            for k, g in evals.groupby(RUN_KEYS, sort=True)]
    return pd.DataFrame(rows, columns=RUN_KEYS + ["success"])


def run_curves(evals: pd.DataFrame) -> pd.DataFrame:
    """One row per (run, evaluation step): success in percent, tasks weighted equally."""
    keys = [*RUN_KEYS, "step"]
    per_task = evals.groupby(keys + ["task_id"])["success"].mean()
    return (100.0 * per_task.groupby(keys).mean()).round(SUCCESS_DECIMALS).rename("success").reset_index()


def seed_stats(curves: pd.DataFrame) -> pd.DataFrame:
    """`run_curves` rows summarised over seeds: n_seeds, success_mean and success_std (ddof 0, as in
    Table 1), one row per method, dataset, variant and step."""
    keys = ["method", "dataset", "variant", "step"]
    return curves.groupby(keys).success.agg(
        n_seeds="size", success_mean="mean", success_std=lambda x: x.std(ddof=0)).reset_index()


def learning_curves(evals: pd.DataFrame) -> pd.DataFrame:
    """Success (%) at every evaluation step: per run the mean over tasks (weighted equally), then mean and
    std over seeds (`seed_stats`)."""
    return seed_stats(run_curves(evals))


ROW_COLUMNS = [*RUN_KEYS, "step", "success_at_step", "success"]  # what the reports read of a run's rows


def is_run_rows(path) -> bool:
    """A run's committed rows (.csv) rather than its eval.parquet."""
    return Path(path).suffix == ".csv"


def read_run_rows(path) -> pd.DataFrame:
    """A run's committed rows, checked to hold one run with the columns the reports read."""
    rows = pd.read_csv(path)
    missing = [c for c in ROW_COLUMNS if c not in rows.columns]
    if missing:
        raise ValueError(f"{path}: not a run's rows (cgcivl.records): missing columns {missing}")
    if len(rows.drop_duplicates(RUN_KEYS)) != 1 or rows["step"].duplicated().any():
        raise ValueError(f"{path}: a run's rows hold one run with one row per evaluation step")
    return rows.sort_values("step", ignore_index=True)


def as_points(frames: list[pd.DataFrame], points) -> list[pd.DataFrame]:
    """Each run's frame under the sweep point it stands for (`points`: one variant per run, in order; None
    keeps each run's own), the variant it was trained as in `run_variant`: a figure's point whose
    hyperparameters are Table 1's reads Table 1's run (`config.run_of`)."""
    if points is None:
        return frames
    points = list(points)
    if len(points) != len(frames):
        raise ValueError(f"{len(points)} sweep points for {len(frames)} runs: one point per run")
    return [frame.assign(run_variant=frame["variant"], variant=point) for frame, point in zip(frames, points)]


def load_curves(paths, points=None) -> pd.DataFrame:
    """`run_curves` of every run in `paths` (eval.parquet files or committed run rows), each under its sweep
    point where `points` are given (`as_points`)."""
    frames = as_points([read_run_rows(p)[ROW_COLUMNS[:-1]].rename(columns={"success_at_step": "success"})
                        if is_run_rows(p) else run_curves(pd.read_parquet(p)) for p in paths], points)
    if not frames:
        return pd.DataFrame(columns=[*RUN_KEYS, "step", "success"])
    return pd.concat(frames, ignore_index=True).sort_values([*RUN_KEYS, "step"], ignore_index=True)


def _rows_final(path, final_evals: int) -> pd.DataFrame:
    """A run's final success from its rows: the mean of its last `final_evals` evaluation steps (tasks
    weighted equally, as `final_success`), which must agree with the final success the rows recorded."""
    rows = read_run_rows(path)
    final = rows["success_at_step"].tail(final_evals).mean()
    recorded = rows["success"].iloc[0]
    if len(rows) < final_evals or abs(final - recorded) > 1e-3:
        raise ValueError(f"{path}: its recorded final success {recorded:.4f} is not the mean of its last "
                         f"{final_evals} of {len(rows)} evaluations ({final:.4f}); were the rows written with "
                         f"another eval.final_evals?")
    return pd.DataFrame([{**rows.iloc[0][RUN_KEYS].to_dict(), "success": float(final)}])


def load_finals(paths, final_evals: int, points=None) -> pd.DataFrame:
    """`final_successes` of every run in `paths` (eval.parquet files or committed run rows), each under its
    sweep point where `points` are given (`as_points`)."""
    frames = as_points([_rows_final(p, final_evals) if is_run_rows(p)
                        else final_successes(pd.read_parquet(p), final_evals) for p in paths], points)
    if not frames:
        return pd.DataFrame(columns=[*RUN_KEYS, "success"])
    frame = pd.concat(frames, ignore_index=True).astype({"seed": int})
    return frame.sort_values(RUN_KEYS, ignore_index=True)


def find_runs(root, method=None, dataset=None, variant=None, seed=None) -> list[Path]:
    """Every finished run under `root`, optionally only the matching cells: the eval.parquet files of a
    results folder (results/<name>/runs/<method>/<dataset>/<variant>/seed<k>/eval.parquet) and the
    committed run rows of a figures folder (paper_figs/<name>/runs/<method>/<dataset>/<variant>/seed<k>.csv)."""
    cell = "/".join(["runs", method or "*", dataset or "*", variant or "*"])
    run = "seed*" if seed is None else f"seed{seed}"
    return sorted([*Path(root).glob(f"{cell}/{run}/eval.parquet"), *Path(root).glob(f"{cell}/{run}.csv")])


def recorded_final_evals(path) -> int:
    """How many final evaluations the config that made a run averaged: from an eval.parquet's metadata, or
    from the run.json copy committed beside a run's rows."""
    meta = (io.parquet_metadata(path) if not is_run_rows(path)
            else json.loads(Path(path).with_suffix(".json").read_text()))
    try:
        return int(meta["hyperparameters"]["final_evals"])
    except (KeyError, TypeError) as err:
        raise ValueError(f"{path}: no recorded final_evals; pass --final-evals") from err


def final_table(paths, final_evals: int | None) -> pd.DataFrame:
    """Per-run final success (%), each run averaged over `final_evals` evaluations, or, where None, over as
    many as its own config said."""
    frames = [load_finals([p], final_evals or recorded_final_evals(p)) for p in paths]
    return pd.concat(frames, ignore_index=True).sort_values(RUN_KEYS, ignore_index=True)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        description="Per-run final success (%), or learning curves, of the runs under a results folder "
                    "(results/<name>) or of the committed run rows under a figures folder (paper_figs/<name>).")
    parser.add_argument("root", help="results/<config name> or paper_figs/<config name>")
    for key in ("method", "dataset", "variant"):
        parser.add_argument(f"--{key}")
    parser.add_argument("--seed", type=int)
    parser.add_argument("--final-evals", type=int,
                        help="evaluations averaged per run (default: as many as the config that made the run)")
    parser.add_argument("--curves", action="store_true",
                        help="success at every evaluation step (mean and std over seeds), not per-run finals")
    parser.add_argument("--out", help="write the table as CSV here")
    args = parser.parse_args(argv)
    if args.final_evals is not None and args.final_evals < 1:
        parser.error(f"--final-evals {args.final_evals}: must be at least 1")
    paths = find_runs(args.root, args.method, args.dataset, args.variant, args.seed)
    if not paths:
        print(f"error: no runs under {args.root} match (looked for runs/<method>/<dataset>/<variant>/"
              f"seed<k>/eval.parquet and runs/<method>/<dataset>/<variant>/seed<k>.csv)", file=sys.stderr)
        return 2
    table = seed_stats(load_curves(paths)) if args.curves else final_table(paths, args.final_evals)
    print(table.to_string(index=False, float_format=lambda x: f"{x:.1f}"))
    if args.out:
        with io.atomic_path(args.out) as tmp:
            table.to_csv(tmp, index=False, float_format="%.4f")
    return 0


if __name__ == "__main__":
    sys.exit(main())
