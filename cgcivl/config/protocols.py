"""Dataset collection protocols and the low-level experts some mazes are collected with."""
from __future__ import annotations

import copy

from cgcivl.config.sources import dataset_protocols, expert_defaults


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


def expert_train_hp(cfg: dict, kind: str) -> dict:
    """An expert's training settings: without the gate's, so that changing the check retrains nothing."""
    return {k: v for k, v in expert_hp(cfg, kind).items() if k != "gate"}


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
