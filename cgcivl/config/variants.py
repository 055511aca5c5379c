"""The variant grammar: `default`, or parts joined by '_' (`nohf`, `alpha0.5`, `noqd_eta0.1`), each a set of
hyperparameter overrides and the methods it applies to."""
from __future__ import annotations

import re

import numpy as np

from cgcivl.config.sources import ConfigError, agent_defaults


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


def sweep_variant(prefix: str, value: float) -> str:
    """The variant name of one sweep value: ('alpha', 0.5) -> 'alpha0.5', ('eta', 1.0) -> 'eta1'."""
    return f"{prefix}{np.format_float_positional(float(value), trim='-')}"
