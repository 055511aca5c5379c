"""Figures from synthetic Parquet with known values (the smoke workflow renders them from real runs)."""
import matplotlib
import numpy as np
import pandas as pd
import pytest

from cgcivl import io
from cgcivl.report import figures
from cgcivl.results import load_curves, load_finals, run_curves
from test_table1 import synthetic_run


def test_learning_curves_weigh_tasks_equally():
    evals = pd.DataFrame({"method": "gcivl", "dataset": "d", "variant": "default", "seed": 0, "step": 10,
                          "task_id": [1, 1, 1, 1, 2], "episode": [0, 1, 2, 3, 0],
                          "success": [1.0, 0.0, 0.0, 0.0, 1.0], "episode_length": 5})
    curves = run_curves(evals)
    assert curves["success"].tolist() == [pytest.approx(100 * (0.25 + 1.0) / 2)]


def test_variant_values():
    assert figures.variant_value("alpha0.5", "alpha") == 0.5
    assert figures.variant_value("noqd_eta0.01", "eta") == 0.01
    with pytest.raises(ValueError, match="no alpha"):
        figures.variant_value("default", "alpha")


def _sweep(tmp_path, method, variants, datasets, seeds=(0, 1)):
    paths = []
    for ds in datasets:
        for i, v in enumerate(variants):
            for s in seeds:
                rate = min(1.0, 0.2 * i + 0.1 * s)
                paths.append(synthetic_run(tmp_path, method, ds, s, {100: [rate / 2] * 5, 200: [rate] * 5},
                                           variant=v))
    return paths


DATASETS = ["pointmaze-medium-navigate-v0", "pointmaze-medium-stitch-v0"]


@pytest.mark.parametrize("fig, method, variants, spec", [
    ("fig1", "gcivl", ["alpha0.1", "alpha0.5", "alpha1"], {"method": "gcivl", "alphas": [0.1, 0.5, 1.0]}),
    ("fig4", "cgcivl", ["alpha0.5", "alpha0.9"], {"alphas": [0.5, 0.9]}),
    ("fig5", "cgcivl", ["eta0", "eta0.01", "eta1"], {"etas": [0.0, 0.01, 1.0]}),
    ("fig6", "cgcivl", ["default", "nohf", "noqd"], {}),
])
def test_curve_figures_render(tmp_path, fig, method, variants, spec):
    paths = _sweep(tmp_path / "runs", method, variants, DATASETS)
    spec = {**spec, "datasets": DATASETS}
    args = (paths, spec, 1) if fig == "fig1" else (paths, spec)
    out = getattr(figures, fig)(*args, out_prefix=tmp_path / fig, scale="test")
    assert [p.suffix for p in out] == [".png", ".pdf"]
    assert all(p.stat().st_size > 5000 for p in out)


def test_a_run_stands_for_the_sweep_point_it_is_given(tmp_path):
    """A sweep point equal to Table 1's cell reads Table 1's (default) run: under the point's variant, the
    variant it was trained as kept beside; one point per run, or a clear error."""
    paths = _sweep(tmp_path / "runs", "cgcivl", ["alpha0.5", "default"], DATASETS[:1], seeds=(0,))
    finals = load_finals(paths, 1, points=["alpha0.5", "alpha0.9"])
    assert finals[["variant", "run_variant"]].values.tolist() == [["alpha0.5", "alpha0.5"], ["alpha0.9", "default"]]
    assert finals.success.tolist() == pytest.approx([0.0, 20.0])  # each run's own numbers
    assert set(load_curves(paths, ["alpha0.5", "alpha0.9"]).variant) == {"alpha0.5", "alpha0.9"}
    assert set(load_finals(paths, 1).variant) == {"alpha0.5", "default"}  # no points: as trained
    out = figures.fig4(paths, {"datasets": DATASETS[:1]}, tmp_path / "fig4", "test", ["alpha0.5", "alpha0.9"])
    assert all(p.stat().st_size > 5000 for p in out)
    with pytest.raises(ValueError, match="1 sweep points for 2 runs"):
        load_finals(paths, 1, points=["alpha0.5"])


def test_curves_plot_every_method_and_write_what_they_plot(tmp_path):
    paths = [p for method in ("gcivl", "cgcivl") for p in _sweep(tmp_path / "runs", method, ["default"], DATASETS)]
    out = figures.curves(paths, {"datasets": DATASETS}, tmp_path / "curves", "test")
    assert [p.suffix for p in out] == [".png", ".pdf", ".csv"]
    plotted = pd.read_csv(out[-1])
    assert len(plotted) == 2 * 2 * 2 * 2  # methods x datasets x seeds x steps
    # _sweep's seed 1 succeeds at 0.1, so 5% at step 100 and 10% at step 200
    seed1 = plotted[(plotted.method == "gcivl") & (plotted.seed == 1) & (plotted.dataset == DATASETS[0])]
    assert seed1.success.tolist() == [pytest.approx(5.0), pytest.approx(10.0)]


def _captured(monkeypatch) -> list:
    """The figures `save_figure` is handed, kept open for inspection."""
    kept = []
    monkeypatch.setattr(figures, "save_figure", lambda fig, out_prefix: kept.append(fig) or [])
    return kept


def test_curves_colour_each_method_as_every_figure_does_with_one_legend(tmp_path, monkeypatch):
    kept = _captured(monkeypatch)
    datasets = [*DATASETS, "pointmaze-large-navigate-v0", "pointmaze-giant-navigate-v0"]  # 4 panels: 2 rows
    paths = [p for method in ("crl", "cgcivl") for p in _sweep(tmp_path / "runs", method, ["default"], datasets)]
    figures.curves(paths, {"datasets": datasets}, tmp_path / "curves", "smoke scale, 500 gradient steps")
    (fig,) = kept
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert len(panels) == 4 and len({round(ax.get_position().y0, 3) for ax in panels}) == 2
    assert all(ax.get_legend() is None for ax in panels) and len(fig.legends) == 1
    bold = {line.get_label(): line.get_color() for line in panels[0].lines if not line.get_label().startswith("_")}
    assert bold == {"CRL (2 seeds)": figures.METHOD_COLOURS["crl"], "CGCIVL (2 seeds)": figures.METHOD_COLOURS["cgcivl"]}
    assert "500 gradient steps" in fig._suptitle.get_text()


def test_sweeps_and_ablations_never_take_a_methods_colour_and_read_in_order(tmp_path, monkeypatch):
    """Seven distinct method colours; sweep values (and Fig. 6's variants) in a sequential palette of their
    own, dark to light in the sweep's order; plain step labels and no doubled parentheses in titles."""
    methods = {c.lower() for c in figures.METHOD_COLOURS.values()}
    assert len(methods) == len(figures.METHOD_COLOURS) == 7
    for n in (2, 3, 4, 6):
        sweep = figures.sweep_palette(n)
        assert len(set(sweep)) == n and not {c.lower() for c in sweep} & methods
        lightness = [sum(matplotlib.colors.to_rgb(c)) for c in sweep]
        assert lightness == sorted(lightness)  # dark to light: an order the eye reads
    assert [figures.step_label(x) for x in (0, 500, 25_000, 200_000, 1_000_000, 1_500_000)] == [
        "0", "500", "25k", "200k", "1M", "1.5M"]
    kept = _captured(monkeypatch)
    paths = _sweep(tmp_path / "runs", "cgcivl", ["default", "nohf", "noqd"], DATASETS)
    figures.fig6(paths, {"datasets": DATASETS}, tmp_path / "fig6", "smoke scale, 500 gradient steps")
    (fig,) = kept
    text = fig._suptitle.get_text()
    assert text.startswith("Fig. 6: ablations of CGCIVL\n") and ") (" not in text and "((" not in text
    handles = {t.get_text(): h.get_color() for t, h in zip(fig.legends[0].get_texts(), fig.legends[0].legend_handles)}
    assert list(handles) == ["CGCIVL", "CGCIVL w/o HF", "CGCIVL w/o QD"]
    assert list(handles.values()) == figures.sweep_palette(3)
    assert fig.axes[0].xaxis.get_major_formatter()(1_000_000, 0) == "1M"


def test_figure_refuses_missing_datasets(tmp_path):
    paths = _sweep(tmp_path / "runs", "cgcivl", ["default", "nohf", "noqd"], DATASETS[:1])
    with pytest.raises(ValueError, match="no runs for"):
        figures.fig6(paths, {"datasets": DATASETS}, tmp_path / "fig6", "test")
    assert not (tmp_path / "fig6.png").exists()


def test_fig3_from_value_maps(tmp_path):
    maze = {"maze_map": [[1, 1, 1, 1], [1, 0, 0, 1], [1, 0, 1, 1], [1, 1, 1, 1]], "unit": 4.0,
            "offset_x": 4.0, "offset_y": 4.0}
    paths = []
    for method in ("gcivl", "cgcivl"):
        xs, ys = np.meshgrid(np.linspace(-1, 5, 4), np.linspace(-1, 1, 2))
        frame = pd.DataFrame({"x": xs.ravel(), "y": ys.ravel(), "value": -np.hypot(xs, ys).ravel(),
                              "action_x": 1.0, "action_y": 0.0})
        meta = {"cell": {"method": method, "dataset": "pointmaze-medium-stitch-v0", "variant": "default", "seed": 0},
                "task_id": 1, "value_name": "V", "goal_xy": [0.0, 0.0], "maze": maze}
        paths.append(tmp_path / f"{method}.parquet")
        io.save_parquet(paths[-1], frame, meta)
    out = figures.fig3(paths, tmp_path / "fig3", "test")
    assert all(p.stat().st_size > 5000 for p in out)


def test_fig3_panels_share_one_colour_range(tmp_path, monkeypatch):
    maze = {"maze_map": [[1, 1, 1], [1, 0, 1], [1, 1, 1]], "unit": 4.0, "offset_x": 4.0, "offset_y": 4.0}
    paths = []
    for method, values in (("gcivl", [-1.0, -2.0]), ("cgcivl", [-10.0, -30.0])):
        frame = pd.DataFrame({"x": [0.0, 1.0], "y": 0.0, "value": values, "action_x": 1.0, "action_y": 0.0})
        meta = {"cell": {"method": method, "dataset": "pointmaze-medium-stitch-v0", "variant": "default", "seed": 0},
                "task_id": 1, "value_name": "V", "goal_xy": [0.0, 0.0], "maze": maze}
        paths.append(tmp_path / f"{method}.parquet")
        io.save_parquet(paths[-1], frame, meta)
    kept = _captured(monkeypatch)
    figures.fig3(paths, tmp_path / "fig3", "test")
    maps = [c for ax in kept[0].axes for c in ax.collections if c.get_array() is not None and len(c.get_array()) == 2]
    assert len(maps) == 2 and all(m.get_clim() == (-30.0, -1.0) for m in maps)
    assert all(m.get_cmap().name == "viridis" for m in maps)


def test_performance_profile_fractions_above_each_threshold(tmp_path):
    # GCIVL: 3 seeds at 0%, 40%, 80% on one dataset; CGCIVL: 90% and 100% on two datasets (one seed each).
    paths = [synthetic_run(tmp_path / "runs", "gcivl", DATASETS[0], s, {10: [r] * 5})
             for s, r in enumerate([0.0, 0.4, 0.8])]
    paths += [synthetic_run(tmp_path / "runs", "cgcivl", d, 0, {10: [r] * 5}) for d, r in zip(DATASETS, [0.9, 1.0])]
    out = figures.performance_profile(paths, 1, tmp_path / "profile", "test")
    assert [p.suffix for p in out] == [".png", ".pdf", ".csv"]
    at = pd.read_csv(out[-1]).set_index(["method", "tau"]).round(3)  # the CSV keeps 4 decimals
    assert at.loc[("gcivl", 0.0), "fraction"] == pytest.approx(2 / 3, abs=1e-3)  # strictly above: 0% is not above 0
    assert at.loc[("gcivl", 50.0), "fraction"] == pytest.approx(1 / 3, abs=1e-3)
    assert at.loc[("cgcivl", 95.0), "fraction"] == pytest.approx(0.5)
    assert at.loc[("gcivl", 50.0), "ci_low"] < 1 / 3 < at.loc[("gcivl", 50.0), "ci_high"]
    # CGCIVL's single seed per dataset: nothing to resample, the band is the line
    cg = at.loc["cgcivl"]
    assert (cg.ci_low == cg.fraction).all() and (cg.ci_high == cg.fraction).all()
    assert set(at.index.get_level_values("method")) == {"gcivl", "cgcivl"}  # methods not run are not drawn


def test_titles_claim_an_interval_only_where_points_have_seeds_to_resample():
    assert figures._spread(pd.Series([1, 1])) == "1 seed per point, no interval"
    assert (io.counted(1, "dataset"), io.counted(3, "dataset")) == ("1 dataset", "3 datasets")  # the legends
    assert figures._spread(pd.Series([3, 3])) == "3 seeds per point; shaded: 95% CI over seeds"
    assert "where a point has 2 or more" in figures._spread(pd.Series([1, 3]))
