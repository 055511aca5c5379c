"""A config checked before any work starts: the JSON schema (its defaults applied), then the cross-field
rules a schema cannot express."""
from __future__ import annotations

import copy
from pathlib import Path

import jsonschema

from cgcivl.config.cells import FIGURES, Cell, all_cells, figure_cells, restriction
from cgcivl.config.hparams import resolve
from cgcivl.config.protocols import check_expert_hp, expert_hp, needed_experts
from cgcivl.config.sources import ConfigError, _load_yaml, agent_defaults, dataset_protocols, schema
from cgcivl.config.variants import FLAGS, is_builtin_part, parse_variant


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
        if is_builtin_part(name):
            raise ConfigError(f"named_variants.{name}: the name is taken by a built-in variant part; "
                              f"choose another (built-in: default, {sorted(FLAGS)}, <prefix><number>)")
        for method in spec["methods"]:
            unknown = sorted(set(spec["overrides"]) - set(defaults[method]))
            if unknown:
                raise ConfigError(f"named_variants.{name}.overrides: {unknown} are not hyperparameters of "
                                  f"{method}; allowed: {sorted(defaults[method])}")
        for method, block in (spec.get("method_overrides") or {}).items():
            if method not in spec["methods"]:
                raise ConfigError(f"named_variants.{name}.method_overrides.{method}: not one of the variant's "
                                  f"methods {spec['methods']}")
            if unknown := sorted(set(block) - set(defaults[method])):
                raise ConfigError(f"named_variants.{name}.method_overrides.{method}: {unknown} are not "
                                  f"hyperparameters of {method}; allowed: {sorted(defaults[method])}")
        if unknown := sorted(set(spec.get("seeds") or []) - set(cfg["seeds"])):
            raise ConfigError(f"named_variants.{name}.seeds: {unknown} not in the config's seeds {cfg['seeds']}")
    confirmation = cfg.get("confirmation")
    if confirmation and not cfg.get("screen"):
        raise ConfigError("confirmation: no `screen` block; allowed: an overlay on the config of the screen it "
                          "confirms, whose rule it is read by")
    if confirmation:
        named = [cfg["screen"]["baseline"], *confirmation["readings"]]
        if unknown := [v for v in named if v not in cfg["variants"]]:
            raise ConfigError(f"confirmation: variants {unknown} not in the config's variants {cfg['variants']}")
        if confirmation["screen_dataset"] in cfg["datasets"]:
            raise ConfigError(f"confirmation: the screen's dataset {confirmation['screen_dataset']!r} is among the "
                              f"rows that confirm it; allowed: rows the screen did not use")
        if confirmation["need"] > len(cfg["datasets"]):
            raise ConfigError(f"confirmation.need: {confirmation['need']} above the {len(cfg['datasets'])} rows")
    if (screen := cfg.get("screen")) and not confirmation:
        named = [screen["baseline"], screen["scale_baseline"], *screen["readings"], *screen["scale"]]
        if unknown := [v for v in named if v not in cfg["variants"]]:
            raise ConfigError(f"screen: variants {unknown} not in the config's variants {cfg['variants']}")
        if screen["method"] not in cfg["methods"]:
            raise ConfigError(f"screen.method: {screen['method']!r} not in the config's methods {cfg['methods']}")
        if screen["none"] > screen["large"]:
            raise ConfigError(f"screen: none={screen['none']:g} above large={screen['large']:g}; allowed none <= large")
    previous = cfg.get("report", {}).get("previous")
    if previous and not Path(previous["table1"]).is_file():  # relative to Snakemake's working directory
        raise ConfigError(f"report.previous.table1: {previous['table1']!r} is not a file here ({Path.cwd()}); "
                          f"allowed: a path from the repository root to a committed table1.csv")
    for variant in cfg["variants"]:
        applies = parse_variant(variant, cfg).methods
        if not applies & set(cfg["methods"]):
            raise ConfigError(f"variant {variant!r} applies to {sorted(applies)}, none of methods {cfg['methods']}")
    for fig in FIGURES:
        for cell in figure_cells(cfg, fig) if fig in cfg.get("figures", {}) else []:
            if cell.dataset not in dataset_protocols():
                raise ConfigError(f"figures.{fig}: unknown dataset {cell.dataset!r}; allowed: "
                                  f"{sorted(dataset_protocols())}")
            if cell.method not in parse_variant(cell.variant, cfg).methods:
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
