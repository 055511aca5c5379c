"""A declared screen read by its rule (config `screen`, fixed before the first run): each cell's success,
Section 3 signs and errors, seeds, steps and cost, each cell's effect against its baseline, and the outcome.

    screen.csv  one row per cell (method, variant): seeds, steps, means and spreads, effect, its class
    screen.md   the same per dataset, then the rule applied

The rule (`screen` block): a reading's effect is its mean success minus the baseline's (CGCIVL as configured,
the same seeds and steps); a scale cell's is its mean minus `scale_baseline`'s of the same method and seeds.
An effect of at least `large` points is large, one under `none` in absolute value is none; between them it
is small (a gain) or worse (a loss). The outcome, from `method`'s cells: the gap is scale if a scale cell is
large and no reading is, reading if a reading is large and no scale cell is, both or neither otherwise; while
a cell the rule reads lacks a run on a seed the config plans (`restrict` aside) it is pending. Success decides
nothing else.

    confirmation.csv  one row per (reading, dataset) of a confirmation: the reading's and the baseline's means
                      and spreads, the margin to pass, whether the reading passes it
    confirmation.md   the same, then each reading's verdict

A confirmation (config `confirmation`, an overlay on the screen's config whose `screen` rule it inherits)
runs the readings that were large on the screen on held-out rows beside the same baseline; a reading
reproduces if on at least `need` of the rows its mean is above the baseline's by more than the larger of the
two cells' seed standard deviations (ddof 0).
"""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from cgcivl import io
from cgcivl.config import Cell, cells as planned_cells
from cgcivl.report.ablation import BASELINE_NAMES, ERRORS, SIGNS

OUTCOMES = ("scale", "reading", "both", "neither", "pending")
# A cell's columns: success, then Section 3's advantage signs (far cross-trajectory subgoals first), then errors
COLUMNS = ["success", "signs subgoal, cross far", *[k for k in SIGNS if k != "signs subgoal, cross far"], *ERRORS]


EFFECT_DECIMALS = 6  # a difference of mean successes (each a share of episodes, in %) is exact far above this


def effect_class(effect: float, large: float, none: float) -> str:
    """'large' (a gain of at least `large`), 'none' (|effect| under `none`), else 'small' or 'worse'. The
    effect is rounded first, so that a gain on the bound (35.0 - 15.0) is not lost to a float's last digit."""
    effect = round(effect, EFFECT_DECIMALS)
    if effect >= large:
        return "large"
    if abs(effect) < none:
        return "none"
    return "small" if effect > 0 else "worse"


def cell_table(runs: pd.DataFrame, costs: pd.DataFrame, rule: dict) -> pd.DataFrame:
    """One row per (dataset, method, variant) of `runs` (cgcivl.report.ablation rows: a run each, success in
    percent) and `costs` (per run: train_steps, train_time_s, eval_time_s, train_steps_per_s): seeds, steps,
    mean and std (ddof 0, as Table 1's cells) of success and the Section 3 scores, cost, and where the rule
    reads the cell its baseline, effect and class."""
    keys = ["dataset", "method", "variant"]
    runs = runs.merge(costs, on=[*keys, "seed"], how="left", validate="one_to_one")
    rows = []
    for (dataset, method, variant), g in runs.groupby(keys, sort=False):
        row = {"dataset": dataset, "method": method, "variant": variant, "seeds": seeds_words(g.seed),
               "n_seeds": len(g), "train_steps": int(g.train_steps.iloc[0]),
               "train_h_per_run": g.train_time_s.mean() / 3600, "eval_min_per_run": g.eval_time_s.mean() / 60,
               "steps_per_s": g.train_steps_per_s.mean()}
        for col in COLUMNS:
            row[f"{col} mean"], row[f"{col} std"] = g[col].mean(), g[col].std(ddof=0)
        row.update(baseline_effect(runs, dataset, method, variant, g, rule))
        rows.append(row)
    return pd.DataFrame(rows)


def baseline_of(method: str, variant: str, rule: dict) -> str | None:
    """The variant a cell's effect is read against: the baseline for `rule["method"]`'s readings, the scale
    baseline of the same method for a scale cell, none for the others."""
    if variant in rule["scale"]:
        return rule["scale_baseline"]
    if method == rule["method"] and variant in rule["readings"]:
        return rule["baseline"]
    return None


def baseline_effect(runs: pd.DataFrame, dataset: str, method: str, variant: str, cell: pd.DataFrame,
                    rule: dict) -> dict:
    """The cell's baseline, the baseline's mean over the cell's seeds, the effect and its class (empty where
    the rule reads no baseline for it; effect NaN where the baseline lacks one of the cell's seeds)."""
    base = baseline_of(method, variant, rule)
    if base is None:
        return {}
    on = runs[(runs.dataset == dataset) & (runs.method == method) & (runs.variant == base)
              & runs.seed.isin(cell.seed)]
    if set(on.seed) != set(cell.seed):
        return {"baseline": base, "baseline_mean": float("nan"), "effect": float("nan"), "class": "pending"}
    effect = cell.success.mean() - on.success.mean()
    return {"baseline": base, "baseline_mean": on.success.mean(), "effect": effect,
            "class": effect_class(effect, rule["large"], rule["none"])}


def planned_runs(cfg: dict) -> list[tuple[str, str, str, int]]:
    """Every (method, dataset, variant, seed) the config plans, whatever its `restrict` keeps: the outcome and a
    confirmation wait for all of them that the rule reads, so a restricted render says 'pending' rather than
    a verdict of a part."""
    return sorted({(c.method, c.dataset, c.variant, c.seed) for c in planned_cells({**cfg, "restrict": None})})


def seeds_words(seeds) -> str:
    return " ".join(map(str, sorted(seeds)))  # a cell's seeds, as cell_table and the plan compare them


def outcome(cells: pd.DataFrame, rule: dict, expected: list[tuple[str, str, str, int]]) -> tuple[str, list[str]]:
    """The rule's outcome from `rule["method"]`'s cells, and the cells it reads (of `expected`, the runs the
    config plans, `planned_runs`) without a result on every planned seed (any: 'pending')."""
    method = rule["method"]
    mine = {r.variant: r for _, r in cells[cells.method == method].iterrows()}
    classes = {v: (r.get("class") if isinstance(r.get("class"), str) else "") for v, r in mine.items()}
    read = [rule["baseline"], rule["scale_baseline"], *rule["readings"], *rule["scale"]]
    missing = []
    for variant in read:
        planned = seeds_words(s for m, _, v, s in expected if (m, v) == (method, variant))
        have = mine[variant]["seeds"] if variant in mine else ""
        if have != planned or classes.get(variant) == "pending":
            missing.append(f"{method} {variant}" + (f" (seeds {have} of {planned})" if have else ""))
    if missing:
        return "pending", missing
    scale = any(classes.get(v) == "large" for v in rule["scale"])
    reading = any(classes.get(v) == "large" for v in rule["readings"])
    return ("both" if scale and reading else "scale" if scale else "reading" if reading else "neither"), []


OUTCOME_WORDS = {
    "scale": ("The gap is scale", "a larger batch or network lifts CGCIVL by the rule's large margin, no reading does"),
    "reading": ("The gap is reading", "a reading lifts CGCIVL by the rule's large margin, no scale cell does"),
    "both": ("Both", "a reading and a scale cell each lift CGCIVL by the rule's large margin"),
    "neither": ("Neither", "no reading and no scale cell lifts CGCIVL by the rule's large margin; only the paper's full "
                "protocol on a GPU, or tuning the paper does not report, is left"),
    "pending": ("Pending", "cells the rule reads have no result yet"),
}


def fmt(mean: float, std: float, col: str, n_seeds: int) -> str:
    """A mean ± std (the mean alone for one seed): three decimals for shares (signs, below floor), one for
    the rest."""
    digits = 3 if "signs" in col or "floor" in col else 1
    return f"{mean:.{digits}f}" + ("" if pd.isna(std) or n_seeds < 2 else f" ± {std:.{digits}f}")


def success_words(final_evals: int) -> str:
    """What a run's success is: '(%, the mean of each run's last 2 evaluations)', or its last one."""
    if final_evals == 1:
        return "(%, each run's last evaluation)"
    return f"(%, the mean of each run's last {io.counted(final_evals, 'evaluation')})"


def render_markdown(cells: pd.DataFrame, rule: dict, verdict: str, missing: list[str], title: str, about: str,
                    descriptions: dict[str, str], final_evals: int) -> str:
    lines = [f"# {title}", "", about, "",
             f"Each cell: mean ± std over its seeds (ddof 0) of the runs' success {success_words(final_evals)} "
             f"and of Section 3 on each run's last parameters, for the value its policy reads (CGCIVL: "
             f"V_theta_v, V_theta_d where its policy reads it; HIQL: V; QRL: -d in undiscounted steps, so its errors "
             f"are on another scale; signs compare). Cost: training hours and evaluation minutes per run, training "
             f"steps/s (one job per core, two side by side). The rule, declared before the first run: a reading's "
             f"effect is its mean success minus `{rule['baseline']}`'s on the same seeds and steps, a scale cell's "
             f"minus `{rule['scale_baseline']}`'s of the same method and seeds; large is a gain of at least "
             f"{rule['large']:g} points, none under {rule['none']:g} either way, small or worse between.", ""]
    for dataset, block in cells.groupby("dataset", sort=False):
        lines += [f"## {dataset}", ""]
        head = ["method", "variant", "what", "seeds", "steps", *COLUMNS, "effect", "class", "train h/run",
                "eval min/run", "steps/s"]
        body = []
        for _, r in block.iterrows():
            what = (f"OGBench's {BASELINE_NAMES.get(r['method'], r['method'])}" if r["variant"] == "default"
                    and r["method"] != "cgcivl" else descriptions.get(f"{r['method']}/{r['variant']}", ""))
            body.append([r["method"], r["variant"], what, r["seeds"],
                         f"{r['train_steps']:,}", *(fmt(r[f"{c} mean"], r[f"{c} std"], c, r["n_seeds"]) for c in COLUMNS),
                         "" if pd.isna(r.get("effect", float("nan"))) else f"{r['effect']:+.1f} vs {r['baseline']}",
                         r.get("class") if isinstance(r.get("class"), str) else "",
                         f"{r['train_h_per_run']:.2f}", f"{r['eval_min_per_run']:.1f}", f"{r['steps_per_s']:.0f}"])
        lines += io.markdown_table(head, body) + [""]
    headline, words = OUTCOME_WORDS[verdict]
    lines += ["## The outcome, by the rule", "", f"**{headline}**: {words}."]
    if missing:
        lines += ["", "Cells the rule reads without a result yet (no runs, or no baseline runs on their seeds): "
                  + ", ".join(missing) + "."]
    return "\n".join(lines) + "\n"


def run_costs(run_json_paths) -> pd.DataFrame:
    """Per run (its run.json or committed copy): the keys of a run, train_steps, train_time_s, eval_time_s,
    train_steps_per_s."""
    import json

    rows = []
    for path in run_json_paths:
        run = json.loads(Path(path).read_text())
        rows.append({**run["cell"], "train_steps": run["hyperparameters"]["train_steps"],
                     **{k: run[k] for k in ("train_time_s", "eval_time_s", "train_steps_per_s")}})
    return pd.DataFrame(rows)


def write_screen(runs: pd.DataFrame, costs: pd.DataFrame, rule: dict, expected: list[tuple[str, str, str, int]],
                 out_prefix, title: str, about: str, descriptions: dict[str, str],
                 final_evals: int) -> tuple[pd.DataFrame, str]:
    """`<out_prefix>.csv` (a row per cell) and `.md` (tables and the outcome), each written atomically.
    `expected`: every run the config plans (`planned_runs`), so that the outcome waits
    for missing ones;
    `final_evals`: how many last evaluations a run's success averages (the caption says it)."""
    cells = cell_table(runs, costs, rule)
    verdict, missing = outcome(cells, rule, expected)
    out_prefix = Path(out_prefix)
    with io.atomic_path(out_prefix.with_suffix(".csv")) as tmp:
        cells.assign(outcome=verdict).to_csv(tmp, index=False, float_format="%.5g")
    with io.atomic_path(out_prefix.with_suffix(".md")) as tmp:
        Path(tmp).write_text(render_markdown(cells, rule, verdict, missing, title, about, descriptions, final_evals))
    return cells, verdict


def screen_record_paths(cfg: dict) -> list[str]:
    """The committed run rows of the screen a confirmation config (`confirmation` block) confirms: its
    baseline's and its readings' runs on the screen's dataset and the config's seeds (none without the block)."""
    block = cfg.get("confirmation")
    if not block:
        return []
    cells = [Cell(cfg["screen"]["method"], block["screen_dataset"], variant, seed)
             for variant in [cfg["screen"]["baseline"], *block["readings"]] for seed in cfg["seeds"]]
    return [str(Path(block["screen_records"]) / f"{cell.run_dir}.csv") for cell in cells]  # as records commit them


def screen_classes(screen_runs: pd.DataFrame, rule: dict) -> dict[str, str]:
    """Each confirmed reading's class on the screen, from the screen's runs of `rule["baseline"]` and the
    readings (`load_finals` rows of its committed records): a confirmation runs only the large ones, and
    refuses, naming it, any other."""
    classes = {}
    for reading in rule["readings"]:
        cell = screen_runs[screen_runs.variant == reading]
        if cell.empty:
            raise ValueError(f"confirmation: reading {reading!r} has no runs on the screen; its variants there: "
                             f"{sorted(set(screen_runs.variant))}")
        effect = baseline_effect(screen_runs, cell.dataset.iloc[0], rule["method"], reading, cell,
                                 {**rule, "scale": []})
        if effect["class"] != "large":
            raise ValueError(f"confirmation: reading {reading!r} is {effect['class']!r} on the screen (effect "
                             f"{effect['effect']:+.1f} against {rule['baseline']!r}, seeds "
                             f"{sorted(cell.seed)}), not 'large': the rule confirms only the readings large there")
        classes[reading] = f"{effect['effect']:+.1f}, large"
    return classes


def confirmation_table(cells: pd.DataFrame, rule: dict, datasets: list[str],
                       expected: list[tuple[str, str, str, int]]) -> pd.DataFrame:
    """One row per (reading, dataset of `datasets`) from `cell_table` rows of `rule["method"]`: the reading's
    and the baseline's mean and std of success over the same seeds, the margin (the larger std), the
    difference and whether it passes (None while either cell lacks a run on a seed of `expected`, the runs
    the config plans; `seeds` then says which it has)."""
    method, baseline = rule["method"], rule["baseline"]
    mine = cells[cells.method == method].set_index(["dataset", "variant"])
    rows = []
    for reading in rule["readings"]:
        for dataset in datasets:
            row = {"reading": reading, "dataset": dataset, "baseline": baseline}
            planned = seeds_words(s for m, d, v, s in expected if (m, d, v) == (method, dataset, reading))
            have = [mine.loc[(dataset, v), "seeds"] if (dataset, v) in mine.index else "" for v in (reading, baseline)]
            if have == [planned, planned]:
                r, a = mine.loc[(dataset, reading)], mine.loc[(dataset, baseline)]
                margin = max(r["success std"], a["success std"])
                diff = r["success mean"] - a["success mean"]
                row.update({"seeds": r["seeds"], "n_seeds": r["n_seeds"], "reading_mean": r["success mean"],
                            "reading_std": r["success std"], "baseline_mean": a["success mean"],
                            "baseline_std": a["success std"], "margin": margin,
                            "difference": diff, "above": bool(diff > margin)})
            else:
                row.update({"seeds": "" if have == ["", ""] else f"{have[0] or 'none'} and {have[1] or 'none'} of "
                                                                   f"{planned}", "above": None})
            rows.append(row)
    return pd.DataFrame(rows)


def rows_above(rows: pd.DataFrame) -> int:
    """How many of a reading's confirmation rows pass (`above` is None while a row is pending)."""
    return int((rows.above == True).sum())  # noqa: E712


def confirmation_verdicts(table: pd.DataFrame, need: int) -> dict[str, str]:
    """Per reading: 'reproduces' once `need` rows pass, 'does not reproduce' once too few rows are left to
    reach `need`, else 'pending'."""
    verdicts = {}
    for reading, g in table.groupby("reading", sort=False):
        passed, open_rows = rows_above(g), int(g.above.isna().sum())
        verdicts[reading] = ("reproduces" if passed >= need else "does not reproduce" if passed + open_rows < need
                             else "pending")
    return verdicts


def render_confirmation(table: pd.DataFrame, verdicts: dict[str, str], rule: dict, classes: dict[str, str],
                        title: str, about: str, descriptions: dict[str, str], final_evals: int) -> str:
    n = table.dataset.nunique()
    lines = [f"# {title}", "", about, "",
             f"Each reading that was large on the screen, beside `{rule['baseline']}` on the same seeds and steps, "
             f"on {n} rows the screen did not use. Success: mean ± std over the seeds (ddof 0) of each run's "
             f"success {success_words(final_evals)}. The rule, declared before the screen's first run: "
             f"the reading reproduces if on at least {rule['need']} of the {n} rows its mean is above "
             f"`{rule['baseline']}`'s by more than the larger of the two cells' standard deviations.", ""]
    head = ["dataset", "seeds", "reading", rule["baseline"], "difference", "margin (larger std)", "above by more"]
    for reading, g in table.groupby("reading", sort=False):
        lines += [f"## {reading}: {descriptions.get(reading, '')} (on the screen: {classes[reading]})", ""]
        body = [[r.dataset, r.seeds or "no runs yet",
                 *(("", "", "", "", "pending") if r.above is None or pd.isna(r.above) else
                   (fmt(r.reading_mean, r.reading_std, "success", r.n_seeds),
                    fmt(r.baseline_mean, r.baseline_std, "success", r.n_seeds),
                    f"{r.difference:+.1f}", f"{r.margin:.1f}", "yes" if r.above else "no"))]
                for r in g.itertuples()]
        lines += io.markdown_table(head, body) + ["", f"**{reading} {verdicts[reading]}**: above by more than the "
                                                     f"margin on {rows_above(g)} of {len(g)} rows (the rule needs "
                                                     f"{rule['need']}).", ""]
    return "\n".join(lines)


def write_confirmation(runs: pd.DataFrame, costs: pd.DataFrame, rule: dict, datasets: list[str],
                       expected: list[tuple[str, str, str, int]], screen_runs: pd.DataFrame, out_prefix,
                       title: str, about: str, descriptions: dict[str, str], final_evals: int) -> dict[str, str]:
    """`<out_prefix>.csv` and `.md` of a confirmation (`rule`: the screen's rule with the config's
    `confirmation` block; `expected`: the runs the config plans, `planned_runs`), each written atomically; the
    readings' verdicts. Refuses a reading that was not large on the screen (`screen_runs`: `load_finals` rows
    of its baseline's and readings' runs)."""
    classes = screen_classes(screen_runs, rule)
    cells = cell_table(runs, costs, {"method": rule["method"], "readings": [], "scale": []})  # means, no effects
    table = confirmation_table(cells, rule, datasets, expected)
    verdicts = confirmation_verdicts(table, rule["need"])
    out_prefix = Path(out_prefix)
    with io.atomic_path(out_prefix.with_suffix(".csv")) as tmp:
        table.assign(verdict=table.reading.map(verdicts)).to_csv(tmp, index=False, float_format="%.5g")
    with io.atomic_path(out_prefix.with_suffix(".md")) as tmp:
        Path(tmp).write_text(render_confirmation(table, verdicts, rule, classes, title, about, descriptions,
                                                 final_evals))
    return verdicts
