"""Load, validate and resolve run configurations.

A config file (config/config.yaml, smoke.yaml, paper.yaml) says *what* to run: methods, datasets, seeds,
scale. Hyperparameters are data beside it: OGBench's defaults per method (config/agents.yaml), OGBench's
per-dataset flags (config/per_dataset.yaml) and the collection protocol (config/datasets.yaml). One cell
(method x dataset x variant x seed) resolves to one flat dict, layered in this order, later wins:

    agents.yaml[method] < per_dataset.yaml[dataset][method] < overrides.all < overrides[method]
"""
from __future__ import annotations

import copy
import functools
import hashlib
import json
import re
from dataclasses import dataclass
from pathlib import Path

import jsonschema
import numpy as np
import yaml

from cgcivl.io import counted, span

REPO_ROOT = Path(__file__).resolve().parent.parent
CONFIG_DIR = REPO_ROOT / "config"
SCHEMA_PATH = REPO_ROOT / "workflow" / "schemas" / "config.schema.yaml"

# Run-level keys merged into every cell so that a cell's dict says everything its job depends on.
RUN_KEYS = ("log_interval", "eval_interval", "evaluate")


# Variants: `default`, or tokens joined by '_' (e.g. `nohf`, `alpha0.5`, `noqd_eta0.1`), each mapping to
# hyperparameter overrides and the methods it applies to. A config may define further tokens by name
# (`named_variants`: methods and overrides).
FLAG_VARIANTS = {
    "nohf": ({"cgcivl"}, {"hierarchical": False}),
    "noqd": ({"cgcivl"}, {"quasimetric_distillation": False}),
}
VALUE_VARIANTS = {  # token prefix -> (methods, hyperparameter, allowed range)
    "alpha": ({"gcivl", "hiql", "cgcivl"}, "goal_alpha", (0.0, 1.0)),
    "eta": ({"cgcivl"}, "eta", (0.0, float("inf"))),
}


class ConfigError(ValueError):
    """A configuration that must not start a run; the message names the key and what is allowed."""


@dataclass(frozen=True)
class Cell:
    method: str
    dataset: str
    variant: str
    seed: int

    @property
    def run_dir(self) -> str:
        return f"runs/{self.method}/{self.dataset}/{self.variant}/seed{self.seed}"


@functools.lru_cache(maxsize=None)
def _parse_yaml(path: Path, mtime: float):
    with open(path) as f:
        return yaml.safe_load(f)


def _load_yaml(path: Path) -> dict:
    """A fresh copy of a YAML file's content (parsed once per file version: resolving every cell of the
    paper config reads the hyperparameter files hundreds of times)."""
    path = Path(path)
    return copy.deepcopy(_parse_yaml(path.resolve(), path.stat().st_mtime))


def agent_defaults() -> dict:
    return _load_yaml(CONFIG_DIR / "agents.yaml")


def per_dataset_overrides() -> dict:
    return _load_yaml(CONFIG_DIR / "per_dataset.yaml")


def dataset_protocols() -> dict:
    return _load_yaml(CONFIG_DIR / "datasets.yaml")


def expert_defaults() -> dict:
    return _load_yaml(CONFIG_DIR / "experts.yaml")


def schema() -> dict:
    return _load_yaml(SCHEMA_PATH)


def _format_path(path) -> str:
    return ".".join(str(p) for p in path) or "<top level>"


def _apply_defaults(node_schema: dict, instance: dict, root: dict) -> None:
    """Fill `default` values of object properties, recursively (as snakemake.utils.validate does)."""
    for key, sub in node_schema.get("properties", {}).items():
        if "$ref" in sub:
            sub = _resolve_ref(root, sub["$ref"])
        if key not in instance and "default" in sub:
            instance[key] = copy.deepcopy(sub["default"])
        if isinstance(instance.get(key), dict) and sub.get("type") == "object":
            _apply_defaults(sub, instance[key], root)


def _resolve_ref(root: dict, ref: str) -> dict:
    node = root
    for part in ref.lstrip("#/").split("/"):
        node = node[part]
    return node


def validate_schema(cfg: dict) -> dict:
    """Validate `cfg` against the JSON schema, fill defaults, and return it (a copy)."""
    cfg = copy.deepcopy(cfg)
    root = schema()
    validator = jsonschema.Draft202012Validator(root)
    errors = sorted(validator.iter_errors(cfg), key=lambda e: list(e.absolute_path))
    if errors:
        lines = [f"  {_format_path(e.absolute_path)}: {e.message}" for e in errors]
        raise ConfigError("invalid configuration:\n" + "\n".join(lines))
    _apply_defaults(root, cfg, root)
    return cfg


def check_semantics(cfg: dict) -> None:
    """Checks a JSON schema cannot express: cross-field rules and keys per method."""
    run = cfg["run"]
    if run["eval_interval"] % run["log_interval"]:
        raise ConfigError(
            f"run.eval_interval={run['eval_interval']} must be a multiple of "
            f"run.log_interval={run['log_interval']}"
        )
    rule = restriction(cfg)
    per_method = rule.get("seeds") if isinstance(rule.get("seeds"), dict) else {}
    if unknown_methods := sorted(set(per_method) - set(cfg["methods"])):
        raise ConfigError(f"restrict.seeds: methods {unknown_methods} not in the config's methods {cfg['methods']}")
    for key, chosen in rule.items():
        if key == "seeds" and per_method:
            chosen = set().union(*per_method.values())
        configured = set(cfg[key]) | (set(cfg.get("figures", {}).get("seeds") or []) if key == "seeds" else set())
        unknown = sorted(chosen - configured, key=str)
        if unknown and key != "variants":  # figure sweeps add variants beyond cfg["variants"]
            raise ConfigError(f"restrict.{key}: {unknown} not in the config's {key} {sorted(configured, key=str)}")
    analysed = cfg.get("analysis", {}).get("report_datasets") or []
    if unknown := sorted(set(analysed) - set(cfg["datasets"])):
        raise ConfigError(f"analysis.report_datasets: {unknown} not in the config's datasets {cfg['datasets']}")
    ckpt = run.get("checkpoint_interval")
    if ckpt is not None and ckpt % run["log_interval"]:
        raise ConfigError(f"run.checkpoint_interval={ckpt} must be a multiple of run.log_interval={run['log_interval']}")
    defaults = agent_defaults()
    overrides = cfg.get("overrides", {})
    known_anywhere = set().union(*(set(v) for v in defaults.values())) | {"eval_episodes"}
    for key in overrides.get("all", {}):
        if key not in known_anywhere:
            raise ConfigError(f"overrides.all.{key}: no method has this hyperparameter")
    for method, block in overrides.items():
        if method == "all":
            continue
        allowed = sorted(set(defaults[method]) | {"eval_episodes"})
        for key in block:
            if key not in allowed:
                raise ConfigError(
                    f"overrides.{method}.{key}: not a hyperparameter of {method}; allowed: {allowed}"
                )
    for kind in sorted(set(needed_experts(cfg)) | set(cfg.get("experts", {}))):  # needed or configured
        try:
            check_expert_hp(expert_hp(cfg, kind))
        except ValueError as err:
            raise ConfigError(f"experts.{kind}: {err}") from None
    for name, spec in (cfg.get("named_variants") or {}).items():
        if name in FLAG_VARIANTS or re.fullmatch(r"([a-z]+)(\d+(?:\.\d+)?)", name) or name == "default":
            raise ConfigError(f"named_variants.{name}: the name is taken by a built-in variant part; "
                              f"choose another (built-in: default, {sorted(FLAG_VARIANTS)}, <prefix><number>)")
        for method in spec["methods"]:
            unknown = sorted(set(spec["overrides"]) - set(defaults[method]))
            if unknown:
                raise ConfigError(f"named_variants.{name}.overrides: {unknown} are not hyperparameters of "
                                  f"{method}; allowed: {sorted(defaults[method])}")
    previous = cfg.get("report", {}).get("previous")
    if previous and not Path(previous["table1"]).is_file():  # relative to Snakemake's working directory
        raise ConfigError(f"report.previous.table1: {previous['table1']!r} is not a file here ({Path.cwd()}); "
                          f"allowed: a path from the repository root to a committed table1.csv")
    for variant in cfg["variants"]:
        applies = parse_variant(variant, cfg)[0]
        if not applies & set(cfg["methods"]):
            raise ConfigError(f"variant {variant!r} applies to {sorted(applies)}, none of methods {cfg['methods']}")
    for fig in FIGURES:
        for cell in figure_cells(cfg, fig) if fig in cfg.get("figures", {}) else []:
            if cell.dataset not in dataset_protocols():
                raise ConfigError(f"figures.{fig}: unknown dataset {cell.dataset!r}; allowed: "
                                  f"{sorted(dataset_protocols())}")
            if cell.method not in parse_variant(cell.variant, cfg)[0]:
                raise ConfigError(f"figures.{fig}: variant {cell.variant!r} does not apply to {cell.method}")
    for cell in all_cells(cfg):
        hp = resolve(cfg, cell)
        _check_goal_probabilities(cell, hp)
        if hp["train_steps"] % run["eval_interval"]:
            raise ConfigError(
                f"train_steps={hp['train_steps']} of {cell.method} on {cell.dataset} must be a multiple of "
                f"run.eval_interval={run['eval_interval']}"
            )
        if hp["train_steps"] // run["eval_interval"] < cfg["eval"]["final_evals"]:
            raise ConfigError(
                f"eval.final_evals={cfg['eval']['final_evals']} exceeds the "
                f"{hp['train_steps'] // run['eval_interval']} evaluations of {cell.method} on {cell.dataset}"
            )


def _check_goal_probabilities(cell: Cell, hp: dict) -> None:
    for prefix in ("value", "actor", "distill"):
        keys = [f"{prefix}_p_curgoal", f"{prefix}_p_trajgoal", f"{prefix}_p_randomgoal"]
        if not all(k in hp for k in keys):
            continue
        total = sum(hp[k] for k in keys)
        if abs(total - 1.0) > 1e-6:
            raise ConfigError(
                f"{cell.method} on {cell.dataset}: {' + '.join(keys)} = {total:g}, must sum to 1"
            )


def load(cfg: dict | str | Path) -> dict:
    """Validate a config (a dict or a YAML path): schema, defaults, then semantic checks."""
    if not isinstance(cfg, dict):
        path = Path(cfg)
        if not path.exists():
            raise ConfigError(f"config file {path} does not exist")
        cfg = _load_yaml(path)
    cfg = validate_schema(cfg)
    check_semantics(cfg)
    return cfg


def parse_variant(variant: str, cfg: dict | None = None) -> tuple[set[str], dict]:
    """(methods the variant applies to, its hyperparameter overrides); ConfigError if malformed. Tokens
    are the built-in ones and the config's `named_variants`."""
    if variant == "default":
        return set(agent_defaults()), {}
    methods, overrides = set(agent_defaults()), {}
    named = (cfg or {}).get("named_variants") or {}
    for token in variant.split("_"):
        if token in FLAG_VARIANTS or token in named:
            applies, flags = FLAG_VARIANTS.get(token) or (set(named[token]["methods"]), named[token]["overrides"])
            methods &= applies
            overrides.update(flags)
            continue
        match = re.fullmatch(r"([a-z]+)(\d+(?:\.\d+)?)", token)
        if not match or match.group(1) not in VALUE_VARIANTS:
            allowed = sorted(FLAG_VARIANTS) + sorted(named) + [f"{p}<number>" for p in VALUE_VARIANTS]
            raise ConfigError(f"variant {variant!r}: unknown part {token!r}; allowed 'default' or parts {allowed} joined by '_'")
        applies, key, (low, high) = VALUE_VARIANTS[match.group(1)]
        value = float(match.group(2))
        if not low <= value <= high:
            raise ConfigError(f"variant {variant!r}: {match.group(1)}={value:g} outside [{low:g}, {high:g}]")
        methods &= applies
        overrides[key] = value
    return methods, overrides


RESTRICT_KEYS = ("methods", "datasets", "variants", "seeds")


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
        if getattr(cell, key[:-1]) not in chosen:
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
    applies = {v: parse_variant(v, cfg)[0] for v in cfg["variants"]}
    return [
        Cell(method, dataset, variant, seed)
        for method in cfg["methods"]
        for dataset in cfg["datasets"]
        for variant in cfg["variants"]
        if method in applies[variant]
        for seed in cfg["seeds"]
    ]


FIGURES = ("fig1", "fig3", "fig4", "fig5", "fig6", "curves")  # `curves`: every method's learning curves


def sweep_variant(prefix: str, value: float) -> str:
    """The variant name of one sweep value: ('alpha', 0.5) -> 'alpha0.5', ('eta', 1.0) -> 'eta1'."""
    return f"{prefix}{np.format_float_positional(float(value), trim='-')}"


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
    if fig == "fig1":
        method, variants = spec["method"], [sweep_variant("alpha", a) for a in spec["alphas"]]
    elif fig == "fig4":
        method, variants = "cgcivl", [sweep_variant("alpha", a) for a in spec["alphas"]]
    elif fig == "fig5":
        method, variants = "cgcivl", [sweep_variant("eta", e) for e in spec["etas"]]
    else:
        method, variants = "cgcivl", ["default", "nohf", "noqd"]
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


def describe(cfg: dict, cells_: list[Cell]) -> str:
    """What a set of runs is, in one line for a report caption: the scale, how many methods, datasets and
    seeds, the gradient steps, batch, evaluation episodes and network widths (their range where cells
    differ), and a run's number."""
    if not cells_:
        return f"{cfg['name']} scale: no runs"
    hps = [resolve(cfg, cell) for cell in cells_]
    def count(attr: str) -> str:
        return counted(len({getattr(c, attr) for c in cells_}), attr)

    def widths() -> str:
        """', value MLP 128x128 and actor MLP 128x128': each network the cells have (GCBC has no value)."""
        nets = [(name, {"x".join(map(str, hp[key])) for hp in hps if key in hp})
                for name, key in (("value", "value_hidden_dims"), ("actor", "actor_hidden_dims"))]
        shown = [f"{name} MLP {span(dims)}" for name, dims in nets if dims]
        return ", " + " and ".join(shown) if shown else ""

    seeds = sorted({c.seed for c in cells_})
    return (f"{cfg['name']} scale: {count('method')}, {count('dataset')}, {count('variant')}, "
            f"seed{'s' if len(seeds) != 1 else ''} {', '.join(map(str, seeds))} ({counted(len(cells_), 'run')}); "
            f"{span((hp['train_steps'] for hp in hps), '{:,}')} gradient steps, "
            f"batch {span(hp['batch_size'] for hp in hps)}, "
            f"{span(hp['eval_episodes'] for hp in hps)} episodes per task on tasks "
            f"{', '.join(map(str, cfg['eval']['tasks']))}{widths()}; a run's number is the mean of its last "
            f"{counted(cfg['eval']['final_evals'], 'evaluation')}")


def scale_label(cfg: dict, cells_: list[Cell]) -> str:
    """A figure title's scale: 'default scale, 75,000 gradient steps' (their range where cells differ)."""
    steps = {resolve(cfg, cell)["train_steps"] for cell in cells_}
    return f"{cfg['name']} scale, {span(steps, '{:,}')} gradient steps" if steps else f"{cfg['name']} scale"


def resolve(cfg: dict, cell: Cell) -> dict:
    """The flat hyperparameter dict of one cell (seed excluded: seeds share hyperparameters)."""
    defaults = agent_defaults()[cell.method]
    hp = dict(defaults)
    hp.update(per_dataset_overrides()[cell.dataset][cell.method])
    overrides = cfg.get("overrides", {})
    hp.update({k: v for k, v in overrides.get("all", {}).items() if k in hp})
    hp.update(overrides.get(cell.method, {}))
    hp.update(parse_variant(cell.variant, cfg)[1])
    apply_goal_alphas(hp)
    hp.update({k: cfg["run"][k] for k in RUN_KEYS})
    hp["final_evals"] = cfg["eval"]["final_evals"]
    hp["eval_tasks"] = list(cfg["eval"]["tasks"])
    return dict(sorted(hp.items()))


def apply_goal_alphas(hp: dict) -> None:
    """Eq. 4's mixture weight alpha as goal probabilities: with c the current-state share,
    p_traj = (1 - c) * alpha and p_random = (1 - c) * (1 - alpha). `goal_alpha` sets the TD goals,
    `distill_alpha` CGCIVL's distillation goals (which share c and the offset distribution's kind)."""
    c = hp.get("value_p_curgoal", 0.0)
    for alpha_key, prefix in (("goal_alpha", "value"), ("distill_alpha", "distill")):
        if alpha_key in hp:
            alpha = hp[alpha_key]
            hp[f"{prefix}_p_curgoal"] = c
            hp[f"{prefix}_p_trajgoal"] = round((1.0 - c) * alpha, 12)
            hp[f"{prefix}_p_randomgoal"] = round((1.0 - c) * (1.0 - alpha), 12)


def dataset_protocol(cfg: dict, dataset: str, results_dir: str | None = None) -> dict:
    """The collection protocol of `dataset` at this config's scale; ant and humanoid mazes name their
    expert's directory under `results_dir` (results/<name> by default)."""
    proto = dict(dataset_protocols()[dataset])
    scale = cfg["data"]["episode_scale"]
    full = proto["num_train_episodes"]
    proto["num_full_train_episodes"] = full
    proto["num_train_episodes"] = max(1, round(full * scale))
    # OGBench collects num_train_episodes // 10 validation episodes; at least one so the file exists
    # with content at tiny scales.
    proto["num_val_episodes"] = max(1, proto["num_train_episodes"] // 10)
    proto["seed"] = cfg["data"]["seed"]
    proto["dataset"] = dataset
    kind = expert_kind(dataset)
    if kind is not None:
        proto["expert_dir"] = f"{results_dir or 'results/' + cfg['name']}/experts/{kind}"
    return proto


def expert_kind(dataset: str) -> str | None:
    """'ant' or 'humanoid' for the mazes collected with a low-level expert, else None."""
    for kind in ("ant", "humanoid"):
        if dataset.startswith(f"{kind}maze-"):
            return kind
    return None


def needed_experts(cfg: dict) -> list[str]:
    return sorted({k for k in map(expert_kind, cfg["datasets"]) if k is not None})


def expert_hp(cfg: dict, kind: str) -> dict:
    """config/experts.yaml[kind] with this config's `experts.<kind>` overrides (the gate merged key by key)."""
    hp = expert_defaults()[kind]
    over = copy.deepcopy(cfg.get("experts", {}).get(kind, {}))
    hp["gate"].update(over.pop("gate", {}))
    hp.update(over)
    return hp


def check_expert_hp(hp: dict) -> None:
    """An expert's settings that its training loop needs (ValueError naming the setting): whole chunks of
    env steps, whole updates per chunk, a known critic aggregation."""
    chunk, every = hp["env_steps_per_chunk"], hp["update_every"]
    if chunk % every:
        raise ValueError(f"env_steps_per_chunk {chunk} must be a multiple of update_every {every}")
    for key in ("log_interval", "train_steps", "seed_steps"):
        if hp[key] % chunk:
            raise ValueError(f"{key} {hp[key]} must be a multiple of env_steps_per_chunk {chunk}")
    if hp["q_aggregation"] not in ("min", "mean"):
        raise ValueError(f"q_aggregation {hp['q_aggregation']!r}: allowed 'min', 'mean'")


# Hyperparameters added after results were recorded, each with the value that reproduces those results (the
# value the records were made at, not necessarily today's default in config/agents.yaml). At
# that value a key is left out of the config hash and of the train rule's params (`as_recorded`), so the
# records and runs made before it existed still stand for their cells; at any other value it enters both
# like every other key.
ADDED_KEYS = {"distill_form": "regression", "distill_eps": 0.1, "split_by_trajectory": False}


def as_recorded(hp: dict) -> dict:
    """`hp` without the ADDED_KEYS that are at their recorded values."""
    return {k: v for k, v in hp.items() if k not in ADDED_KEYS or ADDED_KEYS[k] != v}


def with_added_keys(hp: dict, method: str) -> dict:
    """`hp` of `method` (a run record's, or `as_recorded`'s) with each of the method's ADDED_KEYS it lacks at
    its recorded value."""
    return {**{k: v for k, v in ADDED_KEYS.items() if k in agent_defaults()[method]}, **hp}


def config_hash(hp: dict) -> str:
    """The config hash recorded with a run's results: `digest` of its hyperparameters `as_recorded`."""
    return digest(as_recorded(hp))


def recorded_hyperparameters(run: dict) -> dict:
    """A run record's hyperparameters (run.json), `with_added_keys`."""
    return with_added_keys(run["hyperparameters"], run["cell"]["method"])


def digest(obj) -> str:
    """A short stable hash of a JSON-serialisable object (the config hash recorded with results)."""
    blob = json.dumps(obj, sort_keys=True, separators=(",", ":")).encode()
    return hashlib.sha256(blob).hexdigest()[:16]
