"""reproduction_tables.md: every number in it comes from the tables and Parquet it is given."""
import json

import pandas as pd
import pytest

from cgcivl import config as C
from cgcivl.analysis.pairs import summarise
from cgcivl.report.reproduction import write_reproduction_tables
from cgcivl.report.section3 import write_section3_report
from cgcivl.report.table1 import default_runs, write_table1
from cgcivl.results import load_evals, run_curves
from test_table1 import synthetic_run

LS = "pointmaze-large-stitch-v0"


def _table1(tmp_path, name, rates_by_method):
    """table1.csv and table1_iqm.csv of runs with the given final success rates (one per seed)."""
    paths = [synthetic_run(tmp_path / name, m, LS, seed, {10: [r] * 5})
             for m, rates in rates_by_method.items() for seed, r in enumerate(rates)]
    write_table1(default_runs(paths, 1), out_prefix=tmp_path / name / "table1", title="t")
    return tmp_path / name / "table1.csv", tmp_path / name / "table1_iqm.csv"


def test_tables_render_the_numbers_of_their_inputs(tmp_path):
    table1_csv, iqm_csv = _table1(tmp_path, "now", {"cgcivl": [0.6, 0.8], "gcivl": [0.2, 0.2], "hiql": [0.1, 0.1],
                                                    "qrl": [0.5, 0.3]})
    before_csv, _ = _table1(tmp_path, "before", {"cgcivl": [0.1, 0.1], "gcivl": [0.3, 0.3]})
    # curves: cgcivl seeds at 50% and 100% at step 10, both 100% at step 20
    curve_paths = [synthetic_run(tmp_path / "c", "cgcivl", LS, 0, {10: [0.5] * 5, 20: [1.0] * 5}),
                   synthetic_run(tmp_path / "c", "cgcivl", LS, 1, {10: [1.0] * 5, 20: [1.0] * 5})]
    curves_csv = tmp_path / "curves.csv"
    run_curves(load_evals(curve_paths)).to_csv(curves_csv, index=False)
    # a fig4 sweep point with seeds at 40% and 90%
    sweep = [synthetic_run(tmp_path / "s", "cgcivl", LS, s, {10: [r] * 5}, variant="alpha0.5")
             for s, r in enumerate([0.4, 0.9])]
    pairs = pd.DataFrame({"source": [0, 0, 0], "pair_class": ["in_trajectory", "connected", "unconnected"],
                          "v_true": [-1.0, -5.0, -100.0]})
    summary = summarise(pairs.assign(V=pairs.v_true - 2.0), ["V"], floor=-100.0, floor_margin=5.0)
    summary.insert(0, "run", "cgcivl/ls/default/0")
    summary.to_csv(tmp_path / "one.csv", index=False)
    write_section3_report([tmp_path / "one.csv"], tmp_path / "section3", "s3")

    # and a point equal to Table 1's cell, read from Table 1's (default) run at 60%
    table_run = synthetic_run(tmp_path / "t", "cgcivl", LS, 0, {10: [0.6] * 5})
    out = write_reproduction_tables(
        tmp_path / "out" / "reproduction_tables.md", title="R", about="long scale: 4 methods", table1_csv=table1_csv,
        iqm_csv=iqm_csv, curves_csv=curves_csv, section3_csv=tmp_path / "section3.csv",
        sweeps={"fig4": [*sweep, table_run]}, sweep_points={"fig4": ["alpha0.5", "alpha0.5", "alpha0.9"]},
        final_evals=1, previous={"table1": str(before_csv), "label": "50k steps"})
    md = out.read_text()
    for section in ("## Table 1, the paper beside", "## Orderings per row", "## Before and after",
                    "## Learning curves", "## Fig. 4: CGCIVL under varying alpha", "## Section 3 value analysis"):
        assert section in md
    assert "**70.0 ± 10.0** (98 ± 2, -28.0)" in md  # Table 1's cell, the paper beside
    assert f"| {LS} | CGCIVL ≈ QRL > HIQL ≈ GCIVL | CGCIVL > QRL > GCIVL > HIQL | no |" in md
    assert "| 10.0 → 70.0 (98) |" in md and "| 30.0 → 20.0 (12) |" in md  # before -> now (paper)
    assert "not run → 10.0 (13)" in md  # HIQL had no run before
    assert "| CGCIVL | 2 | 75.0 ± 25.0 | 100.0 ± 0.0 |" in md  # curve points over seeds
    assert f"| {LS} | CGCIVL | alpha0.5 | 2 | 65.0 ± 25.0 | 40.0-90.0 | 70.0 ± 10.0 |" in md
    assert f"| {LS} | CGCIVL | alpha0.9 (Table 1's runs) | 1 | 60.0 |" in md
    assert "| cgcivl/ls/default/0 | V | connected | 1 | -7 | -5 | -2 | 2 | 0 |" in md  # Section 3, V = V* - 2
    rows = [line for line in md.splitlines() if line.startswith("| pointmaze") and "→" in line]
    assert len(rows) == 1 and "not run → not run (7)" in rows[0]  # only the row either table ran
    assert not list((tmp_path / "out").glob("*.tmp-*"))


def test_wall_time_per_phase_sums_what_the_jobs_recorded(tmp_path):
    table1_csv, iqm_csv = _table1(tmp_path, "now", {"gcivl": [0.2]})
    runs = pd.DataFrame({"method": ["cgcivl", "cgcivl", "gcivl"], "dataset": LS, "variant": "default",
                         "seed": [0, 1, 0], "success": 1.0, "train_steps": [1000, 1000, 1_000_000],
                         "wall_time_s": 1.0, "compile_time_s": 5.0, "train_time_s": [10.0, 20.0, 4000.0],
                         "eval_time_s": [30.0, 90.0, 60.0]})
    runs.to_csv(tmp_path / "runs.csv", index=False)
    (tmp_path / "collected.npz.json").write_text(json.dumps({"source": "generated", "wall_time_s": 600.0}))
    (tmp_path / "official.npz.json").write_text(json.dumps({"source": "official"}))  # downloaded: no time
    (tmp_path / "expert.json").write_text(json.dumps({"kind": "ant", "wall_time_s": 7200.0}))
    md = write_reproduction_tables(
        tmp_path / "r.md", title="R", about="a", table1_csv=table1_csv, iqm_csv=iqm_csv,
        runs_csv=tmp_path / "runs.csv", sidecars=[tmp_path / "collected.npz.json", tmp_path / "official.npz.json"],
        experts=[tmp_path / "expert.json"]).read_text()
    assert "## Wall time per phase" in md
    assert "| expert training (ant) | 1 | 2.00 h | 2.00 h (2.00 h to 2.00 h) |" in md
    assert "| dataset collection | 1 | 10.0 min | 10.0 min (10.0 min to 10.0 min) |" in md
    assert "| compilation | 3 | 15 s | 5 s (5 s to 5 s) |" in md
    assert "| training | 3 | 1.12 h | 22.4 min (10 s to 1.11 h) |" in md
    assert "| evaluation | 3 | 3.0 min | 1.0 min (30 s to 1.5 min) |" in md
    assert "| all phases | 5 | 3.34 h |  |" in md  # 7200 + 600 + 15 + 4030 + 180 s in 1 + 1 + 3 jobs
    assert "| CGCIVL | 2 | 1,000 | 75 (50 to 100) | 30 s | 2.0 min |" in md  # 1000 steps in 10 s and in 20 s
    assert "| GCIVL | 1 | 1,000,000 | 250 (250 to 250) | 1.11 h | 1.0 min |" in md


def test_optional_sections_are_left_out_when_not_configured(tmp_path):
    table1_csv, iqm_csv = _table1(tmp_path, "now", {"gcivl": [0.2]})
    md = write_reproduction_tables(tmp_path / "r.md", title="R", about="a", table1_csv=table1_csv,
                                   iqm_csv=iqm_csv).read_text()
    assert "## Table 1, the paper beside" in md and "No row ran all of CGCIVL, GCIVL, HIQL and QRL." in md
    for section in ("Before and after", "Learning curves", "Fig. ", "Section 3", "Wall time"):
        assert f"## {section}" not in md


def test_a_previous_table_that_is_not_a_file_stops_the_config():
    cfg = C.load(C.CONFIG_DIR / "smoke.yaml")
    cfg["report"]["previous"] = {"table1": "paper_figs/default/none.csv", "label": "x"}
    with pytest.raises(C.ConfigError, match="report.previous.table1: 'paper_figs/default/none.csv' is not a file here"):
        C.check_semantics(cfg)


def test_equal_success_rates_summed_in_other_orders_are_equal_and_tie():
    """Two runs' per-task rates of one scene seed pair (10 episodes, 5 tasks, the last 2 evaluations) whose
    final success is 8% for both; summed unrounded, one is 7.999999999999999 and P(X > Y) counts no tie."""
    from cgcivl.report.stats import probability_of_improvement
    from cgcivl.results import final_successes

    rates = {"a": [0.0, 0.0, 0.0, 0.0, 0.0, 0.7, 0.0, 0.1, 0.0, 0.0],
             "b": [0.2, 0.0, 0.0, 0.0, 0.0, 0.4, 0.2, 0.0, 0.0, 0.0]}
    rows = [{"method": m, "dataset": "d", "variant": "default", "seed": 0, "step": 1000 * (1 + i // 5),
             "task_id": 1 + i % 5, "episode": e, "success": float(e < round(10 * r)), "episode_length": 1}
            for m, rs in rates.items() for i, r in enumerate(rs) for e in range(10)]
    evals = pd.DataFrame(rows)
    finals = final_successes(evals, 2).set_index("method").success
    assert finals["a"] == finals["b"] == 8.0
    assert probability_of_improvement([[finals["a"]]], [[finals["b"]]])[0] == 0.5
    curve = run_curves(evals).set_index(["method", "step"]).success
    assert curve["a", 2000] == 16.0 and curve["b", 2000] == 12.0
