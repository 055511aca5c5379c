"""The files a config is read against: the repository's hyperparameter and protocol YAML, the JSON schema,
and the error every check raises."""
from __future__ import annotations

import copy
import functools
from pathlib import Path

import yaml

REPO_ROOT = Path(__file__).resolve().parents[2]
CONFIG_DIR = REPO_ROOT / "config"
SCHEMA_PATH = REPO_ROOT / "workflow" / "schemas" / "config.schema.yaml"


class ConfigError(ValueError):
    """A configuration that must not start a run; the message names the key and what is allowed."""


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
