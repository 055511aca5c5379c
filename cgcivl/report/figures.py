"""Figures 1, 3, 4, 5 and 6 of the paper, and every method's learning curves (`curves`), rendered only from
what runs wrote: their eval.parquet, or the records committed from it (cgcivl.records).

Learning curves are per-run success (%) at every evaluation (tasks weighted equally), drawn as the mean
over seeds with a shaded 95% bootstrap interval over seeds (seaborn, fixed bootstrap seed). Fig. 1 plots
each run's final success (the config's `final_evals`) against alpha with the same interval.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")  # headless: files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import seaborn as sns  # noqa: E402

from cgcivl import io  # noqa: E402
from cgcivl.report.stats import score_distribution  # noqa: E402
from cgcivl.report.table1 import METHOD_LABELS, METHODS, default_runs  # noqa: E402
from cgcivl.results import load_curves, load_finals  # noqa: E402

INTERVAL = dict(errorbar=("ci", 95), n_boot=1000, seed=0)
# One colour per method in every figure: Okabe and Ito's colour-blind-safe palette (its yellow, too faint on
# white, left out), so that no two methods are hard to tell apart, with or without colour vision deficiency.
METHOD_COLOURS = {"gcbc": "#999999", "gcivl": "#E69F00", "gciql": "#56B4E9", "qrl": "#009E73", "crl": "#D55E00",
                  "hiql": "#CC79A7", "cgcivl": "#0072B2"}
ABLATION_LABELS = {"default": "CGCIVL", "nohf": "CGCIVL w/o HF", "noqd": "CGCIVL w/o QD"}  # Fig. 6, the paper's
PANELS_PER_ROW = 3


def sweep_palette(n: int) -> list[str]:
    """`n` colours for the values of a sweep (alpha, eta) or an ablation's variants, in order: viridis from
    dark to light (sequential, colour-blind safe), its faint yellow end left out; none is a method's colour."""
    return [matplotlib.colors.to_hex(c) for c in matplotlib.colormaps["viridis"](np.linspace(0.0, 0.8, n))]


def step_label(x: float, _pos=None) -> str:
    """A gradient-step count as an axis label: 0, 25k, 100k, 1M, 1.5M."""
    if abs(x) >= 1e6:
        return f"{x / 1e6:g}M"
    return f"{x / 1e3:g}k" if abs(x) >= 1e3 else f"{x:g}"


def steps_axis(ax) -> None:
    """Plain step labels on the x axis (no '1e6' offset)."""
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(step_label))


def title(fig, headline: str, details: str) -> None:
    """The figure's title: its headline, then what it shows (scale, seeds, shading) on lines of their own,
    wrapped to the figure's width, so that the title never sets the width of the figure."""
    import textwrap

    width = max(40, int(fig.get_figwidth() * 11))
    fig.suptitle("\n".join([headline, *textwrap.wrap(details, width)]), fontsize="medium")


def variant_value(variant: str, prefix: str) -> float:
    """'alpha0.5' -> 0.5 (the sweep value a variant names)."""
    for token in variant.split("_"):
        if token.startswith(prefix):
            return float(token[len(prefix):])
    raise ValueError(f"variant {variant!r} has no {prefix} value")


def short_name(dataset: str) -> str:
    return dataset.removesuffix("-v0")


# No time stamps in the files: the same runs rendered by the same code give the same bytes.
FILE_METADATA = {"png": {}, "pdf": {"CreationDate": None, "ModDate": None}}


def save_figure(fig, out_prefix) -> list[Path]:
    """`<out_prefix>.png` and `.pdf`, each written atomically."""
    out = []
    for ext in ("png", "pdf"):
        path = Path(f"{out_prefix}.{ext}")
        with io.atomic_path(path) as tmp:
            fig.savefig(tmp, format=ext, dpi=150, bbox_inches="tight", metadata=FILE_METADATA[ext])
        out.append(path)
    plt.close(fig)
    return out


def _panels(n: int, width: float = 4.2, height: float = 3.5, sharey: bool = True):
    """A figure of `n` panels, PANELS_PER_ROW to a row, and its `n` axes (spare grid cells hidden)."""
    cols = min(n, PANELS_PER_ROW)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False, sharey=sharey,
                             layout="constrained")
    for spare in axes.flat[n:]:
        spare.set_visible(False)
    return fig, list(axes.flat[:n])


def _one_legend(fig, axes) -> None:
    """The panels' shared legend once, below them, outside the data (each panel's own removed): two columns
    under a single panel, four under several, so that the legend never sets the figure's width."""
    handles, labels = axes[0].get_legend_handles_labels()
    for ax in axes:
        if ax.get_legend() is not None:
            ax.get_legend().remove()
    fig.legend(handles, labels, loc="outside lower center", ncol=min(len(labels), 2 if len(axes) == 1 else 4),
               frameon=False)


def _spread(seeds_per_point: pd.Series, band: str = "95% CI over seeds", per: str = "point") -> str:
    """What a figure's shading is, from the number of seeds behind each plotted point: no interval is
    claimed where a point has a single seed (nothing to resample)."""
    low, high = int(seeds_per_point.min()), int(seeds_per_point.max())
    seeds = f"{io.span({low, high})} seed{'s' if high != 1 else ''}"
    if high < 2:
        return f"{seeds} per {per}, no interval"
    if low < 2:
        return f"{seeds} per {per}; shaded: {band} where a {per} has 2 or more"
    return f"{seeds} per {per}; shaded: {band}"


def _check_runs(frame: pd.DataFrame, datasets, what: str) -> None:
    if not datasets:
        raise ValueError(f"{what}: no datasets to draw (restrict.datasets keeps none of the figure's)")
    missing = [d for d in datasets if d not in set(frame["dataset"])]
    if missing:
        raise ValueError(f"{what}: no runs for {missing}")


def fig1(eval_paths, spec: dict, final_evals: int, out_prefix, scale: str, points=None) -> list[Path]:
    """Success vs alpha of one method (GCIVL in the paper), a panel per dataset; `points`: the sweep
    variant each run stands for (`results.as_points`)."""
    runs = load_finals(eval_paths, final_evals, points)
    _check_runs(runs, spec["datasets"], "fig1")
    runs["alpha"] = [variant_value(v, "alpha") for v in runs["variant"]]
    sns.set_theme(style="whitegrid")
    fig, axes = _panels(len(spec["datasets"]))
    for ax, dataset in zip(axes, spec["datasets"]):
        sns.lineplot(data=runs[runs.dataset == dataset], x="alpha", y="success", marker="o", ax=ax,
                     color=METHOD_COLOURS.get(spec["method"]), **INTERVAL)
        ax.set(title=short_name(dataset), xlabel=r"$\alpha$ (share of in-trajectory goals, Eq. 4)",
               ylabel="success rate (%)", ylim=(-2, 102), xlim=(-0.05, 1.05))
    title(fig, f"Fig. 1: {spec['method'].upper()} under varying $\\alpha$",
          f"{scale}; {_spread(runs.groupby(['dataset', 'alpha']).seed.nunique())}")
    return save_figure(fig, out_prefix)


def curves_figure(eval_paths, datasets, hue_of, headline: str, scale: str, out_prefix, labels=None,
                  points=None) -> list[Path]:
    """Learning curves, a panel per dataset, in `sweep_palette`'s colours; `hue_of(variant)` names each
    run's curve, the variant of the sweep point it stands for where `points` are given
    (`results.as_points`); `labels` orders the curves (default: by the number a label ends with)."""
    curves = load_curves(eval_paths, points)
    _check_runs(curves, datasets, headline)
    curves["curve"] = [hue_of(v) for v in curves["variant"]]
    order = [c for c in dict.fromkeys(labels or sorted(curves["curve"].unique(), key=_natural))
             if c in set(curves["curve"])]
    palette = dict(zip(order, sweep_palette(len(order))))
    sns.set_theme(style="whitegrid")
    fig, axes = _panels(len(datasets))
    for ax, dataset in zip(axes, datasets):
        sns.lineplot(data=curves[curves.dataset == dataset], x="step", y="success", hue="curve",
                     hue_order=order, palette=palette, ax=ax, **INTERVAL)
        ax.set(title=short_name(dataset), xlabel="gradient steps", ylabel="success rate (%)", ylim=(-2, 102))
        steps_axis(ax)
    _one_legend(fig, axes)
    title(fig, headline, f"{scale}; {_spread(curves.groupby(['dataset', 'curve', 'step']).seed.nunique())}")
    return save_figure(fig, out_prefix)


def _natural(label: str):
    try:
        return float(label.split("=")[-1])
    except ValueError:
        return float("inf")


def fig4(eval_paths, spec, out_prefix, scale: str, points=None) -> list[Path]:
    return curves_figure(eval_paths, spec["datasets"], lambda v: f"α={variant_value(v, 'alpha'):g}",
                         "Fig. 4: CGCIVL under varying α", scale, out_prefix, points=points)


def fig5(eval_paths, spec, out_prefix, scale: str, points=None) -> list[Path]:
    return curves_figure(eval_paths, spec["datasets"], lambda v: f"η={variant_value(v, 'eta'):g}",
                         "Fig. 5: CGCIVL under varying η", scale, out_prefix, points=points)


def fig6(eval_paths, spec, out_prefix, scale: str, points=None) -> list[Path]:
    return curves_figure(eval_paths, spec["datasets"], ABLATION_LABELS.__getitem__, "Fig. 6: ablations of CGCIVL",
                         scale, out_prefix, list(ABLATION_LABELS.values()), points)


def curves(eval_paths, spec, out_prefix, scale: str) -> list[Path]:
    """Success vs gradient steps of every method, a panel per dataset: the mean over seeds (bold, with each
    evaluation marked) and each seed (thin, same colour), so a mean is never read without its spread; the
    plotted numbers are written beside the figure as `<out_prefix>.csv` (one row per run and step)."""
    runs = load_curves(eval_paths)
    _check_runs(runs, spec["datasets"], "curves")
    methods = [m for m in METHODS if m in set(runs["method"])]
    sns.set_theme(style="whitegrid")
    fig, axes = _panels(len(spec["datasets"]), width=5.5, height=4.0)
    for ax, dataset in zip(axes, spec["datasets"]):
        panel = runs[runs.dataset == dataset]
        for method in methods:
            of_method = panel[panel.method == method]
            for _, seed_run in of_method.groupby("seed"):
                ax.plot(seed_run.step, seed_run.success, color=METHOD_COLOURS[method], lw=0.8, alpha=0.45)
            mean = of_method.groupby("step").success.mean()
            seeds = of_method.seed.nunique()
            ax.plot(mean.index, mean.values, color=METHOD_COLOURS[method], lw=2.2, marker="o", ms=3.5,
                    label=f"{METHOD_LABELS[method]} ({io.counted(seeds, 'seed')})")
        ax.set(title=short_name(dataset), xlabel="gradient steps", ylabel="success rate (%)", ylim=(-2, 102))
        steps_axis(ax)
    _one_legend(fig, axes)
    title(fig, "Success vs gradient steps", f"{scale}; bold: mean over seeds, thin: each seed")
    with io.atomic_path(Path(f"{out_prefix}.csv")) as tmp:
        runs.sort_values(["dataset", "method", "seed", "step"]).to_csv(tmp, index=False, float_format="%.4f")
    return save_figure(fig, out_prefix) + [Path(f"{out_prefix}.csv")]


PROFILE_TAUS = np.linspace(0, 100, 101)


def performance_profile(eval_paths, final_evals: int, out_prefix, scale: str) -> list[Path]:
    """Performance profiles of the methods of Table 1 (Agarwal et al., 2021): for each success threshold
    tau, the fraction of a method's runs (final success, every dataset it ran) above tau, with a 95%
    stratified-bootstrap band (strata: datasets); the plotted numbers as `<out_prefix>.csv`."""
    runs = default_runs(eval_paths, final_evals)
    rows = []
    sns.set_theme(style="whitegrid")
    fig, (ax,) = _panels(1, width=6.5, height=4.2)
    for method in METHODS:
        colour = METHOD_COLOURS[method]
        mine = runs[runs.method == method]
        if mine.empty:
            continue
        strata = [g.success.to_numpy() for _, g in mine.groupby("dataset")]
        profile, low, high = score_distribution(strata, PROFILE_TAUS)
        ax.plot(PROFILE_TAUS, profile, color=colour, lw=2,
                label=f"{METHOD_LABELS[method]} ({io.counted(len(mine), 'run')}, {io.counted(len(strata), 'dataset')})")
        ax.fill_between(PROFILE_TAUS, low, high, color=colour, alpha=0.15, lw=0)
        rows += [{"method": method, "tau": t, "fraction": p, "ci_low": lo, "ci_high": hi, "n_runs": len(mine),
                  "n_datasets": len(strata)} for t, p, lo, hi in zip(PROFILE_TAUS, profile, low, high)]
    if not rows:
        raise ValueError("performance_profile: no default-variant runs to profile")
    ax.set(xlabel=r"success rate threshold $\tau$ (%)", ylabel=r"fraction of runs above $\tau$",
           xlim=(0, 100), ylim=(-0.02, 1.02))
    _one_legend(fig, [ax])
    seeds = runs.groupby(["method", "dataset"]).seed.nunique()
    title(fig, "Performance profiles", f"{scale}; {_spread(seeds, '95% stratified-bootstrap CI', 'dataset')}")
    with io.atomic_path(Path(f"{out_prefix}.csv")) as tmp:
        pd.DataFrame(rows).to_csv(tmp, index=False, float_format="%.4f")
    return save_figure(fig, out_prefix) + [Path(f"{out_prefix}.csv")]


def fig3(value_map_paths, out_prefix, scale: str) -> list[Path]:
    """Value heatmaps over the maze with the policy's actions, one panel per method, one goal; one colour
    range (the union of the panels' values) and one perceptual colour bar, so colours compare across panels."""
    maps = [(pd.read_parquet(p), io.parquet_metadata(p)) for p in value_map_paths]
    low = min(float(frame["value"].min()) for frame, _ in maps)
    high = max(float(frame["value"].max()) for frame, _ in maps)
    sns.set_theme(style="white")
    fig, axes = _panels(len(maps), width=5.2, height=4.6, sharey=False)
    for ax, (frame, meta) in zip(axes, maps):
        draw_walls(ax, meta["maze"])
        spacing = np.min(np.diff(np.unique(frame["x"]))) if frame["x"].nunique() > 1 else 1.0
        points = ax.scatter(frame["x"], frame["y"], c=frame["value"], cmap="viridis", vmin=low, vmax=high,
                            marker="s", s=_marker_area(ax, fig, spacing), linewidths=0)
        ax.quiver(frame["x"], frame["y"], frame["action_x"], frame["action_y"], angles="xy",  # white, outlined:
                  scale_units="xy", scale=1.6 / spacing, width=0.006, headwidth=3.5, color="white",  # seen on
                  edgecolor="black", linewidth=0.4)  # the dark and the light ends of the colour map alike
        ax.plot(*meta["goal_xy"], marker="*", color="red", markersize=18, markeredgecolor="white")
        cell = meta["cell"]
        ax.set(title=f"{cell['method'].upper()} ({cell['variant']}, seed {cell['seed']}): {meta['value_name']}",
               xticks=[], yticks=[])
        ax.set_aspect("equal")
    fig.colorbar(points, ax=axes, shrink=0.8, pad=0.02, label="estimated value (shared range)")
    cell = maps[0][1]["cell"]
    title(fig, f"Fig. 3: estimated values on {short_name(cell['dataset'])}",
          f"{scale}; task {maps[0][1]['task_id']}'s goal: the red star; arrows: the policy's actions")
    return save_figure(fig, out_prefix)


def draw_walls(ax, maze: dict) -> None:
    grid = np.asarray(maze["maze_map"])
    unit, ox, oy = maze["unit"], maze["offset_x"], maze["offset_y"]
    rows, cols = grid.shape
    extent = (-ox - unit / 2, (cols - 1) * unit - ox + unit / 2, -oy - unit / 2, (rows - 1) * unit - oy + unit / 2)
    ax.imshow(np.where(grid == 1, 1.0, np.nan), origin="lower", extent=extent, cmap="Greys", vmin=0, vmax=1.2,
              interpolation="nearest")
    ax.set_xlim(extent[:2])
    ax.set_ylim(extent[2:])


def _marker_area(ax, fig, spacing: float) -> float:
    """Marker area (points^2) that makes square markers tile a grid of `spacing` in data units."""
    fig.canvas.draw()
    x0, x1 = ax.get_xlim()
    width_pt = ax.get_window_extent().width * 72.0 / fig.dpi
    return (spacing / (x1 - x0) * width_pt) ** 2 * 1.05
