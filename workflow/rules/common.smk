# The helpers the rules share (functions and constants; Snakemake's lint wants them apart from the rules).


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
# Measured on a 2-core CPU (README): ant ~180 env steps/s, humanoid ~57 (update every 4, 1024x3 critic).
EXPERT_CPU_STEPS_PER_S = {"ant": 180, "humanoid": 57}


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


# used by report.smk, figures.smk and analysis.smk
RUN_ROWS = config["report"]["run_rows"]


def committed_rows_stand(w):
    """Whether run w's committed rows stand for it (cgcivl.report.provenance.rows_stand_for_run)."""
    return rows_stand(cell_of(w))


def run_evals(cell):
    """Where a run writes its evaluations: the file that says the run is here."""
    return Path(f"{RESULTS}/{cell.run_dir}/eval.parquet")


def rows_stand(cell):
    rows, evals = Path(f"{FIGS}/{cell.run_dir}.csv"), run_evals(cell)
    return _rows_stand(rows, _mtime(rows), evals, _mtime(evals), C.config_hash(C.resolve(config, cell)))


def stale_records(cells):
    """The committed records of `cells` (rows and the copies beside them) that do not stand for a run that
    is not here: rows written under other hyperparameters than the config now gives the cell, or copies
    left without their rows."""
    def records(cell):
        run = f"{FIGS}/{cell.run_dir}"
        maps = sorted(str(p) for p in Path().glob(committed_value_map(cell, "*")))
        return [p for p in (f"{run}.csv", f"{run}.json", committed_analysis(cell), *maps) if Path(p).exists()]

    def stands_or_here(cell):
        return rows_stand(cell) or run_evals(cell).exists()

    return [path for cell in cells if not stands_or_here(cell) for path in records(cell)]


@functools.lru_cache(maxsize=None)
def _rows_stand(rows, rows_mtime, evals, evals_mtime, config_hash):
    """rows_stand_for_run, once per state of the two files: three input functions ask it of each run."""
    return rows_stand_for_run(rows, evals, config_hash)


def _mtime(path):
    return path.stat().st_mtime_ns if path.exists() else None


def run_rows_input(w):
    """Rule run_rows' input: the run's eval.parquet and run.json, or nothing where its committed rows stand
    for it, so that the run is not trained again."""
    if committed_rows_stand(w):
        return {}
    run_dir = f"{RESULTS}/{cell_of(w).run_dir}"
    return {"eval": f"{run_dir}/eval.parquet", "run": f"{run_dir}/run.json"}


def run_json_input(w):
    """Rule run_json's input: the run's run.json, or nothing where a committed copy exists and the run's
    committed rows stand for it."""
    run_dir = cell_of(w).run_dir
    if Path(f"{FIGS}/{run_dir}.json").exists() and committed_rows_stand(w):
        return []
    return [f"{RESULTS}/{run_dir}/run.json"]


def analysis_rows_input(w):
    """Rule analysis_rows' input: the run's section3.csv, or nothing where its committed copy stands."""
    cell = cell_of(w)
    return _copy_input(analysis_path(cell), committed_analysis(cell), w)


def value_map_rows_input(w):
    """Rule value_map_rows' input: the run's value map, or nothing where its committed copy stands."""
    cell = cell_of(w)
    return _copy_input(value_map_path(cell, w.task), committed_value_map(cell, w.task), w)


def _copy_input(made, committed, w):
    """A copy rule's input: the file made from the run (its value analysis or value map), or nothing where
    a committed copy exists, the made file is not here and the run's committed rows stand for it (the copy
    is of that run)."""
    if Path(committed).exists() and not Path(made).exists() and committed_rows_stand(w):
        return []
    return [made]


def dataset_sidecar(dataset):
    return f"{RESULTS}/datasets/{dataset}.npz.json"


def committed_sidecar(dataset):
    return f"{FIGS}/datasets/{dataset}.npz.json"


def sidecar_record(dataset):
    """What a report reads of a dataset's collection (its protocol, files' hashes, wall time): its sidecar,
    or the committed copy (written by dataset_record) where the config commits run rows, so that a report of
    committed runs does not collect their datasets again for it."""
    return committed_sidecar(dataset) if RUN_ROWS else dataset_sidecar(dataset)


def sidecar_stands(dataset):
    """Whether the committed copy of a dataset's sidecar was written under the protocol the config now
    gives the dataset."""
    committed = Path(committed_sidecar(dataset))
    return (committed.exists()
            and json.loads(committed.read_text()).get("protocol") == C.dataset_protocol(config, dataset, RESULTS))


def committed_expert(kind):
    return f"{FIGS}/experts/{kind}.json"


def expert_record(kind):
    """What a report reads of an expert (its record, with its gate and curve where committed): the committed
    record where the config commits run rows (written by expert_record), else the expert's own record."""
    return committed_expert(kind) if RUN_ROWS else f"{RESULTS}/experts/{kind}/expert.json"


def expert_train_hp(kind):
    """An expert's training settings: without the gate's, so that changing the check retrains nothing."""
    return {k: v for k, v in C.expert_hp(config, kind).items() if k != "gate"}


def expert_stands(kind):
    """Whether the committed record of an expert was trained with the settings the config now gives it."""
    committed = Path(committed_expert(kind))
    return committed.exists() and json.loads(committed.read_text()).get("hyperparameters") == expert_train_hp(kind)


def expert_record_input(w):
    """Rule expert_record's input: the expert and its passed gate, or nothing where the committed record
    stands (as dataset_record_input)."""
    if expert_stands(w.kind):
        return []
    return [f"{RESULTS}/experts/{w.kind}/expert.json", f"{RESULTS}/experts/{w.kind}/gate.json"]


def expert_source(w, input):
    return str(Path(input[0]).parent) if input else ""


def dataset_record_input(w):
    """Rule dataset_record's input: the dataset's sidecar, or nothing where a standing committed copy exists.
    The copy is kept then even where the dataset has been collected again for training: the collection is
    seeded (the same files, by their hashes), and a copy rewritten each time would change a committed file."""
    return [] if sidecar_stands(w.dataset) else [dataset_sidecar(w.dataset)]


# Rules run_rows, run_json, analysis_rows and value_map_rows, and the jobs the last two copy (value_analysis,
# value_map, which read a run's parameters, and pair_truth, which value_analysis needs): as soon as their
# run is done, before any train job that is ready too. Snakemake otherwise prefers the jobs with the larger
# input (a train job's dataset), so a long run's committable records would wait for all its training, and
# be lost with the machine. Rule dataset_record likewise copies a sidecar as soon as its dataset is collected.
RECORD_PRIORITY = 10

# Rules run_json, analysis_rows, value_map_rows and dataset_record: a file copied beside the run rows, or
# the committed copy kept where it stands (no input: an empty --source); a run.json's copy names its dataset
# within the checkout (--run-record-of, the working directory; empty for other files).
KEEP_COPY = ("{params.python:q} -m cgcivl.report.provenance keep-copy {output:q} --source={params.source:q}"
             " --run-record-of={params.record_of:q}")


def copy_source(w, input):
    return input[0] if input else ""


def run_record(cell):
    """What a report reads of a run: its eval.parquet, or, where the config commits each run's rows
    (report.run_rows), those rows (written by run_rows). Committed rows outlive results/ and the machine: a run
    with rows is not trained again for a report, and a run without them is trained."""
    return f"{FIGS}/{cell.run_dir}.csv" if RUN_ROWS else f"{RESULTS}/{cell.run_dir}/eval.parquet"


def run_json_record(cell):
    """What provenance reads of a run's record: its run.json, or the committed copy beside its rows
    (written by run_json) where the config commits run rows."""
    return f"{FIGS}/{cell.run_dir}.json" if RUN_ROWS else f"{RESULTS}/{cell.run_dir}/run.json"


def committed_analysis(cell):
    return f"{FIGS}/analysis/{cell.method}/{cell.dataset}/{cell.variant}/seed{cell.seed}.csv"


def analysis_record(cell):
    """What section3_report reads of a run's value analysis: its section3.csv, or its committed copy
    (written by analysis_rows) where the config commits run rows, for the reason `run_record` gives."""
    return committed_analysis(cell) if RUN_ROWS else analysis_path(cell)


# used by figures.smk
def figure_records(fig):
    """A figure's runs' records, one per cell of its sweep (a point equal to Table 1's cell reads that run)."""
    return [run_record(run) for run in C.figure_runs(config, fig)]


def figure_points(fig):
    """The sweep variant each of `figure_records(fig)` stands for, in the same order."""
    return [cell.variant for cell in C.figure_cells(config, fig)]


def figure_evals(fig):
    """`figure_records(fig)` as an input function, so a figure's cells are resolved only when the figure is
    in the DAG (a `table1` run does not resolve every sweep point at parse time)."""
    return lambda w: figure_records(fig)


def value_map_path(cell, task):
    return f"{RESULTS}/value_maps/{cell.method}/{cell.dataset}/{cell.variant}/seed{cell.seed}/task{task}.parquet"


def committed_value_map(cell, task):
    return f"{FIGS}/value_maps/{cell.method}/{cell.dataset}/{cell.variant}/seed{cell.seed}/task{task}.parquet"


def value_map_record(cell, task):
    """What fig3 reads of a run's value map: the map, or its committed copy (written by value_map_rows) where
    the config commits run rows: like a value analysis, a map needs the run's parameters, which do not
    outlive the machine."""
    return committed_value_map(cell, task) if RUN_ROWS else value_map_path(cell, task)


FIGURE_LABELS = {"fig1": "Fig. 1", "fig3": "Fig. 3", "fig4": "Fig. 4", "fig5": "Fig. 5", "fig6": "Fig. 6"}


def figure_outputs(fig):
    """The PNG (in the report, first: the scripts take their output prefix from it) and the PDF."""
    return dict(png=report_item(f"{FIGS}/{fig}.png", fig, "Figures", FIGURE_LABELS[fig]), pdf=f"{FIGS}/{fig}.pdf")


# used by analysis.smk
def analysis_path(cell):
    return f"{RESULTS}/analysis/{cell.method}/{cell.dataset}/{cell.variant}/seed{cell.seed}/section3.csv"


def stale_sidecars(datasets):
    """The committed sidecar copies of `datasets` written under another protocol than the config now gives."""
    return [committed_sidecar(d) for d in datasets if Path(committed_sidecar(d)).exists() and not sidecar_stands(d)]


def stale_experts(datasets):
    """The committed expert records of the experts `datasets` are collected with, trained under other
    settings than the config now gives the expert."""
    kinds = sorted({C.expert_kind(d) for d in datasets} - {None})
    return [committed_expert(k) for k in kinds if Path(committed_expert(k)).exists() and not expert_stands(k)]


# Stale committed records stop the workflow before any job. Snakemake would keep them and report their old
# numbers: a job whose output exists is not run again for an input that is missing (the run they need).
ALL_CELLS = C.all_cells(config)
ALL_DATASETS = sorted({cell.dataset for cell in ALL_CELLS})
if RUN_ROWS and (STALE := stale_records(ALL_CELLS) + stale_sidecars(ALL_DATASETS) + stale_experts(ALL_DATASETS)):
    sys.exit(f"error: {len(STALE)} committed records do not stand for their runs or datasets (rows written under "
             f"other hyperparameters than the config now gives the cell, copies without their rows, a "
             f"dataset's sidecar of another protocol or an expert's record of other settings): {', '.join(STALE[:6])}{', ...' if len(STALE) > 6 else ''}. "
             f"Delete them (git rm) to train those runs or experts, or collect those datasets, again.")
