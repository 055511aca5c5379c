"""OGBench's dataset file format: write, validate, load.

A dataset is `<dataset>.npz` (training) and `<dataset>-val.npz` (validation). Keys: `observations`
float32 [N, ob_dim], `actions` float32 [N, act_dim], `terminals` bool (True on the last step of each
episode), `qpos`, `qvel` float32, and `button_states` int64 for scene and puzzle. Row t holds the
observation before step t and the action taken there.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from cgcivl import io

REQUIRED = {"observations": np.float32, "actions": np.float32, "terminals": np.bool_,
            "qpos": np.float32, "qvel": np.float32}
OPTIONAL = {"button_states": np.int64}
FLOAT_KEYS = ("observations", "actions", "qpos", "qvel")


class DatasetError(ValueError):
    """A dataset file that must not be used; the message names the file and what is wrong."""


def to_arrays(episodes: list[dict[str, list]]) -> dict[str, np.ndarray]:
    """Concatenate per-episode step lists into OGBench's flat arrays (terminal on each last step)."""
    keys = [k for k in episodes[0] if k != "terminals"]
    out = {k: np.concatenate([np.asarray(ep[k]) for ep in episodes]) for k in keys}
    terminals = []
    for ep in episodes:
        t = np.zeros(len(ep["observations"]), dtype=bool)
        t[-1] = True
        terminals.append(t)
    out["terminals"] = np.concatenate(terminals)
    dtypes = {**REQUIRED, **OPTIONAL}
    return {k: v.astype(dtypes[k]) for k, v in out.items()}


def save(path, arrays: dict[str, np.ndarray]) -> None:
    validate_arrays(arrays, source=str(path))
    io.save_npz(path, arrays)


def validate_arrays(arrays, source: str, num_episodes: int | None = None,
                    max_episode_steps: int | None = None, ob_dim: int | None = None,
                    act_dim: int | None = None) -> None:
    """Raise DatasetError naming `source` unless `arrays` is a well-formed OGBench dataset."""
    def fail(reason):
        raise DatasetError(f"{source}: {reason}")

    missing = sorted(set(REQUIRED) - set(arrays))
    if missing:
        fail(f"missing keys {missing}; an OGBench dataset has {sorted(REQUIRED)}")
    # Files this project writes have exactly REQUIRED's dtypes; OGBench's own files are read with OGBench's
    # loader, which casts, so any float for the float keys and 0/1 terminals are accepted.
    for key in FLOAT_KEYS:
        if arrays[key].dtype.kind != "f":
            fail(f"key '{key}' has dtype {arrays[key].dtype}, expected a float type (float32)")
    if arrays["terminals"].dtype != np.bool_ and not np.isin(arrays["terminals"], (0, 1)).all():
        fail(f"key 'terminals' has values other than 0/1 (dtype {arrays['terminals'].dtype}, expected bool)")
    if "button_states" in arrays and arrays["button_states"].dtype.kind not in "iu":
        fail(f"key 'button_states' has dtype {arrays['button_states'].dtype}, expected int64")
    n = len(arrays["observations"])
    if n == 0:
        fail("no transitions")
    for key in arrays:
        if len(arrays[key]) != n:
            fail(f"key '{key}' has {len(arrays[key])} rows, observations has {n}")
    for key in ("observations", "actions", "qpos", "qvel"):
        if not np.isfinite(arrays[key]).all():
            bad = int(np.argwhere(~np.isfinite(arrays[key]))[0][0])
            fail(f"key '{key}' has a non-finite value at row {bad}")
    terminals = arrays["terminals"].astype(bool)
    if not terminals[-1]:
        fail("the last episode has no terminal (truncated file?)")
    ends = np.flatnonzero(terminals)
    lengths = np.diff(np.concatenate([[-1], ends]))
    if (lengths < 2).any():
        fail("an episode has fewer than 2 steps (no transition)")
    if num_episodes is not None and len(ends) != num_episodes:
        fail(f"{len(ends)} episodes, expected {num_episodes}")
    if max_episode_steps is not None and lengths.max() > max_episode_steps:
        fail(f"an episode has {lengths.max()} steps, over the cap of {max_episode_steps}")
    if ob_dim is not None and arrays["observations"].shape[1:] != (ob_dim,):
        fail(f"observations have shape {arrays['observations'].shape[1:]}, the env's is ({ob_dim},)")
    if act_dim is not None and arrays["actions"].shape[1:] != (act_dim,):
        fail(f"actions have shape {arrays['actions'].shape[1:]}, the env's is ({act_dim},)")


def read_arrays(path) -> dict[str, np.ndarray]:
    """A dataset file's arrays; a DatasetError naming the file where it is missing or unreadable."""
    path = Path(path)
    if not path.exists():
        raise DatasetError(f"{path}: file does not exist")
    try:
        with np.load(path) as f:
            return {k: f[k] for k in f.files}
    except Exception as err:  # a truncated zip raises many kinds of errors
        raise DatasetError(f"{path}: cannot be read as .npz ({err})") from err


def validate_file(path, **expect) -> dict[str, np.ndarray]:
    """`path`'s arrays, once validated (validate_arrays)."""
    arrays = read_arrays(path)
    validate_arrays(arrays, source=str(path), **expect)
    return arrays


def sidecar_path(path) -> Path:
    """The JSON sidecar a dataset's training file was written with (`<file>.json`); it also lists the
    validation file."""
    path = Path(path)
    return path.with_name(path.name.replace("-val.npz", ".npz") + ".json")


def check_sidecar(path) -> dict | None:
    """`path`'s bytes against the sha256 its sidecar recorded when the file was made: a file changed since
    (a flipped byte, a truncation, a copy over it) raises DatasetError naming the file and both hashes. The
    sidecar is only read, never rewritten. Returns the sidecar; None where there is none (a file made
    outside this pipeline)."""
    path, sidecar = Path(path), sidecar_path(path)
    if not sidecar.exists():
        return None
    record = json.loads(sidecar.read_text())
    expected = record.get("files", {}).get(path.name, {}).get("sha256")
    if expected is None:
        raise DatasetError(f"{path}: its sidecar {sidecar} records no sha256 for it")
    actual = io.sha256(path)
    if actual != expected:
        raise DatasetError(f"{path}: changed since it was made: sha256 {actual}, its sidecar {sidecar} "
                           f"recorded {expected}; delete the file and its sidecar to generate it again")
    return record


def expectations(protocol: dict, env=None, split: str = "train") -> dict:
    """What `validate_file` checks a file of `protocol` against (episode count and cap; the env's spaces)."""
    expect = {"num_episodes": protocol[f"num_{split}_episodes"], "max_episode_steps": protocol["max_episode_steps"]}
    if env is not None:
        expect.update(ob_dim=env.observation_space.shape[0], act_dim=env.action_space.shape[0])
    return expect


def val_path(path) -> Path:
    path = Path(path)
    return path.with_name(path.name.replace(".npz", "-val.npz"))
