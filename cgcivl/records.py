"""Committed records: the small files a finished run leaves in git, so that its reports render without it.

`results/<name>/` holds what the pipeline's jobs write, and does not outlive the machine they ran on. A
finished run's small results can be exported into `paper_figs/<name>/` and committed:

    runs/<method>/<dataset>/<variant>/seed<k>.csv      its rows: success at every evaluation step, final
                                                       success, timings, commit and config hash
    runs/<method>/<dataset>/<variant>/seed<k>.json     its run.json, the dataset named within the checkout
    analysis/<method>/<dataset>/<variant>/seed<k>.csv  its Section 3 value analysis
    value_maps/<method>/<dataset>/<variant>/seed<k>/task<t>.parquet   its Fig. 3 value map
    datasets/<dataset>.npz.json                        a dataset's sidecar (protocol, file hashes, wall time)
    experts/<kind>.json                                an expert's record, with its gate and training curve

A config with `report.records: true` (the overlay config/records.yaml) has its reports read a run's
records in place of its results wherever the run is not under results/ and its records *stand* for it:
its rows carry the config hash of the hyperparameters the config now gives the cell (a dataset's sidecar:
the protocol the config gives the dataset; an expert's record: the settings it gives the expert). A run
without standing records is trained; records that do not stand are left alone and read by nothing.

    python -m cgcivl.records export --configfile F   write the records of the finished work under results/
    python -m cgcivl.records check --configfile F    which runs have standing records, which are stale, and
                                                     which were trained on another draw of their dataset

`--method/--dataset/--variant/--seed` pick runs; `--into DIR` keeps records elsewhere (a set of re-runs of
runs already recorded, say, which must not replace them).
"""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd
import yaml

from cgcivl import config as C
from cgcivl import io
from cgcivl.report.provenance import run_record, runs_frame
from cgcivl.results import RUN_KEYS, SUCCESS_DECIMALS, final_successes, load_evals, run_curves


@dataclass(frozen=True)
class Records:
    """Where one config's results and committed records lie (paths relative to `root`, the checkout), and
    which of them its reports read."""
    config: dict
    root: Path = Path(".")
    into: Path | None = None  # committed records elsewhere than paper_figs/<name>/ (e.g. a set of re-runs)
    _verdicts: dict = field(default_factory=dict, compare=False, repr=False)  # once per cell and file state

    @property
    def results(self) -> Path:
        return self.root / "results" / self.config["name"]

    @property
    def figs(self) -> Path:
        return self.into if self.into is not None else self.root / "paper_figs" / self.config["name"]

    @property
    def enabled(self) -> bool:
        return bool(self.config["report"].get("records", False))

    # What the jobs write, under results/<name>/.
    def eval_path(self, cell: C.Cell) -> Path:
        return self.results / cell.run_dir / "eval.parquet"

    def run_json_path(self, cell: C.Cell) -> Path:
        return self.results / cell.run_dir / "run.json"

    def analysis_path(self, cell: C.Cell) -> Path:
        return self.results / "analysis" / _cell_dir(cell) / "section3.csv"

    def value_map_path(self, cell: C.Cell, task) -> Path:
        return self.results / "value_maps" / _cell_dir(cell) / f"task{task}.parquet"

    def sidecar_path(self, dataset: str) -> Path:
        return self.results / "datasets" / f"{dataset}.npz.json"

    def expert_dir(self, kind: str) -> Path:
        return self.results / "experts" / kind

    # What is committed, under paper_figs/<name>/.
    def committed_rows(self, cell: C.Cell) -> Path:
        return self.figs / f"{cell.run_dir}.csv"

    def committed_run_json(self, cell: C.Cell) -> Path:
        return self.figs / f"{cell.run_dir}.json"

    def committed_analysis(self, cell: C.Cell) -> Path:
        return self.figs / "analysis" / f"{_cell_dir(cell)}.csv"

    def committed_value_map(self, cell: C.Cell, task) -> Path:
        return self.figs / "value_maps" / _cell_dir(cell) / f"task{task}.parquet"

    def committed_sidecar(self, dataset: str) -> Path:
        return self.figs / "datasets" / f"{dataset}.npz.json"

    def committed_expert(self, kind: str) -> Path:
        return self.figs / "experts" / f"{kind}.json"

    # Whether a record stands for what it records.
    def stands(self, cell: C.Cell) -> bool:
        """Whether the cell has committed rows and they stand for it (`why_not_standing`)."""
        return self.committed_rows(cell).exists() and self.why_not_standing(cell) is None

    def why_not_standing(self, cell: C.Cell) -> str | None:
        """Why the cell's committed rows do not stand for its run: unreadable, cut short (their last step
        short of the cell's training steps), or written under other hyperparameters than the config now
        gives the cell; None where they stand or there are none."""
        rows = self.committed_rows(cell)
        if not rows.exists():
            return None
        key = (cell, rows.stat().st_mtime_ns)  # a run's rows and its other records ask the same question
        if key not in self._verdicts:
            self._verdicts[key] = _rows_verdict(rows, C.resolve(self.config, cell))
        return self._verdicts[key]

    def training_code(self, cell: C.Cell) -> str | None:
        """The fingerprint of the training code that made the cell's committed run (`io.made_by_code`)."""
        path = self.committed_run_json(cell)
        return io.made_by_code(json.loads(path.read_text())) if path.exists() else None

    def sidecar_stands(self, dataset: str) -> bool:
        committed = self.committed_sidecar(dataset)
        return committed.exists() and (json.loads(committed.read_text()).get("protocol")
                                       == C.dataset_protocol(self.config, dataset, str(self.results)))

    def sidecar_records_made(self, dataset: str) -> bool:
        """Whether the committed sidecar stands and describes the dataset made here, file for file (sha256).
        The same seeded protocol gives the same bytes on one kind of CPU, not across kinds (BENCHMARKS.md,
        "Dataset generation"): a dataset collected again elsewhere has a record of its own."""
        made = self.sidecar_path(dataset)
        return (self.sidecar_stands(dataset) and made.exists()
                and _file_hashes(made) == _file_hashes(self.committed_sidecar(dataset)))

    def trained_on_another_draw(self, cell: C.Cell) -> bool:
        """Whether the cell's committed run.json names another training file (its `dataset_sha256`) than the
        dataset's sidecar that reports read: a row whose runs read two draws of one protocol (collected on two
        kinds of CPU) is not one experiment. A record older than `dataset_sha256`, or a dataset without a
        sidecar, cannot tell, and is not flagged."""
        run, sidecar = self.committed_run_json(cell), self.sidecar(cell.dataset)
        if not (run.exists() and sidecar.exists()):
            return False
        trained_on = json.loads(run.read_text()).get("dataset_sha256")
        recorded = _file_hashes(sidecar).get(f"{cell.dataset}.npz")
        return None not in (trained_on, recorded) and trained_on != recorded

    def expert_stands(self, kind: str) -> bool:
        committed = self.committed_expert(kind)
        return committed.exists() and json.loads(committed.read_text()).get("hyperparameters") == C.expert_train_hp(
            self.config, kind)

    # What a report reads: the job's file, or the committed record standing in for a run that is not here.
    def rows(self, cell: C.Cell) -> Path:
        return self._pick(self.eval_path(cell), self.committed_rows(cell), lambda: self.stands(cell))

    def run_json(self, cell: C.Cell) -> Path:
        return self._pick_beside_rows(cell, self.run_json_path(cell), self.committed_run_json(cell))

    def analysis(self, cell: C.Cell) -> Path:
        return self._pick_beside_rows(cell, self.analysis_path(cell), self.committed_analysis(cell))

    def value_map(self, cell: C.Cell, task) -> Path:
        return self._pick_beside_rows(cell, self.value_map_path(cell, task), self.committed_value_map(cell, task))

    def sidecar(self, dataset: str) -> Path:
        return self._pick(self.sidecar_path(dataset), self.committed_sidecar(dataset),
                          lambda: self.sidecar_stands(dataset))

    def expert(self, kind: str) -> Path:
        return self._pick(self.expert_dir(kind) / "expert.json", self.committed_expert(kind),
                          lambda: self.expert_stands(kind))

    def _pick(self, made: Path, committed: Path, stands) -> Path:
        """`committed` where reports read records, `made` is not here and the record `stands()`; else `made`."""
        return committed if self.enabled and not made.exists() and stands() else made

    def _pick_beside_rows(self, cell, made: Path, committed: Path) -> Path:
        """A run's other records stand in for its files while its rows do (a copy without rows stands for
        nothing); where the committed copy is missing, the run's own file is made (which trains the run)."""
        return self._pick(made, committed, lambda: committed.exists() and self.rows(cell) != self.eval_path(cell))


def _rows_verdict(rows: Path, hp: dict) -> str | None:
    """Why committed rows do not stand for a cell of hyperparameters `hp` (None: they do)."""
    try:
        frame = pd.read_csv(rows, dtype={"config_hash": str})
        steps = pd.to_numeric(frame["step"], errors="raise")
        made_under = set(frame["config_hash"].dropna())
    except (ValueError, KeyError, pd.errors.ParserError) as err:
        return f"unreadable ({type(err).__name__}: {str(err).splitlines()[0] if str(err) else 'no detail'})"
    if frame.empty or steps.max() < hp["train_steps"]:
        return f"cut short (rows end at step {int(steps.max()) if len(steps) else 0} of {hp['train_steps']})"
    if made_under != {C.config_hash(hp)}:
        return f"made under other hyperparameters (config hash {', '.join(sorted(made_under))}; now {C.config_hash(hp)})"
    return None


def record_notes(records: Records, cells: list[C.Cell]) -> list[str]:
    """What a render from committed records should say before any job runs: each record that does not stand
    (its run is then trained) with the reason, and how many standing records were made by other training
    code than the checkout's (they stand by their config hash; their numbers are that code's)."""
    if not records.enabled:
        return []
    notes = [f"committed record {records.committed_rows(c)} does not stand ({why}): its run is planned"
             for c in cells if (why := records.why_not_standing(c))]
    here = io.code_fingerprint()  # the training code this process imports: what would train a run now
    made_by = [records.training_code(c) for c in cells if records.stands(c)]
    other = [fp for fp in made_by if fp != here]
    if other:
        unknown = sum(fp is None for fp in other)
        notes.append(f"{len(other)} of the {len(made_by)} runs read from committed records were trained by other "
                     f"training code than this checkout's ({here}; {io.TRAINING_CODE_WORDS})"
                     + (f", {unknown} of them by code their records do not identify" if unknown else "")
                     + ": they stand by their hyperparameters; provenance.json lists them")
    return notes


def _file_hashes(sidecar: Path) -> dict[str, str]:
    """A dataset sidecar's files by name: their sha256 when the dataset was made."""
    return {name: f["sha256"] for name, f in json.loads(sidecar.read_text()).get("files", {}).items()}


def _cell_dir(cell: C.Cell) -> str:
    """'<method>/<dataset>/<variant>/seed<k>': the run's folder under runs/, as the other records nest it."""
    return cell.run_dir.removeprefix("runs/")


def write_run_rows(eval_path, final_evals: int, out) -> pd.DataFrame:
    """One finished run's tidy rows (its curve, with runs_frame's columns on every row), written atomically."""
    evals = load_evals([eval_path])
    summary = runs_frame(final_successes(evals, final_evals), [run_record(eval_path)])
    curve = run_curves(evals).rename(columns={"success": "success_at_step"})
    rows = curve.merge(summary, on=RUN_KEYS, how="left", validate="many_to_one")
    with io.atomic_path(Path(out)) as tmp:
        rows.to_csv(tmp, index=False, float_format=f"%.{SUCCESS_DECIMALS}f")
    return rows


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


def export(records: Records, cells: list[C.Cell], overwrite: bool = False) -> list[Path]:
    """Write the committed records of every finished run of `cells` under results/ (its rows, run.json,
    value analysis and value maps), of their datasets' sidecars and of their experts. Records that already
    stand are kept unless `overwrite`: a run trained again under the same hyperparameters (or a dataset
    collected again by the same seeded protocol, to the same bytes) would otherwise rewrite committed files
    with new timings. A dataset whose files differ from its record's is recorded anew.
    Returns the files written."""
    written = []

    def write(out: Path, make) -> None:
        make(out)
        written.append(out)

    final_evals = records.config["eval"]["final_evals"]
    for cell in cells:
        if not (records.eval_path(cell).exists() and records.run_json_path(cell).exists()):
            continue  # not finished (or not trained here)
        analysed = records.analysis_path(cell).exists()
        if records.stands(cell) and not overwrite:  # its value analysis may have finished after its rows
            if analysed and not records.committed_analysis(cell).exists():
                write(records.committed_analysis(cell), lambda out: _copy(records.analysis_path(cell), out))
            continue
        write(records.committed_rows(cell), lambda out: write_run_rows(records.eval_path(cell), final_evals, out))
        run = json.loads(records.run_json_path(cell).read_text())
        write(records.committed_run_json(cell), lambda out: io.save_json(out, portable_record(run, records.root)))
        if analysed:
            write(records.committed_analysis(cell), lambda out: _copy(records.analysis_path(cell), out))
        for made in sorted(records.value_map_path(cell, "*").parent.glob("task*.parquet")):
            task = made.stem.removeprefix("task")
            write(records.committed_value_map(cell, task), lambda out: _copy(made, out))
    for dataset in sorted({cell.dataset for cell in cells}):
        made, committed = records.sidecar_path(dataset), records.committed_sidecar(dataset)
        if made.exists() and (overwrite or not records.sidecar_records_made(dataset)):
            write(committed, lambda out: _copy(made, out))
    for kind in sorted({C.expert_kind(cell.dataset) for cell in cells} - {None}):
        made = records.expert_dir(kind)
        if (made / "gate.json").exists() and (overwrite or not records.expert_stands(kind)):
            from cgcivl.data.sac import expert_record

            write(records.committed_expert(kind), lambda out: io.save_json(out, expert_record(made)))
    return written


def _copy(source: Path, out: Path) -> None:
    io.save_bytes(out, source.read_bytes())


def check(records: Records, cells: list[C.Cell]) -> dict[str, list[str]]:
    """Each of `cells` by the state of its committed records: `standing` (its rows stand for it), `stale`
    (rows written under other hyperparameters than the config now gives it), `missing` (no rows); and
    `orphans`, committed copies of a run (run.json, analysis, value maps) whose rows do not stand; and
    `other_draw`, standing runs trained on another file than their dataset's sidecar records."""
    out = {"standing": [], "stale": [], "missing": [], "orphans": [], "other_draw": []}
    for cell in cells:
        name = _cell_dir(cell)
        if records.stands(cell):
            out["standing"].append(name)
            if records.trained_on_another_draw(cell):
                out["other_draw"].append(name)
            continue
        out["stale" if records.committed_rows(cell).exists() else "missing"].append(name)
        copies = [records.committed_run_json(cell), records.committed_analysis(cell),
                  *records.committed_value_map(cell, "*").parent.glob("task*.parquet")]
        out["orphans"] += [str(p) for p in copies if p.exists()]
    datasets = sorted({cell.dataset for cell in cells})
    out["stale"] += [str(records.committed_sidecar(d)) for d in datasets
                     if records.committed_sidecar(d).exists() and not records.sidecar_stands(d)]
    kinds = sorted({C.expert_kind(d) for d in datasets} - {None})
    out["stale"] += [str(records.committed_expert(k)) for k in kinds
                     if records.committed_expert(k).exists() and not records.expert_stands(k)]
    return out


def merged_config(paths) -> dict:
    """Config files merged as Snakemake merges several --configfile: each later file key by key into the
    earlier ones."""
    from snakemake.utils import update_config

    cfg = {}
    for path in paths:
        if not Path(path).exists():
            raise C.ConfigError(f"config file {path} does not exist")
        update_config(cfg, yaml.safe_load(Path(path).read_text()) or {})
    return cfg


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Export, or check, the committed records of a config's runs.")
    parser.add_argument("command", choices=["export", "check"])
    parser.add_argument("--configfile", nargs="+", required=True,
                        help="the config file, then any overlays, as given to snakemake")
    for key in ("method", "dataset", "variant"):
        parser.add_argument(f"--{key}", help=f"only the runs of this {key}")
    parser.add_argument("--seed", type=int, help="only the runs of this seed")
    parser.add_argument("--overwrite", action="store_true",
                        help="export: rewrite records that already stand (a run trained again, on purpose)")
    parser.add_argument("--into", type=Path,
                        help="records in this folder instead of paper_figs/<name>/ (e.g. re-runs kept apart)")
    args = parser.parse_args(argv)
    try:
        cfg = C.load(merged_config(args.configfile))
    except C.ConfigError as err:
        parser.error(str(err))
    wanted = {k: getattr(args, k) for k in RUN_KEYS if getattr(args, k) is not None}
    cells = [cell for cell in C.all_cells(cfg) if all(getattr(cell, k) == v for k, v in wanted.items())]
    records = Records(cfg, into=args.into)
    if args.command == "export":
        written = export(records, cells, args.overwrite)
        print("\n".join(str(p) for p in written) or "nothing to export: no finished run without standing records")
        return 0
    state = check(records, cells)
    print(f"{len(cells)} runs: {len(state['standing'])} with standing records, {len(state['missing'])} without, "
          f"{len(state['stale'])} stale records, {len(state['orphans'])} copies without standing rows")
    if state["other_draw"]:
        print(f"{len(state['other_draw'])} standing records trained on another draw of their dataset than its "
              "sidecar's (remove them to train them again on this one)")
    for kind in ("stale", "orphans", "other_draw"):
        for path in state[kind]:
            print(f"  {kind}: {path}")
    return 1 if state["stale"] or state["orphans"] or state["other_draw"] else 0


if __name__ == "__main__":
    sys.exit(main())
