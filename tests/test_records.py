"""Committed records (cgcivl.records): exported from a finished run, read in its place while they stand."""
import json

import pandas as pd
import pytest
import yaml

from cgcivl import config as C
from cgcivl import io
from cgcivl.records import Records, check, export, main, merged_config, portable_record, record_notes
from cgcivl.results import load_curves, load_finals

from conftest import REPO


def small_config(records=True, edit=lambda cfg: None) -> dict:
    """The smoke config cut to two QRL runs, reading committed records where `records`."""
    cfg = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    cfg.update(name="rec", methods=["qrl"], datasets=["pointmaze-medium-stitch-v0"], seeds=[0, 1],
               variants=["default"], report={"records": records})
    cfg.pop("figures")
    edit(cfg)
    return C.load(cfg)


def finished_run(records: Records, cell: C.Cell, successes=((250, 1), (500, 2))) -> None:
    """A run's files as rule train and value_analysis leave them: eval.parquet (2 tasks x 2 episodes per
    evaluation, `successes`: (step, episodes that succeed)), run.json with the cell's config hash and an absolute dataset path, and its analysis."""
    rows = [dict(method=cell.method, dataset=cell.dataset, variant=cell.variant, seed=cell.seed, step=step,
                 task_id=task, episode=ep, success=float(ep < won), episode_length=10)
            for step, won in successes for task in (1, 2) for ep in (0, 1)]
    io.save_parquet(records.eval_path(cell), pd.DataFrame(rows), {"cell": {"seed": cell.seed}})
    hp = C.resolve(records.config, cell)
    dataset = (records.results / "datasets" / f"{cell.dataset}.npz").resolve()
    io.save_json(records.run_json_path(cell), {
        "cell": {"method": cell.method, "dataset": cell.dataset, "variant": cell.variant, "seed": cell.seed},
        "hyperparameters": hp, "config_hash": C.config_hash(hp), "git_commit": "abc", "versions": {"jax": "0"},
        "machine": {"cpus": 2}, "wall_time_s": 9.0, "compile_time_s": 1.0, "train_time_s": 7.0,
        "eval_time_s": 1.0, "finished": "2026-01-01T00:00:00", "dataset_path": str(dataset)})
    io.save_bytes(records.analysis_path(cell), b"pair_class,value\nconnected,1.0\n")


def test_export_writes_a_finished_runs_records_and_reports_read_them_once_the_run_is_gone(tmp_path):
    records = Records(small_config(), root=tmp_path)
    done, untrained = C.Cell("qrl", "pointmaze-medium-stitch-v0", "default", 0), C.Cell(
        "qrl", "pointmaze-medium-stitch-v0", "default", 1)
    finished_run(records, done)
    io.save_bytes(records.value_map_path(done, 3), b"a value map")
    io.save_json(records.sidecar_path(done.dataset), {"protocol": C.dataset_protocol(
        records.config, done.dataset, str(records.results)), "wall_time_s": 3.0})
    assert records.rows(done) == records.eval_path(done)  # the run is here: reports read its own file

    written = export(records, [done, untrained])
    assert sorted(p.relative_to(records.figs).as_posix() for p in written) == [
        "analysis/qrl/pointmaze-medium-stitch-v0/default/seed0.csv",
        "datasets/pointmaze-medium-stitch-v0.npz.json",
        "runs/qrl/pointmaze-medium-stitch-v0/default/seed0.csv",
        "runs/qrl/pointmaze-medium-stitch-v0/default/seed0.json",
        "value_maps/qrl/pointmaze-medium-stitch-v0/default/seed0/task3.parquet"]
    committed = json.loads(records.committed_run_json(done).read_text())
    assert committed["dataset_path"] == "results/rec/datasets/pointmaze-medium-stitch-v0.npz"
    assert str(tmp_path) not in records.committed_run_json(done).read_text()
    # The rows read as the Parquet does: the same curve (50%, then 100%), the same final success.
    rows, evals = records.committed_rows(done), records.eval_path(done)
    pd.testing.assert_frame_equal(load_curves([rows]), load_curves([evals]), atol=1e-4)
    assert load_curves([rows]).success.tolist() == pytest.approx([50.0, 100.0])
    assert records.config["eval"]["final_evals"] == 1 and load_finals([rows], 1).success.tolist() == [100.0]
    assert export(records, [done]) == []  # standing records are kept: a run trained again changes nothing
    records.committed_analysis(done).unlink()  # exported before its value analysis had finished
    assert export(records, [done]) == [records.committed_analysis(done)]  # the analysis follows on its own
    assert len(export(records, [done], overwrite=True)) == 5

    for path in (records.results / "runs", records.results / "analysis", records.results / "value_maps",
                 records.results / "datasets"):
        for made in sorted(path.rglob("*"), reverse=True):
            made.unlink() if made.is_file() else made.rmdir()
    assert records.rows(done) == rows and records.run_json(done) == records.committed_run_json(done)
    assert records.analysis(done) == records.committed_analysis(done)
    assert records.value_map(done, 3) == records.committed_value_map(done, 3)
    assert records.value_map(done, 4) == records.value_map_path(done, 4)  # no map committed: made (trained)
    assert records.sidecar(done.dataset) == records.committed_sidecar(done.dataset)
    assert records.rows(untrained) == records.eval_path(untrained)  # no records: trained
    assert check(records, [done, untrained]) == {"standing": ["qrl/pointmaze-medium-stitch-v0/default/seed0"],
                                                  "stale": [], "missing": ["qrl/pointmaze-medium-stitch-v0/default/seed1"],
                                                  "orphans": [], "other_draw": []}
    # Without report.records the same records are not read: every report reads results/.
    plain = Records(small_config(records=False), root=tmp_path)
    assert plain.rows(done) == plain.eval_path(done) and plain.sidecar(done.dataset) == plain.sidecar_path(done.dataset)


def test_records_of_other_hyperparameters_or_protocols_stand_for_nothing(tmp_path):
    records = Records(small_config(), root=tmp_path)
    cell = C.Cell("qrl", "pointmaze-medium-stitch-v0", "default", 0)
    finished_run(records, cell)
    io.save_json(records.sidecar_path(cell.dataset), {"protocol": C.dataset_protocol(
        records.config, cell.dataset, str(records.results))})
    export(records, [cell])
    (records.results / "runs").rename(tmp_path / "gone")
    records.sidecar_path(cell.dataset).unlink()
    def edit(cfg):
        cfg["overrides"]["qrl"] = {"lr": 1e-3}
        cfg["data"]["seed"] = 7

    changed = small_config(edit=edit)
    stale = Records(changed, root=tmp_path)
    assert not stale.stands(cell) and stale.rows(cell) == stale.eval_path(cell)  # trained again
    assert stale.run_json(cell) == stale.run_json_path(cell) and stale.analysis(cell) == stale.analysis_path(cell)
    assert stale.sidecar(cell.dataset) == stale.sidecar_path(cell.dataset)  # collected again
    state = check(stale, [cell])
    assert state["stale"] == ["qrl/pointmaze-medium-stitch-v0/default/seed0",
                              str(stale.committed_sidecar(cell.dataset))]
    assert state["orphans"] == [str(stale.committed_run_json(cell)), str(stale.committed_analysis(cell))]
    assert export(stale, [cell]) == []  # nothing finished under results/ to export


def test_check_flags_standing_records_trained_on_another_draw_of_their_dataset(tmp_path):
    # One protocol collected on two kinds of CPU gives two files: a row must not mix runs of both.
    records = Records(small_config(), root=tmp_path)
    old, new, unnamed = (C.Cell("qrl", "pointmaze-medium-stitch-v0", "default", s) for s in (0, 1, 2))
    protocol = C.dataset_protocol(records.config, old.dataset, str(records.results))
    sidecar = lambda sha: {"protocol": protocol, "files": {f"{old.dataset}.npz": {"sha256": sha}}}  # noqa: E731
    for cell, sha in ((old, "aaa"), (new, "bbb"), (unnamed, None)):
        finished_run(records, cell)
        run = json.loads(records.run_json_path(cell).read_text())
        if sha is not None:
            io.save_json(records.run_json_path(cell), {**run, "dataset_sha256": sha})
    io.save_json(records.sidecar_path(old.dataset), sidecar("bbb"))
    export(records, [old, new, unnamed])
    assert check(records, [old, new, unnamed])["other_draw"] == ["qrl/pointmaze-medium-stitch-v0/default/seed0"]
    # Collected again here to the first draw's bytes: the sidecar reports read is the one made here.
    io.save_json(records.sidecar_path(old.dataset), sidecar("aaa"))
    assert check(records, [old, new, unnamed])["other_draw"] == ["qrl/pointmaze-medium-stitch-v0/default/seed1"]


def test_a_committed_run_record_names_its_dataset_within_the_checkout_not_on_this_machine(tmp_path):
    root = tmp_path / "checkout"
    inside = root / "results" / "default" / "datasets" / "pointmaze-large-navigate-v0.npz"
    run = {"cell": {"seed": 0}, "dataset_path": str(inside), "wall_time_s": 1.5}
    assert portable_record(run, root) == {**run, "dataset_path": "results/default/datasets/pointmaze-large-navigate-v0.npz"}
    assert portable_record(run, root)["cell"] is run["cell"] and run["dataset_path"] == str(inside)  # not mutated
    elsewhere = {**run, "dataset_path": str(tmp_path / "scratch" / "d.npz")}
    assert portable_record(elsewhere, root)["dataset_path"] == "d.npz"
    relative = {**run, "dataset_path": "results/x.npz"}
    assert portable_record(relative, root) == relative


def test_config_files_merge_as_snakemake_merges_them_and_bad_ones_are_named(tmp_path, capsys):
    merged = merged_config([REPO / "config" / "config.yaml", REPO / "config" / "records.yaml"])
    default = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    assert merged["report"] == {**default["report"], "records": True} and merged["name"] == default["name"]
    with pytest.raises(SystemExit):
        main(["check", "--configfile", str(tmp_path / "absent.yaml")])
    assert "absent.yaml does not exist" in capsys.readouterr().err


def test_a_dataset_collected_again_to_other_bytes_replaces_its_record_and_to_the_same_bytes_does_not(tmp_path):
    """The same seeded protocol gives other bytes on another kind of CPU: the runs trained on the new file
    must not sit beside a record of the old one. The same bytes again (new timings) keep the record."""
    records = Records(small_config(), root=tmp_path)
    cell = C.Cell("qrl", "pointmaze-medium-stitch-v0", "default", 0)
    finished_run(records, cell)
    protocol = C.dataset_protocol(records.config, cell.dataset, str(records.results))

    def collected(sha: str, wall: float) -> None:
        io.save_json(records.sidecar_path(cell.dataset), {"protocol": protocol, "wall_time_s": wall, "files": {
            f"{cell.dataset}.npz": {"sha256": sha}, f"{cell.dataset}-val.npz": {"sha256": "v" + sha}}})

    collected("aaa", 3.0)
    export(records, [cell])
    committed = records.committed_sidecar(cell.dataset)
    collected("aaa", 4.0)  # the same file, collected again
    assert str(committed) not in map(str, export(records, [cell]))
    assert json.loads(committed.read_text())["wall_time_s"] == 3.0
    collected("bbb", 5.0)  # other bytes
    assert str(committed) in map(str, export(records, [cell]))
    assert json.loads(committed.read_text())["files"][f"{cell.dataset}.npz"]["sha256"] == "bbb"


def test_a_record_cut_short_or_unreadable_does_not_stand_and_is_named_with_its_reason(tmp_path):
    records = Records(small_config(), root=tmp_path)
    cell = C.Cell("qrl", "pointmaze-medium-stitch-v0", "default", 0)
    finished_run(records, cell, successes=((250, 1), (500, 2)))
    export(records, [cell])
    rows = records.committed_rows(cell)
    assert records.stands(cell) and records.why_not_standing(cell) is None
    full = rows.read_text()
    rows.write_text(full.splitlines()[0] + "\n" + full.splitlines()[1] + "\n")  # the first evaluation only
    assert not records.stands(cell)
    assert records.why_not_standing(cell) == "cut short (rows end at step 250 of 500)"
    rows.write_text(full[: len(full) // 3].rsplit(",", 1)[0] + ',"unfinished\n')
    assert records.why_not_standing(cell).startswith("unreadable (")
    rows.write_text(full.replace(C.config_hash(C.resolve(records.config, cell)), "0123456789abcdef"))
    assert records.why_not_standing(cell).startswith("made under other hyperparameters (config hash 0123456789abcdef")
    notes = record_notes(records, [cell])
    assert len(notes) == 1 and str(rows) in notes[0] and "its run is planned" in notes[0]
    rows.write_text(full)
    assert records.stands(cell) and record_notes(records, [cell]) == [
        "1 of the 1 runs read from committed records were trained by other training code than this checkout's "
        f"({io.code_fingerprint()}; {io.TRAINING_CODE_WORDS}), 1 of them by code their records do not "
        "identify: they stand by their hyperparameters; provenance.json lists them"]  # its commit "abc" is unknown


def test_the_training_code_of_a_record_is_its_own_or_its_clean_commits(tmp_path):
    """A run's training code: the fingerprint its run.json records, else that of its commit's files (git),
    which equals the working tree's fingerprint where the tree holds that commit's files."""
    import subprocess

    repo = tmp_path / "repo"
    (repo / "cgcivl" / "agents").mkdir(parents=True)
    (repo / "cgcivl" / "agents" / "a.py").write_text("x = 1\n")
    (repo / "cgcivl" / "report.py").write_text("not training code\n")
    git = lambda *a: subprocess.run(["git", "-C", str(repo), *a], check=True, capture_output=True, text=True).stdout  # noqa: E731
    git("init", "-q")
    git("add", ".")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "one")
    first = git("rev-parse", "HEAD").strip()
    here = io.code_fingerprint(root=repo)
    assert io.code_fingerprint_at(first, root=repo) == here
    (repo / "cgcivl" / "report.py").write_text("changed, but not training code\n")
    assert io.code_fingerprint(root=repo) == here
    (repo / "cgcivl" / "agents" / "a.py").write_text("x = 2\n")
    assert io.code_fingerprint(root=repo) != here
    assert io.made_by_code({"git_commit": first}, root=repo) == here
    assert io.made_by_code({"git_commit": first + "-dirty"}, root=repo) is None
    assert io.made_by_code({"git_commit": first, "training_code": "f00"}, root=repo) == "f00"
    assert io.made_by_code({"git_commit": "0" * 40}, root=repo) is None  # not a commit git knows
