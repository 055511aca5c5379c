# The helpers the rules share (functions and constants; Snakemake's lint wants them apart from the rules).
import sys

from cgcivl.report.ablation import policy_value
from cgcivl.report.screen import planned_runs, screen_record_paths


# Snakemake's report (`snakemake --report ...`)
TABLE1_CELLS = [cell for cell in CELLS if cell.variant == "default"]  # what Table 1, its claims and profile read


def report_item(path, caption, category, item, **labels):
    """An output marked for Snakemake's report, captioned by workflow/report/<caption>.rst."""
    return report(path, caption=f"../report/{caption}.rst", category=category, labels={"item": item, **labels})


# used by datasets.smk
def dataset_expert(w):
    """The gated expert an ant or humanoid maze is collected with; nothing for the others."""
    kind = C.expert_kind(w.dataset)
    return [] if kind is None else [f"{RESULTS}/experts/{kind}/gate.json"]


# used by experts.smk
# Env steps/s on a 2-core CPU near the slow end of what its SAC updates allow (`python benchmarks/bench.py
# --only expert`, BENCHMARKS.md: ant one 13.5-20 ms update per env step, humanoid one 246-308 ms update per
# 4); a job's time limit is 1.5x the steps at that rate.
EXPERT_CPU_STEPS_PER_S = {"ant": 49, "humanoid": 14}


def expert_runtime_min(w):
    hp = C.expert_hp(config, w.kind)
    return max(30, int(1.5 * hp["train_steps"] / EXPERT_CPU_STEPS_PER_S[w.kind] / 60))


# used by train.smk
def cell_of(w):
    return C.Cell(w.method, w.dataset, w.variant, int(w.seed))


def train_runtime(w):
    # Minutes: 12 h per million steps (a generous GPU budget; the paper's 1M-step runs take a few hours on
    # one GPU), at least 1 h. On 2 CPU cores no limit applies.
    cell = C.Cell(w.method, w.dataset, w.variant, SEEDS[0] if VMAP_SEEDS else int(w.seed))
    return max(60, int(12 * 60 * C.resolve(config, cell)["train_steps"] / 1e6))


RUN_FILES = ("eval.parquet", "train.parquet", "run.json", "params.msgpack")
VMAP_SEEDS = config["run"].get("vmap_seeds", False)
SEEDS = C.job_seeds(config)


def run_outputs(seeds):
    run = f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}"
    return {name.split(".")[0]: [f"{run}/seed{s}/{name}" for s in seeds] for name in RUN_FILES}


# used by report.smk, figures.smk and analysis.smk: where each report reads a run, dataset or expert. That is
# the job's file under results/, or, for a config with report.records (config/records.yaml), the committed
# record standing in for a run that is not here (cgcivl.records): a run with standing records is not trained.
RECORDS = R.Records(config)
for note in R.record_notes(RECORDS, C.all_cells(config)):  # before any job runs
    print(f"note: {note}", file=sys.stderr)


def rows_of(cells):
    return [str(RECORDS.rows(cell)) for cell in cells]


def run_json_of(cells):
    return [str(RECORDS.run_json(cell)) for cell in cells]


def analysis_of(cells):
    return [str(RECORDS.analysis(cell)) for cell in cells]


# used by analysis.smk: the reports' words and values per cell, as input functions, so that a config's cells
# are resolved only when a report that reads them is in the DAG (not at parse time for every config)
def policy_values_of(cells):
    """The value each cell's policy reads (`policy_value`), keyed 'method/variant'."""
    return lambda w: {f"{c.method}/{c.variant}": policy_value(c.method, C.resolve(config, c)) for c in cells}


# used by figures.smk
def figure_evals(fig):
    """A figure's runs, one per cell of its sweep (a point equal to Table 1's cell reads that run), as an input
    function, so a figure's cells are resolved only when the figure is in the DAG."""
    return lambda w: rows_of(C.figure_runs(config, fig))


def figure_points(fig):
    """The sweep variant each of a figure's runs stands for, in the same order."""
    return [cell.variant for cell in C.figure_cells(config, fig)]


FIGURE_LABELS = {"fig1": "Fig. 1", "fig3": "Fig. 3", "fig4": "Fig. 4", "fig5": "Fig. 5", "fig6": "Fig. 6"}


def figure_outputs(fig):
    """The PNG (in the report, first: the scripts take their output prefix from it) and the PDF."""
    return dict(png=report_item(f"{FIGS}/{fig}.png", fig, "Figures", FIGURE_LABELS[fig]), pdf=f"{FIGS}/{fig}.pdf")


# The jobs that read a run's parameters (value_analysis, value_map) and the pair truth they need: as soon as
# their run is done, before any train job that is ready too, since parameters do not outlive the machine.
# Snakemake otherwise prefers jobs with larger inputs (a train job's dataset).
READ_PARAMS_FIRST = 10
