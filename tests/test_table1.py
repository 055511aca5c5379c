import numpy as np
import pandas as pd
import pytest

from cgcivl import io
from cgcivl.report.table1 import write_table1
from cgcivl.results import final_success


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


def test_table_means_stds_paper_and_not_run(tmp_path):
    ds = "pointmaze-medium-navigate-v0"
    paths = [synthetic_run(tmp_path, "gcivl", ds, 0, {10: [1, 1, 0.5, 0, 0]}),   # 50%
             synthetic_run(tmp_path, "gcivl", ds, 1, {10: [1, 1, 1, 0, 0]}),     # 60%
             synthetic_run(tmp_path, "gcivl", ds, 2, {10: [1, 1, 1, 1, 0]}, variant="nohf")]  # not Table 1
    frame = write_table1(paths, final_evals=1, out_prefix=tmp_path / "out" / "table1", title="t")
    row = frame[(frame.dataset == ds) & (frame.method == "gcivl")].iloc[0]
    assert row.n_seeds == 2 and row.status == "run"
    assert row.success_mean == pytest.approx(55.0) and row.success_std == pytest.approx(5.0)
    assert row.paper_mean == 63 and row.paper_std == 6 and row["diff"] == pytest.approx(-8.0)
    other = frame[(frame.dataset == ds) & (frame.method == "hiql")].iloc[0]
    assert other.status == "not run" and other.n_seeds == 0 and np.isnan(other.success_mean)
    assert len(frame) == 27 * 7

    csv = pd.read_csv(tmp_path / "out" / "table1.csv")
    assert {"dataset", "method", "n_seeds", "success_mean", "success_std", "paper_mean", "paper_std"} <= set(csv.columns)
    assert csv.loc[(csv.dataset == ds) & (csv.method == "hiql"), "success_mean"].isna().all()
    md = (tmp_path / "out" / "table1.md").read_text()
    assert "55.0 ± 5.0 (63 ± 6, -8.0)" in md and "not run (79 ± 15)" in md
    tex = (tmp_path / "out" / "table1.tex").read_text()
    assert "\\toprule" in tex and "55.0$\\pm$5.0 (63)" in tex
