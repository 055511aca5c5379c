"""The plan: which training cells a config runs (Table 1's, restricted), and which each figure reads."""
from __future__ import annotations

from dataclasses import dataclass

from cgcivl.config.hparams import resolve
from cgcivl.config.sources import ConfigError
from cgcivl.config.variants import figure_variants, parse_variant


@dataclass(frozen=True)
class Cell:
    method: str
    dataset: str
    variant: str
    seed: int

    @property
    def run_dir(self) -> str:
        return f"runs/{self.method}/{self.dataset}/{self.variant}/seed{self.seed}"


RESTRICT_KEYS = {"methods": "method", "datasets": "dataset", "variants": "variant", "seeds": "seed"}  # -> Cell field


def _seed_set(values, where: str) -> set[int]:
    bad = [v for v in values if not str(v).isdigit()]
    if bad:
        raise ConfigError(f"{where}: {bad} are not non-negative integers")
    return {int(v) for v in values}


def restriction(cfg: dict) -> dict:
    """The `restrict` key as sets (seeds as ints: `--config restrict=...` passes every value as a string).
    `seeds` is a list, or a mapping method -> list (the seeds kept of each method; methods not named keep
    none), e.g. to render a cut: the seeds each method finished."""
    out = {}
    for key, values in (cfg.get("restrict") or {}).items():
        if key not in RESTRICT_KEYS:
            raise ConfigError(f"restrict.{key}: unknown; allowed {list(RESTRICT_KEYS)}")
        if key == "seeds" and isinstance(values, dict):
            out[key] = {m: _seed_set(s, f"restrict.seeds.{m}") for m, s in values.items()}
        else:
            out[key] = _seed_set(values, "restrict.seeds") if key == "seeds" else set(values)
    return out


def _kept(cell: Cell, rule: dict) -> bool:
    for key, chosen in rule.items():
        if key == "seeds" and isinstance(chosen, dict):
            chosen = chosen.get(cell.method, set())
        if getattr(cell, RESTRICT_KEYS[key]) not in chosen:
            return False
    return True


def _restrict(cfg: dict, cells_: list[Cell]) -> list[Cell]:
    rule = restriction(cfg)
    return [c for c in cells_ if _kept(c, rule)]


def cells(cfg: dict) -> list[Cell]:
    """Every training cell of a config, in a stable order: a variant runs for the methods it applies to.
    `restrict` keeps only the cells of the chosen methods, datasets, variants and seeds."""
    return _restrict(cfg, _all_table_cells(cfg))


def _all_table_cells(cfg: dict) -> list[Cell]:
    variants = {v: parse_variant(v, cfg) for v in cfg["variants"]}
    return [
        Cell(method, dataset, variant, seed)
        for method in cfg["methods"]
        for dataset in cfg["datasets"]
        for variant in cfg["variants"]
        if method in variants[variant].methods
        for seed in cfg["seeds"]
        if variants[variant].seeds is None or seed in variants[variant].seeds
    ]


FIGURES = ("fig1", "fig3", "fig4", "fig5", "fig6", "curves")  # `curves`: every method's learning curves


def figure_spec(cfg: dict, fig: str) -> dict:
    """A figure's config, its `datasets` cut to those `restrict.datasets` keeps (a restricted render draws
    the panels it has runs for)."""
    spec = cfg.get("figures", {}).get(fig)
    if spec is None:
        raise ConfigError(f"figures.{fig}: not configured in {cfg['name']!r}; add it to the config to render {fig}")
    kept = restriction(cfg).get("datasets")
    if kept is not None and "datasets" in spec:
        spec = {**spec, "datasets": [d for d in spec["datasets"] if d in kept]}
    return spec


def figure_cells(cfg: dict, fig: str) -> list[Cell]:
    """The training cells a figure reads (its sweep over the config's figure seeds)."""
    spec = figure_spec(cfg, fig)
    seeds = cfg["figures"].get("seeds") or cfg["seeds"]
    if fig == "fig3":
        return _restrict(cfg, [Cell(m, spec["dataset"], spec["variant"], spec["seed"]) for m in spec["methods"]])
    if fig == "curves":  # Table 1's own runs, over Table 1's seeds (no training of their own)
        return _restrict(cfg, [Cell(m, d, "default", s) for m in cfg["methods"] for d in spec["datasets"]
                               for s in cfg["seeds"]])
    method = spec["method"] if fig == "fig1" else "cgcivl"  # Figs. 4-6 are CGCIVL's
    variants = [v.name for v in figure_variants(cfg, fig)]
    return _restrict(cfg, [Cell(method, d, v, s) for d in spec["datasets"] for v in variants for s in seeds])


def run_of(cfg: dict, cell: Cell) -> Cell:
    """The run that gives `cell` its numbers: Table 1's run of the same method, dataset and seed where the
    cell's hyperparameters are its default's (a sweep point at the configured value, e.g. Fig. 4's alpha 0.9
    on a navigate dataset: the same training, so it is not run twice under two names); else the cell."""
    if cell.variant != "default":
        default = Cell(cell.method, cell.dataset, "default", cell.seed)
        if resolve(cfg, cell) == resolve(cfg, default):
            return default
    return cell


def figure_runs(cfg: dict, fig: str) -> list[Cell]:
    """The runs a figure reads, one per cell of `figure_cells` and in its order (`run_of` each)."""
    return [run_of(cfg, cell) for cell in figure_cells(cfg, fig)]


# The methods with a goal-conditioned value for Section 3's analysis (their agents' `goal_values`; GCBC has
# no value and CRL's contrastive critic is not one; tests/test_analysis.py checks this against the agents).
VALUE_METHODS = ("gcivl", "gciql", "qrl", "hiql", "cgcivl")


def report_cells(cfg: dict) -> list[Cell]:
    """Table 1's cells whose Section 3 value analysis rule section3_report gathers: the runs of the seeds
    analysis.report_seeds of every method with a value, on the datasets analysis.report_datasets (all
    where that is empty)."""
    analysis = cfg.get("analysis", {})
    seeds = set(analysis.get("report_seeds") or [])
    datasets = set(analysis.get("report_datasets") or cfg["datasets"])
    return [cell for cell in cells(cfg)
            if cell.seed in seeds and cell.dataset in datasets and cell.method in VALUE_METHODS]


def job_seeds(cfg: dict) -> list[int]:
    """The seeds a vmapped training job trains together (run.vmap_seeds): the config's and the figures'."""
    return sorted(set(cfg["seeds"]) | set(cfg.get("figures", {}).get("seeds") or []))


def all_cells(cfg: dict) -> list[Cell]:
    """Table 1's runs and every configured figure's, each once, in a stable order."""
    out = dict.fromkeys(cells(cfg))
    for fig in FIGURES:
        if fig in cfg.get("figures", {}):
            out.update(dict.fromkeys(figure_runs(cfg, fig)))
    return list(out)
