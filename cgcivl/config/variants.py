"""Variants: a cell's hyperparameter overrides on top of its defaults, and the methods they apply to.

A variant is data (`Variant`): a name (the `<variant>` folder of a run's path), the methods it applies to
and its overrides. The figures' sweeps build theirs from the swept key and its values (`sweep_point`);
the config's `variants` list and the paths a user asks for name theirs in a small grammar (`parse_variant`):
`default`, or parts joined by '_' (`nohf`, `alpha0.5`, `noqd_eta0.1`), each part a flag (`FLAGS`), a sweep
point `<prefix><number>` (`SWEEPS`) or one of the config's `named_variants` (which may also set keys per
method, `method_overrides`, and run on a subset of the config's seeds, `seeds`). A sweep point's name is
canonical (`alpha0.5`, never `alpha0.50`), so it parses back to the same Variant and a cell's variant name
is all its hyperparameters need."""
from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from cgcivl.config.sources import ConfigError, method_names

FLAGS = {  # part -> (methods, overrides)
    "nohf": ({"cgcivl"}, {"hierarchical": False}),
    "noqd": ({"cgcivl"}, {"quasimetric_distillation": False}),
}
SWEEPS = {  # prefix -> (methods, the hyperparameter it sets, its allowed range)
    "alpha": ({"gcivl", "hiql", "cgcivl"}, "goal_alpha", (0.0, 1.0)),
    "eta": ({"cgcivl"}, "eta", (0.0, float("inf"))),
}
SWEEP_PART = re.compile(r"([a-z]+)(\d+(?:\.\d+)?)")


@dataclass(frozen=True)
class Variant:
    name: str
    methods: frozenset
    overrides: dict = field(default_factory=dict, hash=False)
    method_overrides: dict = field(default_factory=dict, hash=False)  # method -> overrides, after `overrides`
    seeds: frozenset | None = None  # the seeds it runs (of the config's); None: all of them

    def overrides_for(self, method: str) -> dict:
        """The hyperparameters this variant sets for `method`."""
        return {**self.overrides, **self.method_overrides.get(method, {})}


def default_variant() -> Variant:
    return Variant("default", method_names())


def sweep_point(prefix: str, value: float) -> Variant:
    """One value of a swept hyperparameter: ('alpha', 0.5) -> alpha0.5 setting goal_alpha = 0.5 for the
    methods with a goal mixture; ConfigError outside the key's range."""
    if prefix not in SWEEPS:
        raise ConfigError(f"sweep {prefix!r}: unknown; allowed {sorted(SWEEPS)}")
    methods, key, (low, high) = SWEEPS[prefix]
    value = float(value)
    if not low <= value <= high:
        raise ConfigError(f"{prefix}={value:g} outside [{low:g}, {high:g}]")
    return Variant(f"{prefix}{np.format_float_positional(value, trim='-')}", frozenset(methods), {key: value})


def combined(parts: list[Variant]) -> Variant:
    """Parts applied together: their names joined by '_', the methods all of them apply to, their overrides
    merged (a later part wins), the seeds all of them run."""
    methods, overrides, per_method, seeds = method_names(), {}, {}, None
    for part in parts:
        methods &= part.methods
        overrides.update(part.overrides)
        for method, block in part.method_overrides.items():
            per_method[method] = {**per_method.get(method, {}), **block}
        if part.seeds is not None:
            seeds = part.seeds if seeds is None else seeds & part.seeds
    return Variant("_".join(p.name for p in parts), methods, overrides, per_method, seeds)


def is_builtin_part(name: str) -> bool:
    """Whether `name` is `default`, a flag or of a sweep point's form (names a config may not redefine)."""
    return name == "default" or name in FLAGS or SWEEP_PART.fullmatch(name) is not None


def _part(token: str, variant: str, named: dict) -> Variant:
    if token in FLAGS:
        methods, overrides = FLAGS[token]
        return Variant(token, frozenset(methods), dict(overrides))
    if token in named:
        spec = named[token]
        seeds = frozenset(int(s) for s in spec["seeds"]) if spec.get("seeds") is not None else None
        return Variant(token, frozenset(spec["methods"]), dict(spec["overrides"]),
                       {m: dict(o) for m, o in (spec.get("method_overrides") or {}).items()}, seeds)
    match = SWEEP_PART.fullmatch(token)
    if not match or match.group(1) not in SWEEPS:
        allowed = sorted(FLAGS) + sorted(named) + [f"{p}<number>" for p in SWEEPS]
        raise ConfigError(f"variant {variant!r}: unknown part {token!r}; allowed 'default' or parts {allowed} joined by '_'")
    try:
        point = sweep_point(match.group(1), float(match.group(2)))
    except ConfigError as err:
        raise ConfigError(f"variant {variant!r}: {err}") from None
    if point.name != token:  # one folder per cell: alpha0.50 and alpha0.5 would train the same cell twice
        raise ConfigError(f"variant {variant!r}: write the part {token!r} as {point.name!r}")
    return point


def parse_variant(variant: str, cfg: dict | None = None) -> Variant:
    """The variant a user names (in the config's `variants`, or a run's path); ConfigError if malformed.
    Parts are the built-in ones and the config's `named_variants`."""
    if variant == "default":
        return default_variant()
    named = (cfg or {}).get("named_variants") or {}
    return combined([_part(token, variant, named) for token in variant.split("_")])


def describe_variant(variant: str, cfg: dict | None = None) -> str:
    """A variant in words: each named part by its description (else its overrides), each built-in part by
    its overrides (`eta=0.0`), joined by ', '; 'as configured' for `default`."""
    if variant == "default":
        return "as configured"
    named = (cfg or {}).get("named_variants") or {}
    words = []
    for token in variant.split("_"):
        part = _part(token, variant, named)
        text = named.get(token, {}).get("description")
        words.append(text or ", ".join(f"{k}={x}" for k, x in part.overrides.items()))
    return ", ".join(words)


def figure_variants(cfg: dict, fig: str) -> list[Variant]:
    """The variants figure `fig` reads, from its spec in `cfg["figures"]`: Figs. 1 and 4 sweep alpha over
    `alphas`, Fig. 5 eta over `etas`, Fig. 6 compares CGCIVL with its two ablations, Fig. 3 maps the values
    of its one `variant`, the learning curves read Table 1's runs."""
    spec = cfg["figures"][fig]
    if fig in ("fig1", "fig4"):
        return [sweep_point("alpha", a) for a in spec["alphas"]]
    if fig == "fig5":
        return [sweep_point("eta", e) for e in spec["etas"]]
    if fig == "fig6":
        return [parse_variant(name) for name in ("default", "nohf", "noqd")]
    if fig == "fig3":
        return [parse_variant(spec["variant"], cfg)]
    return [default_variant()]
