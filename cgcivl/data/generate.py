"""Generate one dataset (training and validation files) by its family's protocol, with a JSON sidecar."""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from cgcivl import io
from cgcivl.data import format as fmt
from cgcivl.data import locomaze

GENERATORS = {"locomaze": locomaze.collect}


def generate(protocol: dict, train_path, show_progress: bool = True) -> dict:
    """Collect `num_train_episodes` + `num_val_episodes` episodes in one seeded stream (as OGBench does),
    write `train_path`, its `-val.npz` sibling and `<train_path>.json`; return the sidecar."""
    family = protocol["generator"]
    if family not in GENERATORS:
        raise ValueError(f"{protocol['dataset']}: generator {family!r} not available; have {sorted(GENERATORS)}")
    train_path = Path(train_path)
    n_train, n_val = protocol["num_train_episodes"], protocol["num_val_episodes"]
    np.random.seed(protocol["seed"])
    start = time.perf_counter()
    total = (n_train + n_val) * protocol["max_episode_steps"]
    with tqdm(total=total, desc=f"collect {protocol['dataset']}", unit="step", disable=not show_progress,
              mininterval=2.0) as bar:
        episodes = GENERATORS[family](protocol, n_train + n_val, progress=bar.update)
    wall = time.perf_counter() - start
    splits = {train_path: episodes[:n_train], fmt.val_path(train_path): episodes[n_train:]}
    files = {}
    for path, eps in splits.items():
        arrays = fmt.to_arrays(eps)
        fmt.save(path, arrays)
        files[path.name] = {"episodes": len(eps), "transitions": int(len(arrays["observations"])),
                            "sha256": io.sha256(path)}
    steps = sum(f["transitions"] for f in files.values())
    sidecar = {"protocol": protocol, "source": "generated", "files": files, "wall_time_s": wall,
               "steps_per_s": steps / wall, "created": io.utc_now(), **io.provenance()}
    io.save_json(str(train_path) + ".json", sidecar)
    return sidecar
