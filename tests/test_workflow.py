"""The Snakemake workflow end to end at smoke scale, in a copy of the repository's tracked files."""
import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from conftest import REPO

SNAKEMAKE = [sys.executable, "-m", "snakemake"]
# What the workflow reads from a clone (the default config's report.previous included).
TRACKED = ["Snakefile", "config", "workflow", "paper_figs/default/before-fix",
           "paper_figs/scale_or_reading/runs"]  # the screen records a confirmation reads


def copy_tracked(root: Path) -> Path:
    """`root` holding the workflow's tracked files, as a fresh clone has them."""
    root.mkdir(exist_ok=True)
    for name in TRACKED:
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (shutil.copytree if (REPO / name).is_dir() else shutil.copy)(REPO / name, root / name)
    return root


def killable_config(name: str) -> dict:
    """Smoke settings shrunk to one GCIVL cell (one dataset, seed 0) that trains 2,000 steps with an
    evaluation, so a checkpoint, at 1,000: a run to kill mid-way and resume."""
    cfg = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    cfg.update(name=name, methods=["gcivl"], datasets=["pointmaze-medium-navigate-v0"], seeds=[0],
               variants=["default"])
    cfg.pop("figures")
    cfg["overrides"]["all"]["train_steps"] = 2000
    cfg["run"].update(eval_interval=1000, log_interval=250)
    return cfg


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return copy_tracked(tmp_path_factory.mktemp("wf"))


def snakemake(workdir, *args, check=True, timeout=1200):
    # A bound, so that a hung job (e.g. workers that never start) fails the test instead of blocking CI; on
    # timeout the whole process group goes (Snakemake and its jobs), so no orphaned job trains on.
    with subprocess.Popen([*SNAKEMAKE, *args], cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True, start_new_session=True) as child:
        try:
            stdout, stderr = child.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(child.pid, signal.SIGKILL)
            child.communicate()
            raise
    proc = subprocess.CompletedProcess(child.args, child.returncode, stdout, stderr)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-5000:]}")
    return proc


@pytest.mark.parametrize("configfile", [None, "config/smoke.yaml", "config/paper.yaml"])
def test_dry_run_with_every_config(workdir, configfile):
    args = ["-n", "--cores", "2", "table1"] + (["--configfile", configfile] if configfile else [])
    out = snakemake(workdir, *args).stdout
    name = yaml.safe_load((REPO / (configfile or "config/config.yaml")).read_text())["name"]
    assert f"paper_figs/{name}/table1.md" in out and f"paper_figs/{name}/table1_claims.md" in out
    if configfile == "config/paper.yaml":
        assert re.search(r"^train\s+1512$", out, re.M)  # 7 methods x 27 datasets x 8 seeds
    if configfile is None:
        # --config alone lands on top of the default config (it does not replace it)
        one_seed = snakemake(workdir, "-n", "--cores", "2", "--config", "restrict={seeds: [0]}", "--", "table1").stdout
        assert re.search(r"^train\s+42$", one_seed, re.M)  # 7 methods x 6 pointmaze datasets x 1 seed


def test_long_scale_plans_its_row_curves_and_value_analysis(workdir):
    out = snakemake(workdir, "-n", "--cores", "2", "all", "--configfile", "config/long.yaml").stdout
    for job, count in (("train", 12), ("curves", 1), ("value_analysis", 4), ("section3_report", 1), ("table1", 1),
                       ("reproduction", 1)):
        assert re.search(rf"^{job}\s+{count}$", out, re.M), job
    assert "results/long/runs/cgcivl/pointmaze-large-stitch-v0/default/seed2/eval.parquet" in out


def test_families_scale_plans_the_expert_and_four_datasets(workdir):
    out = snakemake(workdir, "-n", "--cores", "2", "all", "--configfile", "config/families.yaml").stdout
    for job, count in (("expert", 1), ("expert_gate", 1), ("dataset", 4), ("train", 84), ("curves", 1),
                       ("reproduction", 1)):
        assert re.search(rf"^{job}\s+{count}$", out, re.M), job
    reads = re.search(r"^rule reproduction:\n    input: (.*)$", out, re.M).group(1).split(", ")
    assert "results/families/experts/ant/expert.json" in reads  # no committed record here: the expert's own


def test_the_scale_or_reading_screen_plans_its_cells_and_reads_them_by_its_rule(workdir):
    """65 runs (readings at 200k, scale cells at 75k, the paper size on seed 6 for CGCIVL and QRL only), each
    analysed; the screen reads them all. Runs whose records are committed are not planned again."""
    out = snakemake(workdir, "-n", "--cores", "2", "screen", "--configfile", "config/scale_or_reading.yaml").stdout
    jobs = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", out, re.M)}
    assert jobs["screen"] == 1 and jobs.get("train", 0) <= 65 and jobs.get("train", 0) == jobs.get("value_analysis", 0)
    assert "runs/cgcivl/pointmaze-large-stitch-v0/size-f/seed7/" not in out  # the paper size: seed 6 only
    assert "runs/hiql/pointmaze-large-stitch-v0/size-f/" not in out  # and not HIQL's (over 10 h a run)


def test_a_confirmation_overlay_plans_the_reading_and_its_baseline_on_five_held_out_rows(workdir, tmp_path):
    """An overlay on the screen's config (its named variants, steps and evaluation) puts the reading and the
    baseline on five held-out rows: 30 runs, each analysed, one confirmation."""
    overlay = tmp_path / "confirm.yaml"
    overlay.write_text(yaml.safe_dump({
        "name": "confirm_test", "methods": ["cgcivl"], "variants": ["default", "r2-tight"],
        "datasets": ["pointmaze-medium-navigate-v0", "pointmaze-large-navigate-v0", "pointmaze-giant-navigate-v0",
                     "pointmaze-medium-stitch-v0", "pointmaze-giant-stitch-v0"],
        "confirmation": {"screen_records": str(tmp_path / "screen"), "screen_dataset": "pointmaze-large-stitch-v0",
                         "readings": ["r2-tight"], "need": 4}}))
    for variant in ("default", "r2-tight"):  # the screen's committed records (read when the rule runs, not here)
        for seed in (6, 7, 8):
            record = tmp_path / "screen" / "runs" / "cgcivl" / "pointmaze-large-stitch-v0" / variant / f"seed{seed}.csv"
            record.parent.mkdir(parents=True, exist_ok=True)
            record.touch()
    jobs = dry_run_jobs(workdir, "confirmation", "--configfile", "config/scale_or_reading.yaml", str(overlay))
    assert {k: jobs.get(k) for k in ("train", "value_analysis", "pair_truth", "confirmation")} == {
        "train": 30, "value_analysis": 30, "pair_truth": 5, "confirmation": 1}
    assert "runs/cgcivl/pointmaze-giant-stitch-v0/r2-tight/seed8/" in jobs["_out"]
    assert "screen/runs/cgcivl/pointmaze-large-stitch-v0/r2-tight/seed8.csv" in jobs["_out"]
    held_in = yaml.safe_load(overlay.read_text())
    held_in["datasets"].append("pointmaze-large-stitch-v0")
    overlay.write_text(yaml.safe_dump(held_in))
    refused = snakemake(workdir, "-n", "confirmation", "--configfile", "config/scale_or_reading.yaml", str(overlay),
                        check=False)
    assert refused.returncode != 0 and "the screen's dataset 'pointmaze-large-stitch-v0' is among the rows" in (
        refused.stdout + refused.stderr)


def dry_run_jobs(root, *args) -> dict[str, int]:
    """The job counts of a dry run."""
    out = snakemake(root, "-n", "--cores", "2", *args).stdout
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", out, re.M)} | {"_out": out}


def test_committed_records_stand_for_runs_datasets_and_experts_no_longer_here(tmp_path):
    """A config with report.records renders from the records `python -m cgcivl.records export` commits: a
    run, dataset or expert with standing records is not trained or collected again; one whose records were
    made under other settings (or that has none) is, and its stale records are read by nothing."""
    from cgcivl import config as C
    from cgcivl.records import Records

    root = copy_tracked(tmp_path / "clone")
    cfg = C.load(REPO / "config" / "long.yaml")
    records = Records(cfg, root=root)
    dataset = "pointmaze-large-stitch-v0"
    for method, seed, config_hash in (("gcivl", 0, None), ("gcivl", 1, None), ("qrl", 0, "stale")):
        cell = C.Cell(method, dataset, "default", seed)
        rows = pd.DataFrame({"method": method, "dataset": dataset, "variant": "default", "seed": seed,
                             "step": [800_000, 900_000, 1_000_000], "success_at_step": [10.0, 20.0, 30.0],
                             "success": 20.0, "config_hash": config_hash or C.config_hash(C.resolve(cfg, cell))})
        records.committed_rows(cell).parent.mkdir(parents=True, exist_ok=True)
        rows.to_csv(records.committed_rows(cell), index=False)
        records.committed_run_json(cell).write_text("{}")  # exported beside the rows; rule provenance reads it
        if seed == 0:  # a report seed: its value analysis is read too (without it, its run is trained for it)
            records.committed_analysis(cell).parent.mkdir(parents=True, exist_ok=True)
            records.committed_analysis(cell).write_text("a committed analysis")
    protocol = C.dataset_protocol(cfg, dataset, "results/long")
    io_json = records.committed_sidecar(dataset)
    io_json.parent.mkdir(parents=True)
    io_json.write_text(json.dumps({"protocol": protocol, "wall_time_s": 1.0}))
    for path in records.figs.rglob("*.*"):
        os.utime(path, (0, 0))  # older than the workflow's files, as a checkout may leave them
    jobs = dry_run_jobs(root, "table1", "curves", "reproduction", "--configfile", "config/long.yaml")
    assert jobs["train"] == 10  # the two standing runs are not trained
    assert "runs/gcivl/pointmaze-large-stitch-v0/default/seed0/" not in jobs["_out"]
    assert "results/long/runs/qrl/pointmaze-large-stitch-v0/default/seed0/eval.parquet" in jobs["_out"]  # stale
    reads = re.search(r"^rule reproduction:\n    input: (.*)$", jobs["_out"], re.M).group(1).split(", ")
    assert str(io_json.relative_to(root)) in reads  # the standing sidecar, not results/
    # The dataset is collected for the ten runs to train: its sidecar under results/ is made then, and read.
    assert jobs["dataset"] == 1
    check = subprocess.run([sys.executable, "-m", "cgcivl.records", "check", "--configfile", "config/long.yaml"],
                           cwd=root, capture_output=True, text=True)
    assert check.returncode == 1 and "12 runs: 2 with standing records, 9 without, 1 stale" in check.stdout
    assert "stale: qrl/pointmaze-large-stitch-v0/default/seed0" in check.stdout
    # Another protocol: the sidecar stands for nothing (the dataset's own is read, after its collection).
    io_json.write_text(json.dumps({"protocol": {**protocol, "seed": protocol["seed"] + 1}}))
    reads = re.search(r"^rule reproduction:\n    input: (.*)$",
                      dry_run_jobs(root, "reproduction", "--configfile", "config/long.yaml")["_out"], re.M)
    assert f"results/long/datasets/{dataset}.npz.json" in reads.group(1).split(", ")


def test_committed_value_maps_and_expert_records_stand_while_their_run_or_settings_do(tmp_path):
    # Fig. 3's value maps need the runs' parameters, which do not outlive the machine: a run whose rows and
    # map are committed is not trained for fig3; one with rows but no map is. The records overlay turns this on.
    from cgcivl import config as C
    from cgcivl.records import Records

    root = copy_tracked(tmp_path / "clone")
    cfg = C.load(REPO / "config" / "config.yaml")
    records = Records(cfg, root=root)
    task = C.figure_spec(cfg, "fig3")["task"]
    mapped, unmapped = C.figure_runs(cfg, "fig3")
    for cell in (mapped, unmapped):
        records.committed_rows(cell).parent.mkdir(parents=True, exist_ok=True)
        hp = C.resolve(cfg, cell)  # rows that stand: the cell's last step, its config hash
        records.committed_rows(cell).write_text(
            pd.DataFrame({"step": [hp["train_steps"]], "config_hash": [C.config_hash(hp)]}).to_csv(index=False))
    records.committed_value_map(mapped, task).parent.mkdir(parents=True)
    records.committed_value_map(mapped, task).write_text("a committed map")
    for path in records.figs.rglob("*.*"):
        os.utime(path, (0, 0))
    overlaid = dry_run_jobs(root, "fig3", "--configfile", "config/config.yaml", "config/records.yaml")
    assert overlaid["train"] == 1 and overlaid["value_map"] == 1
    assert f"{mapped.run_dir}/params.msgpack" not in overlaid["_out"]
    assert dry_run_jobs(root, "fig3", "--configfile", "config/config.yaml")["train"] == 2  # no overlay: trains

    families = C.load(REPO / "config" / "families.yaml")
    expert = Records(families, root=root).committed_expert("ant")
    expert.parent.mkdir(parents=True, exist_ok=True)
    expert.write_text(json.dumps({"kind": "ant", "hyperparameters": C.expert_train_hp(families, "ant")}))
    os.utime(expert, (0, 0))
    def expert_read():  # what rule reproduction reads of the expert (it is trained for the datasets anyway)
        out = dry_run_jobs(root, "reproduction", "--configfile", "config/families.yaml")["_out"]
        reads = re.search(r"^rule reproduction:\n    input: (.*)$", out, re.M).group(1).split(", ")
        return [path for path in reads if "experts" in path]

    assert expert_read() == [str(expert.relative_to(root))]
    expert.write_text(json.dumps({"kind": "ant", "hyperparameters": {**C.expert_train_hp(families, "ant"),
                                                                     "train_steps": 10}}))
    assert expert_read() == ["results/families/experts/ant/expert.json"]  # other settings: the one trained now


def test_bad_config_stops_before_any_job(workdir):
    bad = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    bad["seeds"] = []
    bad["methods"] = ["gcivl", "dqn"]
    (workdir / "bad.yaml").write_text(yaml.safe_dump(bad))
    proc = snakemake(workdir, "--cores", "2", "table1", "--configfile", "bad.yaml", check=False)
    assert proc.returncode != 0
    text = proc.stdout + proc.stderr
    assert "'dqn' is not one of" in text
    assert not (workdir / "results" / "smoke").exists()


def test_smoke_workflow_end_to_end(workdir):
    # ~7 minutes on 2 idle cores; the bound leaves room for a machine busy with other work
    snakemake(workdir, "--cores", "2", "all", "--configfile", "config/smoke.yaml", timeout=2700)
    figs = workdir / "paper_figs" / "smoke"
    for fig in ("fig1", "fig3", "fig4", "fig5", "fig6", "curves"):
        for ext in ("png", "pdf"):
            assert (figs / f"{fig}.{ext}").stat().st_size > 10_000, f"{fig}.{ext}"
    curves = pd.read_csv(figs / "curves.csv")
    assert set(curves.method) == {"gcbc", "gcivl", "gciql", "qrl", "crl", "hiql", "cgcivl"}
    assert set(curves.step) == {250, 500} and set(curves.variant) == {"default"}
    iqm = pd.read_csv(figs / "table1_iqm.csv")
    assert (iqm.n_runs == 4).all() and iqm.iqm.between(0, 100).all()
    table = pd.read_csv(figs / "table1.csv")
    ran = table[table.status == "run"]
    assert set(ran.method) == {"gcbc", "gcivl", "gciql", "qrl", "crl", "hiql", "cgcivl"}
    assert set(ran.dataset) == {"pointmaze-medium-navigate-v0", "pointmaze-medium-stitch-v0"}
    assert (ran.n_seeds == 2).all() and ran.success_mean.between(0, 100).all()
    assert ran.paper_mean.notna().all()
    md = (figs / "table1.md").read_text()  # the rows not run left out, named in one line; the scale stated
    assert "Not run here: 25 datasets of the paper's" in md and "smoke scale: 7 methods, 2 datasets" in md
    runs = pd.read_csv(figs / "runs.csv")  # every run the tables and figures read, with its provenance
    assert len(runs) == len(set(map(tuple, runs[["method", "dataset", "variant", "seed"]].values)))
    assert {"nohf", "noqd", "default"} <= set(runs.variant) and runs.success.between(0, 100).all()
    provenance = json.loads((figs / "provenance.json").read_text())
    assert provenance["runs"] == len(runs) and provenance["config"]["name"] == "smoke"
    assert len(provenance["git_commits"]) == 1 and provenance["versions"][0]["jax"]
    claims = pd.read_csv(figs / "table1_claims.csv")
    assert set(claims.baseline) == {"gcbc", "gcivl", "gciql", "qrl", "crl", "hiql"}
    assert set(claims.scope) == {"pointmaze-medium-navigate-v0", "pointmaze-medium-stitch-v0", "all rows"}
    assert claims.probability.between(0, 1).all() and (claims.ci_low <= claims.ci_high).all()
    profile = pd.read_csv(figs / "performance_profile.csv")
    assert set(profile.method) == set(claims.baseline) | {"cgcivl"} and (profile.n_runs == 4).all()
    cited = (figs / "reproduction_tables.md").read_text()  # what REPRODUCTION.md cites, rendered
    for section in ("Table 1, the paper beside", "Orderings per row", "Learning curves", "Fig. 1", "Fig. 4",
                    "Fig. 5", "Fig. 6", "Wall time per phase"):
        assert f"## {section}" in cited, section
    assert "| dataset collection | 2 |" in cited and "| training | 41 |" in cited  # every job's own timing
    table1_rows = [line for line in (figs / "table1.md").read_text().splitlines() if "medium-stitch" in line]
    assert table1_rows and all(line in cited for line in table1_rows)  # the same cells as table1.md

    # Snakemake's report of the run: one page holding Table 1, the claims and every figure.
    snakemake(workdir, "--report", "paper_figs/smoke/report.html", "--configfile", "config/smoke.yaml")
    items = report_items(figs / "report.html")
    expected = [f"{name}.png" for name in ("fig1", "fig3", "fig4", "fig5", "fig6", "curves", "performance_profile")]
    expected += ["table1.md", "table1.csv", "table1.tex", "table1_iqm.csv", "table1_claims.md", "runs.csv",
                 "provenance.json", "curves.csv", "reproduction_tables.md"]
    for name in expected:  # the report names each item by its file name
        assert name in items, f"{name} is not in the report ({sorted(items)})"
        assert "smoke scale" in items[name]["caption"], name
    assert items["fig4.png"]["mime_type"] == "image/png" and items["table1.md"]["mime_type"] == "text/markdown"

    run_dir = workdir / "results" / "smoke" / "runs" / "gcivl" / "pointmaze-medium-stitch-v0" / "default" / "seed1"
    evals = pd.read_parquet(run_dir / "eval.parquet")
    assert len(evals) == 2 * 5 * 2  # evaluations x tasks x episodes
    assert evals.episode_length.max() <= 200 and (evals.episode_length == 200).any()  # eval.max_episode_steps
    assert sorted(evals.step.unique()) == [250, 500]
    assert set(evals.columns) >= {"method", "dataset", "variant", "seed", "step", "task_id", "episode",
                                  "success", "episode_length"}
    run = json.loads((run_dir / "run.json").read_text())
    assert run["cell"]["seed"] == 1 and run["hyperparameters"]["batch_size"] == 256
    assert "git_commit" in run and run["versions"]["jax"]
    train = pd.read_parquet(run_dir / "train.parquet")
    assert list(train.step) == [250, 500] and train.value_loss.notna().all()

    for variant in ("nohf", "noqd"):
        assert (workdir / "results" / "smoke" / "runs" / "cgcivl" / "pointmaze-medium-navigate-v0" / variant / "seed0" / "eval.parquet").exists()

    # The Section 3 analysis runs on a finished run.
    cg = workdir / "results" / "smoke" / "runs" / "cgcivl" / "pointmaze-medium-stitch-v0" / "default" / "seed0"
    out = subprocess.run([sys.executable, "-m", "cgcivl.analysis.pairs", "--run", str(cg), "--sources", "20",
                          "--out", str(workdir / "sec3.csv")], capture_output=True, text=True, cwd=REPO)
    assert out.returncode == 0, out.stderr
    summary = pd.read_csv(workdir / "sec3.csv")
    assert set(summary.value) == {"V_theta_v", "V_theta_d"} and "unconnected" in set(summary.pair_class)

    # Same config and seed again: byte-identical Parquet, the update now loaded from the compile cache.
    assert any((workdir / "results" / "smoke" / "jax_cache").iterdir())
    first = (run_dir / "eval.parquet").read_bytes(), (run_dir / "train.parquet").read_bytes()
    finished = run["finished"], run["wall_time_s"]
    snakemake(workdir, "--cores", "2", "--configfile", "config/smoke.yaml", "--forcerun", "train",
              "--allowed-rules", "train", "--", str(run_dir.relative_to(workdir) / "eval.parquet"))
    rerun = json.loads((run_dir / "run.json").read_text())
    assert (rerun["finished"], rerun["wall_time_s"]) != finished  # it did train again
    assert ((run_dir / "eval.parquet").read_bytes(), (run_dir / "train.parquet").read_bytes()) == first

    # The runs' records exported, then results/ gone: Table 1 renders from the records, the same table.
    exported = subprocess.run([sys.executable, "-m", "cgcivl.records", "export", "--configfile", "config/smoke.yaml"],
                              cwd=workdir, capture_output=True, text=True)
    assert exported.returncode == 0, exported.stderr
    one_run = pd.read_csv(figs / "runs" / "qrl" / "pointmaze-medium-stitch-v0" / "default" / "seed1.csv")
    assert one_run.step.tolist() == [250, 500] and one_run.success.nunique() == 1
    before = (figs / "table1.csv").read_bytes()
    (workdir / "results" / "smoke" / "runs").rename(workdir / "results" / "smoke" / "runs-gone")
    rendered = snakemake(workdir, "--cores", "2", "table1", "--forcerun", "table1",
                         "--configfile", "config/smoke.yaml", "config/records.yaml")
    log = rendered.stdout + rendered.stderr
    assert "rule table1" in log and "rule train" not in log and (figs / "table1.csv").read_bytes() == before
    (workdir / "results" / "smoke" / "runs-gone").rename(workdir / "results" / "smoke" / "runs")


def report_items(html_path) -> dict:
    """The result items embedded in a Snakemake report page: {path: {caption, mime_type, ...}}."""
    html = Path(html_path).read_text()
    items = {}
    for match in re.finditer(r'"name": "([^"]+)", "filename": "[^"]*", "labels": .*?"caption": "((?:[^"\\]|\\.)*)", '
                             r'"mime_type": "([^"]+)"', html):
        items[match.group(1)] = {"caption": json.loads(f'"{match.group(2)}"'), "mime_type": match.group(3)}
    return items


def test_expert_gate_decides_whether_an_ant_maze_is_collected(workdir):
    cfg = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    cfg.update(name="antchain", datasets=["antmaze-medium-stitch-v0"], methods=["gcbc"], variants=["default"])
    cfg["data"]["episode_scale"] = 0.0004  # 2 training episodes of 201 steps
    tiny = {"train_steps": 100, "seed_steps": 50, "log_interval": 50, "actor_hidden_dims": [16, 16],
            "critic_hidden_dims": [16, 16], "gate": {"directions": 2, "steps": 20}}
    data = "results/antchain/datasets/antmaze-medium-stitch-v0.npz"

    cfg["experts"] = {"ant": tiny}  # the real threshold: an untrained expert cannot pass it
    (workdir / "antchain.yaml").write_text(yaml.safe_dump(cfg))
    proc = snakemake(workdir, "--cores", "2", "--configfile", "antchain.yaml", "--", data, check=False)
    assert proc.returncode != 0
    assert "fails the direction gate" in proc.stdout + proc.stderr
    expert = workdir / "results" / "antchain" / "experts" / "ant"
    assert (expert / "params.msgpack").exists() and (expert / "curve.parquet").exists()
    assert not (expert / "gate.json").exists() and not (workdir / data).exists()

    # A gate any policy passes: the expert is used, but the dataset's own check (cgcivl.data.check) finds
    # that the ant never leaves its cell in OGBench's 201-step stitch episodes, and writes nothing.
    cfg["experts"]["ant"]["gate"]["min_speed"] = -100.0
    (workdir / "antchain.yaml").write_text(yaml.safe_dump(cfg))
    proc = snakemake(workdir, "--cores", "2", "--configfile", "antchain.yaml", "--", data, check=False)
    assert proc.returncode != 0 and "something moves in only" in proc.stdout + proc.stderr
    assert not (workdir / data).exists()

    cfg["experts"]["ant"]["gate"]["smoke"] = True  # a smoke gate: recorded, passed, not gated on movement
    (workdir / "antchain.yaml").write_text(yaml.safe_dump(cfg))
    snakemake(workdir, "--cores", "2", "--configfile", "antchain.yaml", "--", data)
    sidecar = json.loads((workdir / (data + ".json")).read_text())
    assert sidecar["expert"]["kind"] == "ant" and sidecar["expert"]["gate"]["passed"]


def recovery_commands() -> list[list[str]]:
    """workflow/README.md's "If a run was killed" commands, as written."""
    section = (REPO / "workflow" / "README.md").read_text().split("## If a run was killed", 1)[1].split("\n## ", 1)[0]
    block = re.search(r"```bash\n(.*?)```", section, re.S).group(1)
    return [shlex.split(line) for line in block.splitlines() if line.strip()]


def _kill_when(cmd, cwd, ready, env, what, timeout=900):
    """Start `cmd` in a process group of its own, wait until `ready()`, then SIGKILL the whole group."""
    import time

    proc = subprocess.Popen(cmd, cwd=cwd, env=env, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    deadline = time.time() + timeout
    while not ready():
        if proc.poll() is not None:
            raise AssertionError(f"{what}: the run ended before the kill ({proc.stderr.read().decode()[-3000:]})")
        assert time.time() < deadline, f"{what}: not reached in {timeout} s"
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()


def test_hard_kills_then_readme_recovery_give_an_uninterrupted_runs_files(workdir, tmp_path):
    """Kill -9 of the whole Snakemake process group while the dataset is written, mid-training, while the
    run's Parquet is written and while Table 1 is written; after each, workflow/README.md's two recovery
    commands as written (the config swapped for this test's). The files equal an uninterrupted run's, byte for byte
    (timings aside), and no partial file is ever under a result's name."""
    from cgcivl import io

    cfg = killable_config("crash")
    reference = copy_tracked(tmp_path / "reference")  # the uninterrupted run, in a copy of its own
    for root in (workdir, reference):
        (root / "crash.yaml").write_text(yaml.safe_dump(cfg))
    unlock, rerun = [[*SNAKEMAKE, *words[1:]] for words in recovery_commands()]
    unlock, rerun = ([w if w != "config/smoke.yaml" else "crash.yaml" for w in c] for c in (unlock, rerun))
    assert "--unlock" in unlock and "--rerun-incomplete" in rerun
    first = [w for w in rerun if w != "--rerun-incomplete"]  # the command that gets killed

    snakemake(reference, *first[len(SNAKEMAKE):])
    results, figs = Path("results/crash"), Path("paper_figs/crash")
    data = results / "datasets" / "pointmaze-medium-navigate-v0.npz"
    run = results / "runs/gcivl/pointmaze-medium-navigate-v0/default/seed0"
    temp = lambda path: list((workdir / path).parent.glob(f"{path.name}.tmp-*"))  # noqa: E731
    env = {**os.environ, io.HOLD_ENV: "2"}  # each finished temporary file waits 2 s for its rename
    kills = [
        ("while the dataset is written", lambda: temp(data)),
        ("mid-training", lambda: (workdir / run / "checkpoint.msgpack").exists()),
        ("while the run's Parquet is written", lambda: temp(run / "eval.parquet")),
        ("while Table 1 is written", lambda: temp(figs / "table1.csv")),
    ]
    same = [data, data.with_name(data.name.replace(".npz", "-val.npz")), run / "eval.parquet",
            run / "train.parquet", run / "params.msgpack", figs / "table1.csv", figs / "table1.md",
            figs / "table1.tex", figs / "table1_claims.csv"]
    command = first
    for what, ready in kills:
        _kill_when(command, workdir, ready, env, what)
        for path in same:  # a file under a result's name is whole: the uninterrupted run's bytes
            if (workdir / path).exists():
                assert (workdir / path).read_bytes() == (reference / path).read_bytes(), (what, path)
        if command is first:  # what a user meets: the same command again stops at the lock
            locked = snakemake(workdir, *command[len(SNAKEMAKE):], check=False)
            assert locked.returncode != 0 and "cannot be locked" in locked.stdout + locked.stderr
        snakemake(workdir, *unlock[len(SNAKEMAKE):])
        command = rerun
    snakemake(workdir, *rerun[len(SNAKEMAKE):])

    assert not (workdir / run / "checkpoint.msgpack").exists()  # complete: the checkpoint is gone
    assert json.loads((workdir / run / "run.json").read_text())["resumed_from_step"] >= 1000
    for path in same:
        assert (workdir / path).read_bytes() == (reference / path).read_bytes(), path
    leftovers = [p for root in (results, figs) for p in (workdir / root).rglob("*.tmp-*")]
    assert not leftovers, leftovers


def test_changing_one_hyperparameter_reruns_only_its_cells(workdir):
    cfg = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    cfg.update(name="onehp", methods=["gcbc", "gcivl"], datasets=["pointmaze-medium-stitch-v0"], seeds=[0],
               variants=["default"])
    cfg.pop("figures")
    (workdir / "onehp.yaml").write_text(yaml.safe_dump(cfg))
    snakemake(workdir, "--cores", "2", "--configfile", "onehp.yaml", "--", "table1")
    cfg["overrides"]["gcivl"] = {"lr": 0.001}
    (workdir / "onehp.yaml").write_text(yaml.safe_dump(cfg))
    out = snakemake(workdir, "-n", "--cores", "2", "--configfile", "onehp.yaml", "--", "table1").stdout
    assert re.search(r"^train\s+1$", out, re.M) and "method=gcivl" in out and "method=gcbc" not in out


USER_DOCS = ("README.md", "workflow/README.md", "config/README.md", "cgcivl/data/README.md", "cgcivl/agents/README.md",
             "cgcivl/report/README.md")


def readme_commands() -> list[list[str]]:
    """The snakemake commands of the user docs' fenced code blocks (README and the pages it links), as
    written: continuation lines joined, comments cut, each command of an `a && b` chain on its own."""
    blocks = [b for doc in USER_DOCS for b in re.findall(r"```(?:bash|sh)\n(.*?)```", (REPO / doc).read_text(), re.S)]
    commands = []
    for line in "\n".join(blocks).replace("\\\n", " ").splitlines():
        for part in re.split(r"\s&&\s", re.split(r"\s#\s", line)[0]):
            words = shlex.split(part)
            if words and Path(words[0]).name == "snakemake":
                commands.append(words)
    return commands


@pytest.mark.parametrize("words", readme_commands(), ids=" ".join)
def test_readme_commands_dry_run_as_written(workdir, words):
    if "--report" in words:
        pytest.skip("a report of finished runs: built and checked by test_smoke_workflow_end_to_end")
    proc = snakemake(workdir, "-n", *words[1:], check=False)
    assert proc.returncode == 0, f"{' '.join(words)}:\n{proc.stdout[-2000:]}\n{proc.stderr[-3000:]}"
    done = ["Unlocked working directory."] if "--unlock" in words else ["This was a dry-run", "Nothing to be done"]
    assert any(text in proc.stdout + proc.stderr for text in done), proc.stdout[-2000:]


def targets_after_configfile(command: str) -> list[str]:
    """Words after `--configfile` that Snakemake would read as config files but are not (targets)."""
    words, wrong, reading = shlex.split(command, posix=True), [], False
    for word in words:
        if word == "--configfile":
            reading = True
        elif word.startswith("-"):
            reading = False
        elif reading and not word.endswith((".yaml", ".yml", "...")) and "<" not in word:
            wrong.append(word)
    return wrong


def test_no_documented_command_puts_a_target_after_configfile():
    docs = [*(REPO / d for d in USER_DOCS), REPO / "REPRODUCTION.md", REPO / "BENCHMARKS.md", REPO / "Snakefile",
            *(REPO / "config").glob("*.yaml"), *(REPO / "workflow").rglob("*.smk"), *(REPO / "workflow").rglob("*.yaml")]
    slips = []
    for path in docs:
        text = path.read_text().replace("\\\n", " ")
        for command in re.findall(r"snakemake [^`\n]*", text):
            command = re.split(r"\s#\s|\s{3,}", command)[0]  # a trailing comment
            try:
                wrong = targets_after_configfile(command)
            except ValueError:  # unbalanced quotes: a command cut at the end of a line
                continue
            if wrong:
                slips.append(f"{path.relative_to(REPO)}: {command!r} reads {wrong} as config files")
    assert not slips, "\n".join(slips)


def test_lint_reports_only_the_items_the_snakefile_explains(workdir):
    out = snakemake(workdir, "--lint", check=False)
    kinds = set(re.findall(r"^    \* (.+?):?$", out.stdout + out.stderr, re.M))
    explained = {"No log directive defined", "Specify a conda environment or container for each rule."}
    assert kinds <= explained, kinds - explained
    for kind in explained:  # each explained in the Snakefile's comment
        assert kind.rstrip(".") in (workdir / "Snakefile").read_text()


RENDER_RULES = ("table1", "curves", "section3_report", "reproduction", "provenance", "performance_profile")


def test_rendering_the_committed_records_leaves_a_fresh_clone_clean(tmp_path):
    """README's promise for the committed results: rendered again from their records in a fresh clone, every
    output comes out byte for byte as committed (no clock, no machine, a clean commit in its provenance), so
    `git status` stays clean, and Snakemake's report of them builds without a warning (and is not tracked). On
    the long scale's records (its whole `all`, every render rule forced)."""
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", "--no-hardlinks", str(REPO), str(clone)], check=True)
    env = {**os.environ, "PYTHONPATH": str(clone)}  # the clone's own package, as its checkout holds it
    proc = subprocess.run([*SNAKEMAKE, "--cores", "2", "--configfile", "config/long.yaml", "--forcerun", *RENDER_RULES,
                           "--", "all"], cwd=clone, env=env, capture_output=True, text=True, timeout=1200)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert re.search(r"^table1\s+1$", proc.stdout + proc.stderr, re.M), "the render ran no table1 job"
    assert "train" not in re.findall(r"^(\w+)\s+\d+$", proc.stdout + proc.stderr, re.M)  # records only
    report = subprocess.run([*SNAKEMAKE, "--report", "paper_figs/long/report.html", "--configfile", "config/long.yaml"],
                            cwd=clone, env=env, capture_output=True, text=True, timeout=600)
    assert report.returncode == 0 and (clone / "paper_figs" / "long" / "report.html").exists(), report.stderr[-3000:]
    assert not re.search(r"missing metadata|warning", report.stdout + report.stderr, re.I), report.stderr[-3000:]
    status = subprocess.run(["git", "-C", str(clone), "status", "--porcelain"], capture_output=True, text=True).stdout
    assert status == "", (f"the render changed tracked files (after a change to the code, re-render the committed "
                          f"outputs and commit them: paper_figs/README.md, 'Re-rendering'):\n{status}")
