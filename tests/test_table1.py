import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cgcivl import io
from cgcivl.records import write_run_rows
from cgcivl.report.provenance import write_provenance
from cgcivl.report.table1 import default_runs, table1_frame, write_table1
from cgcivl.results import final_success, learning_curves, load_curves, load_evals, load_finals

REPO = Path(__file__).resolve().parents[1]


def synthetic_run(tmp_path, method, dataset, seed, successes_by_step, variant="default"):
    """eval.parquet of one run: successes_by_step = {step: [per-task success rate]} (2 episodes per task)."""
    rows = []
    for step, rates in successes_by_step.items():
        for task, rate in enumerate(rates, start=1):
            for ep, s in enumerate([1.0, 0.0] if rate == 0.5 else [rate, rate]):
                rows.append(dict(method=method, dataset=dataset, variant=variant, seed=seed, step=step,
                                 task_id=task, episode=ep, success=s, episode_length=10))
    path = tmp_path / method / dataset / variant / f"seed{seed}" / "eval.parquet"
    io.save_parquet(path, pd.DataFrame(rows), {"cell": {"seed": seed}})
    return path


def test_final_success_uses_last_evaluations(tmp_path):
    p = synthetic_run(tmp_path, "gcivl", "pointmaze-medium-navigate-v0", 0,
                      {100: [0, 0], 200: [1, 0.5], 300: [1, 1]})
    frame = pd.read_parquet(p)
    assert final_success(frame, 1) == 1.0
    assert final_success(frame, 2) == pytest.approx((0.75 + 1.0) / 2)
    assert final_success(frame, 3) == pytest.approx((0 + 0.75 + 1.0) / 3)


def test_learning_curves_average_tasks_then_seeds(tmp_path):
    ds = "pointmaze-medium-navigate-v0"
    paths = [synthetic_run(tmp_path, "gcivl", ds, 0, {100: [0, 0], 200: [1, 0.5]}),
             synthetic_run(tmp_path, "gcivl", ds, 1, {100: [1, 0], 200: [1, 1]})]
    curves = learning_curves(load_evals(paths)).set_index("step")
    assert list(curves.n_seeds) == [2, 2]
    assert curves.success_mean.tolist() == pytest.approx([25.0, 87.5])  # (0, 50) and (75, 100)
    assert curves.success_std.tolist() == pytest.approx([25.0, 12.5])


def test_table_means_stds_paper_and_not_run(tmp_path):
    ds = "pointmaze-medium-navigate-v0"
    paths = [synthetic_run(tmp_path, "gcivl", ds, 0, {10: [1, 1, 0.5, 0, 0]}),   # 50%
             synthetic_run(tmp_path, "gcivl", ds, 1, {10: [1, 1, 1, 0, 0]}),     # 60%
             synthetic_run(tmp_path, "gcivl", ds, 2, {10: [1, 1, 1, 1, 0]}, variant="nohf")]  # not Table 1
    frame = write_table1(default_runs(paths, 1), out_prefix=tmp_path / "out" / "table1", title="t")
    row = frame[(frame.dataset == ds) & (frame.method == "gcivl")].iloc[0]
    assert row.n_seeds == 2 and row.status == "run"
    assert row.success_mean == pytest.approx(55.0) and row.success_std == pytest.approx(5.0)
    assert row.paper_mean == 63 and row.paper_std == 6 and row["diff"] == pytest.approx(-8.0)
    other = frame[(frame.dataset == ds) & (frame.method == "hiql")].iloc[0]
    assert other.status == "not run" and other.n_seeds == 0 and np.isnan(other.success_mean)
    assert (frame.row == "dataset").sum() == 27 * 7
    assert (frame.row == "average").sum() == 8 * 7  # 8 groups of several datasets (scene has one)

    csv = pd.read_csv(tmp_path / "out" / "table1.csv")
    assert {"dataset", "method", "n_seeds", "success_mean", "success_std", "paper_mean", "paper_std"} <= set(csv.columns)
    assert csv.loc[(csv.dataset == ds) & (csv.method == "hiql"), "success_mean"].isna().all()
    md = (tmp_path / "out" / "table1.md").read_text()
    assert "**55.0 ± 5.0** (63 ± 6, -8.0)" in md and "not run (paper: 79 ± 15)" in md  # bold: the row's best
    tex = (tmp_path / "out" / "table1.tex").read_text()
    assert "\\toprule" in tex and "\\textbf{55.0$\\pm$5.0} (63)" in tex  # the row's only run cell is its best


def test_bold_within_95_percent_of_the_row_best(tmp_path):
    ds = "pointmaze-large-stitch-v0"
    rates = {"gcivl": 0.5, "hiql": 0.48, "qrl": 0.47, "gcbc": 0.0}  # best 50: 48 >= 47.5 is bold, 47 is not
    paths = [synthetic_run(tmp_path, m, ds, 0, {10: [r] * 5}) for m, r in rates.items()]
    frame = write_table1(default_runs(paths, 1), out_prefix=tmp_path / "t1", title="t")
    bold = frame[(frame.dataset == ds)].set_index("method")["bold"]
    assert bold["gcivl"] and bold["hiql"] and not bold["qrl"] and not bold["gcbc"]
    assert not bold["cgcivl"]  # not run: never bold
    md = (tmp_path / "t1.md").read_text()
    assert "**50.0, 1 seed** (12 ± 6, +38.0)" in md and "| 47.0, 1 seed (84 ± 15, -37.0)" in md  # no spread


def test_all_zero_row_has_no_bold(tmp_path):
    paths = [synthetic_run(tmp_path, m, "cube-quadruple-play-v0", 0, {10: [0] * 5}) for m in ("gcivl", "hiql")]
    frame = write_table1(default_runs(paths, 1), out_prefix=tmp_path / "t1", title="t")
    assert not frame.bold.any()


def test_group_average_only_when_every_dataset_ran(tmp_path):
    navigate = ["pointmaze-medium-navigate-v0", "pointmaze-large-navigate-v0", "pointmaze-giant-navigate-v0"]
    rates = [0.2, 0.4, 0.9]
    paths = [synthetic_run(tmp_path, "gcivl", ds, 0, {10: [r] * 5}) for ds, r in zip(navigate, rates)]
    paths += [synthetic_run(tmp_path, "hiql", navigate[0], 0, {10: [1.0] * 5})]
    frame = write_table1(default_runs(paths, 1), out_prefix=tmp_path / "t1", title="t")
    avg = frame[(frame.row == "average") & (frame.env == "pointmaze") & (frame.dataset_type == "navigate")]
    avg = avg.set_index("method")
    assert avg.loc["gcivl", "success_mean"] == pytest.approx(50.0) and avg.loc["gcivl", "status"] == "run"
    assert avg.loc["gcivl", "paper_mean"] == pytest.approx(36.0)  # the paper's own average (63+45+0)/3
    assert avg.loc["hiql", "status"] == "not run" and np.isnan(avg.loc["hiql", "success_mean"])
    md = (tmp_path / "t1.md").read_text()
    assert "| pointmaze | navigate | average performance | not run (paper: 13.00) | 50.0 (36.00) |" in md


def test_iqm_table_per_method(tmp_path):
    paths = [synthetic_run(tmp_path, "gcivl", "pointmaze-medium-navigate-v0", s, {10: [r] * 5})
             for s, r in enumerate([0.0, 0.2, 0.4, 1.0])]
    write_table1(default_runs(paths, 1), out_prefix=tmp_path / "t1", title="t")
    table = pd.read_csv(tmp_path / "t1_iqm.csv").set_index("method")
    assert table.loc["gcivl", "iqm"] == pytest.approx(30.0)  # middle two of 0, 20, 40, 100
    assert table.loc["gcivl", "n_runs"] == 4 and table.loc["hiql", "n_runs"] == 0
    assert table.loc["gcivl", "ci_low"] <= 30.0 <= table.loc["gcivl", "ci_high"]


def with_run_record(eval_path, commit, wall_time_s, train_steps=500):
    cell = dict(zip(["method", "dataset", "variant", "seed"], eval_path.parts[-5:-1]))
    cell["seed"] = int(cell["seed"].removeprefix("seed"))
    io.save_json(eval_path.with_name("run.json"), {
        "cell": cell, "hyperparameters": {"train_steps": train_steps}, "config_hash": "h", "git_commit": commit,
        "versions": {"jax": "0.0"}, "machine": {"cpus": 2}, "wall_time_s": wall_time_s, "compile_time_s": 1.0,
        "train_time_s": wall_time_s - 2, "eval_time_s": 1.0, "finished": f"2026-01-0{int(wall_time_s)}T00:00:00"})
    return eval_path


def test_runs_csv_and_provenance_come_from_the_runs(tmp_path):
    ds = "pointmaze-medium-stitch-v0"
    paths = [with_run_record(synthetic_run(tmp_path, "gcivl", ds, 0, {10: [0] * 5, 20: [1, 1, 0, 0, 0]}), "abc", 5.0),
             with_run_record(synthetic_run(tmp_path, "cgcivl", ds, 1, {20: [1] * 5}, variant="eta0"), "def", 7.0)]
    write_provenance(paths, final_evals=1, config={"name": "x"}, out_dir=tmp_path / "out")
    runs = pd.read_csv(tmp_path / "out" / "runs.csv")
    assert runs[["method", "variant", "seed"]].values.tolist() == [["cgcivl", "eta0", 1], ["gcivl", "default", 0]]
    assert runs["success"].tolist() == pytest.approx([100.0, 40.0])  # the final evaluation only
    assert runs["git_commit"].tolist() == ["def", "abc"] and runs["train_steps"].tolist() == [500, 500]
    record = json.loads((tmp_path / "out" / "provenance.json").read_text())
    assert record["config"] == {"name": "x"} and record["runs"] == 2
    assert record["git_commits"] == ["abc", "def"] and record["versions"] == [{"jax": "0.0"}]
    assert record["compute_s"]["wall_time_s"] == pytest.approx(12.0)
    assert record["first_run_finished"] < record["last_run_finished"]


def test_one_runs_rows_carry_its_curve_and_final_success(tmp_path):
    path = with_run_record(synthetic_run(tmp_path, "qrl", "pointmaze-large-stitch-v0", 2,
                                         {10: [0] * 5, 20: [1, 0, 0, 0, 0], 30: [1, 1, 1, 0, 0]}), "abc", 5.0)
    rows = write_run_rows(path, final_evals=2, out=tmp_path / "out" / "qrl-seed2.csv")
    assert rows.equals(pd.read_csv(tmp_path / "out" / "qrl-seed2.csv"))
    assert rows["step"].tolist() == [10, 20, 30]
    assert rows["success_at_step"].tolist() == pytest.approx([0.0, 20.0, 60.0])
    assert rows["success"].tolist() == pytest.approx([40.0] * 3)  # the mean of the last two evaluations
    assert set(rows["git_commit"]) == {"abc"} and set(rows["seed"]) == {2} and set(rows["config_hash"]) == {"h"}


def test_reports_read_committed_rows_as_they_read_the_parquet(tmp_path):
    ds = "pointmaze-large-stitch-v0"
    steps = [{10: [0] * 5, 20: [1, 0, 0, 0, 0], 30: [1, 1, 1, 0.5, 0]}, {10: [1] * 5, 20: [0] * 5, 30: [1, 1, 0, 0, 0]}]
    evals = [with_run_record(synthetic_run(tmp_path / "runs", m, ds, seed, by_step), "abc", 5.0)
             for m in ("qrl", "hiql") for seed, by_step in enumerate(steps)]
    rows = [tmp_path / "rows" / f"{p.parts[-5]}-{p.parts[-2]}.csv" for p in evals]
    for path, out in zip(evals, rows):
        write_run_rows(path, final_evals=2, out=out)
    pd.testing.assert_frame_equal(load_finals(rows, 2), load_finals(evals, 2), atol=1e-4)
    assert load_finals(rows, 2).success.tolist() == pytest.approx([45.0, 20.0, 45.0, 20.0])  # (20+70)/2, (0+40)/2; hiql, then qrl
    pd.testing.assert_frame_equal(load_curves(rows), load_curves(evals), atol=1e-4)
    from_rows = write_table1(default_runs(rows, 2), out_prefix=tmp_path / "a" / "table1", title="t")
    from_parquet = write_table1(default_runs(evals, 2), out_prefix=tmp_path / "b" / "table1", title="t")
    pd.testing.assert_frame_equal(from_rows, from_parquet, atol=1e-4)
    assert (tmp_path / "a" / "table1.md").read_text() == (tmp_path / "b" / "table1.md").read_text()
    for path, out in zip(evals, rows):  # the run's record beside its rows, as cgcivl.records exports it
        out.with_suffix(".json").write_text(path.with_name("run.json").read_text())
    write_provenance(rows, final_evals=2, config={"name": "x"}, out_dir=tmp_path / "p-rows")
    write_provenance(evals, final_evals=2, config={"name": "x"}, out_dir=tmp_path / "p-parquet")
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "p-rows" / "runs.csv"),
                                  pd.read_csv(tmp_path / "p-parquet" / "runs.csv"), atol=1e-4)
    # rows written with another number of final evaluations do not pass for this config's finals
    with pytest.raises(ValueError, match="another eval.final_evals"):
        load_finals(rows[:1], 3)


def test_provenance_refuses_an_unfinished_run(tmp_path):
    path = synthetic_run(tmp_path, "gcivl", "pointmaze-medium-stitch-v0", 0, {10: [1] * 5})
    with pytest.raises(FileNotFoundError, match="run.json"):
        write_provenance([path], final_evals=1, config={}, out_dir=tmp_path / "out")
    assert not (tmp_path / "out" / "runs.csv").exists()


def test_orderings_compare_ours_with_the_paper(tmp_path):
    ds = "pointmaze-large-stitch-v0"  # paper: CGCIVL 98 > QRL 84 > HIQL 13 > GCIVL 12
    ours = {"cgcivl": [1, 1, 1, 0, 0], "qrl": [1, 1, 1, 1, 0], "hiql": [1, 0, 0, 0, 0], "gcivl": [1, 0, 0, 0, 0]}
    paths = [synthetic_run(tmp_path, m, ds, 0, {10: r}) for m, r in ours.items()]
    frame = write_table1(default_runs(paths, 1), out_prefix=tmp_path / "t1", title="t")
    from cgcivl.report.table1 import orderings
    row = orderings(frame).set_index("dataset").loc[ds]
    # the paper's 98 ± 2 and 84 ± 15 differ by less than 15: a tie; so do HIQL's 13 ± 6 and GCIVL's 12 ± 6
    assert row.paper_order == "CGCIVL ≈ QRL > HIQL ≈ GCIVL"
    assert row.our_order == "QRL > CGCIVL > GCIVL ≈ HIQL" and not row.same_order  # one seed each: no spread
    assert row.cgcivl_beats_qrl == "paper tie / ours no" and row.cgcivl_beats_gcivl == "paper yes / ours yes"
    assert "## Orderings" in (tmp_path / "t1.md").read_text()
    # a gap inside the seed spread is a tie: CGCIVL 50 ± 10 against QRL 60 ± 0 (gap 10), HIQL 20 ± 0 (gap 30)
    spread = {"cgcivl": [[1, 1, 1, 0, 0], [1, 1, 0, 0, 0]] * 2,
              "qrl": [[1, 1, 1, 0, 0]] * 4, "hiql": [[1, 0, 0, 0, 0]] * 4,
              "gcivl": [[0, 0, 0, 0, 0]] * 4}
    paths = [synthetic_run(tmp_path / "spread", m, ds, seed, {10: r}) for m, rs in spread.items()
             for seed, r in enumerate(rs)]
    spread_row = orderings(table1_frame(default_runs(paths, 1))).set_index("dataset").loc[ds]
    assert spread_row.our_order == "QRL ≈ CGCIVL > HIQL > GCIVL"
    assert spread_row.cgcivl_beats_qrl == "paper tie / ours tie" and spread_row.cgcivl_beats_hiql == "paper yes / ours yes"
    assert not spread_row.same_order  # HIQL and GCIVL tie in the paper, not here
    # the same relations in another order of the ties' members are the same order
    agree = {"cgcivl": [[1] * 5, [1, 1, 1, 1, 0]], "qrl": [[1, 1, 1, 1, 0]] * 2, "hiql": [[0.5, 0, 0, 0, 0]] * 2,
             "gcivl": [[0.5, 0, 0, 0, 0]] * 2}
    paths = [synthetic_run(tmp_path / "agree", m, ds, seed, {10: r}) for m, rs in agree.items()
             for seed, r in enumerate(rs)]
    agree_row = orderings(table1_frame(default_runs(paths, 1))).set_index("dataset").loc[ds]
    assert agree_row.our_order == "CGCIVL ≈ QRL > GCIVL ≈ HIQL" and agree_row.same_order
    # rows where one of the four did not run are left out
    assert orderings(frame[frame.method != "qrl"]).empty
    assert orderings(frame.assign(status=np.where(frame.method == "hiql", "not run", frame.status))).empty


def test_claims_probability_of_improvement_per_row_group_and_all(tmp_path):
    from cgcivl.report.claims import write_claims

    stitch = ["pointmaze-medium-stitch-v0", "pointmaze-large-stitch-v0"]
    paths = []
    for seed in range(3):
        for dataset in stitch:  # CGCIVL 0.8-1.0 against QRL 0.0-0.2 on both: every pair won
            paths.append(synthetic_run(tmp_path, "cgcivl", dataset, seed, {10: [0.8 + 0.1 * seed] * 5}))
            paths.append(synthetic_run(tmp_path, "qrl", dataset, seed, {10: [0.1 * seed] * 5}))
        # against GCIVL on one row only, with the same scores: exactly one half, no clear difference
        paths.append(synthetic_run(tmp_path, "gcivl", stitch[0], seed, {10: [0.8 + 0.1 * seed] * 5}))
    frame = write_claims(default_runs(paths, 1), out_prefix=tmp_path / "claims", title="t")
    by = frame.set_index(["baseline", "scope"])
    qrl = by.loc["qrl"]
    assert list(qrl.index) == stitch + ["pointmaze stitch", "all rows"]
    assert (qrl.probability == 1.0).all() and (qrl.ci_low == 1.0).all() and (qrl.verdict == "CGCIVL better").all()
    assert qrl.loc["all rows", "n_datasets"] == 2 and qrl.loc["all rows", "cgcivl_runs"] == 6
    gcivl = by.loc["gcivl"]
    assert list(gcivl.index) == [stitch[0]]  # the datasets both ran, no group of one
    assert gcivl.probability.iloc[0] == pytest.approx(0.5) and gcivl.verdict.iloc[0] == "no clear difference"
    assert gcivl.ci_low.iloc[0] < 0.5 < gcivl.ci_high.iloc[0]
    assert "gcbc" not in frame.baseline.values  # not run: no row, not a made-up one
    md = (tmp_path / "claims.md").read_text()
    assert "| pointmaze-medium-stitch-v0 | 0.50 [" in md and "1.00 [1.00, 1.00] ↑" in md
    assert "| **all rows** (2 datasets) | not run | 1.00 [1.00, 1.00] ↑ |" in md
    assert pd.read_csv(tmp_path / "claims.csv").shape == frame.shape


def test_results_cli_reads_a_results_folder_with_each_runs_own_final_evals(tmp_path, capsys):
    from cgcivl.results import main

    path = synthetic_run(tmp_path / "runs", "gcivl", "pointmaze-medium-navigate-v0", 0,
                         {100: [0, 0], 200: [1, 0.5], 300: [1, 1]})
    meta = {"cell": {"seed": 0}, "hyperparameters": {"final_evals": 2}}  # as train writes it
    io.save_parquet(path, pd.read_parquet(path), meta)
    out = tmp_path / "finals.csv"
    assert main([str(tmp_path), "--out", str(out)]) == 0
    assert pd.read_csv(out)["success"].tolist() == pytest.approx([100 * (0.75 + 1.0) / 2])
    assert main([str(tmp_path), "--final-evals", "3", "--out", str(out)]) == 0
    assert pd.read_csv(out)["success"].tolist() == pytest.approx([100 * (0 + 0.75 + 1.0) / 3])
    assert main([str(tmp_path), "--method", "qrl"]) == 2
    assert "no runs under" in capsys.readouterr().err


def test_results_cli_reads_the_committed_run_rows_as_table1_does(tmp_path):
    # README's quick start: the committed default runs' finals, with no training and no results/.
    from cgcivl.results import main

    out = tmp_path / "finals.csv"
    assert main([str(REPO / "paper_figs" / "default"), "--variant", "default", "--out", str(out)]) == 0
    ours = pd.read_csv(out).set_index(["method", "dataset", "seed"])["success"].sort_index()
    runs = pd.read_csv(REPO / "paper_figs" / "default" / "runs.csv")
    table1 = runs[runs["variant"] == "default"].set_index(["method", "dataset", "seed"])["success"].sort_index()
    assert len(ours) == 126 and ours.to_numpy() == pytest.approx(table1.to_numpy(), abs=1e-3)
