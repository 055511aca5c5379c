"""A dataset's check against OGBench's collection protocol, recorded in its sidecar before anything trains on it.

Beyond the format (cgcivl.data.format validates keys, dtypes and terminals), a dataset of the right shape can
still be useless: an expert that does not walk, an oracle that never grasps. The check records, per split:
episode count and lengths against the protocol, observation and action shapes against the env and their
ranges, and the share of episodes in which something moves: for a maze the agent (net displacement from
the episode's start of at least one maze cell), for manipulation each object (a cube's position by 2 cm, the
drawer or window by 2 cm, a button's state toggled). OGBench's play oracles move objects throughout an
episode and its maze commands cross several cells, so at OGBench's episode lengths a share below
MIN_MOVING_SHARE stops the dataset (`gate`).
"""
from __future__ import annotations

import numpy as np

MIN_MOVING_SHARE = 0.5
GATE_MIN_STEPS = 200       # episodes shorter than this (the tests' tiny datasets) are recorded, not gated
OBJECT_MOVE_M = 0.02       # metres: a cube is 4 cm wide; the drawer slides 16 cm and the window 20 cm


def episode_bounds(terminals: np.ndarray) -> list[tuple[int, int]]:
    """(start, end) row ranges of the episodes, each end exclusive."""
    ends = np.flatnonzero(np.asarray(terminals, bool)) + 1
    starts = np.concatenate([[0], ends[:-1]])
    return list(zip(starts.tolist(), ends.tolist()))


def _range(x: np.ndarray) -> dict:
    return {"min": float(x.min()), "max": float(x.max())}


def moving_objects(env) -> dict[str, tuple[str, int]]:
    """The env's movable things, name -> (kind, qpos address): 'free' joints (their xyz), 'slide' joints.
    Arm joints (`ur5e/...`) and the maze agent's own joints are left out; a maze returns {}."""
    model = getattr(env.unwrapped, "_model", None)
    if model is None or not hasattr(env.unwrapped, "_arm_joint_ids"):
        return {}
    objects = {}
    for j in range(model.njnt):
        joint = model.joint(j)
        if joint.name.startswith("ur5e/") or joint.name.startswith("buttonbox_joint"):
            continue  # buttons are read from button_states: their joints spring back after a press
        kind = {0: "free", 2: "slide"}.get(int(model.jnt_type[j]))
        if kind is not None:
            objects[joint.name] = (kind, int(joint.qposadr[0]))
    return objects


def moved_share(arrays: dict, bounds: list[tuple[int, int]], objects: dict, maze_unit: float | None) -> dict:
    """Share of episodes in which each movable thing moves, and in which anything does ('any')."""
    qpos = arrays["qpos"]
    moved = {}
    if maze_unit is not None:
        moved["agent"] = [np.linalg.norm(qpos[s:e, :2] - qpos[s, :2], axis=1).max() >= maze_unit for s, e in bounds]
    for name, (kind, adr) in objects.items():
        width = 3 if kind == "free" else 1
        moved[name] = [np.linalg.norm(qpos[s:e, adr:adr + width] - qpos[s, adr:adr + width], axis=1).max()
                       >= OBJECT_MOVE_M for s, e in bounds]
    if "button_states" in arrays:
        buttons = arrays["button_states"]
        moved["buttons"] = [bool((buttons[s:e] != buttons[s]).any()) for s, e in bounds]
    if not moved:
        return {}
    share = {name: float(np.mean(flags)) for name, flags in moved.items()}
    share["any"] = float(np.mean(np.any(np.array(list(moved.values())), axis=0)))
    return share


def check(arrays: dict, expect: dict, env) -> dict:
    """The record of one split: what the protocol (`expect`: fmt.expectations) and the env ask, what the
    file has."""
    bounds = episode_bounds(arrays["terminals"])
    lengths = np.array([e - s for s, e in bounds])
    maze_unit = getattr(env.unwrapped, "_maze_unit", None)
    return {
        "episodes": {"count": len(bounds), "expected": expect.get("num_episodes")},
        "episode_steps": {"min": int(lengths.min()), "max": int(lengths.max()),
                          "cap": expect.get("max_episode_steps")},
        "observations": {"shape": list(arrays["observations"].shape[1:]),
                         "env_shape": list(env.observation_space.shape), **_range(arrays["observations"])},
        "actions": {"shape": list(arrays["actions"].shape[1:]), "env_shape": list(env.action_space.shape),
                    **_range(arrays["actions"]), "env_low": float(np.min(env.action_space.low)),
                    "env_high": float(np.max(env.action_space.high))},
        "moved_share": moved_share(arrays, bounds, moving_objects(env), maze_unit),
        "min_moving_share": MIN_MOVING_SHARE,
    }


def failures(record: dict, gated: bool = True) -> list[str]:
    """What in `record` breaks the protocol; the moving share only where `gated` and episodes are long."""
    out = []
    acts = record["actions"]
    if acts["min"] < acts["env_low"] or acts["max"] > acts["env_high"]:
        out.append(f"actions span [{acts['min']:.3f}, {acts['max']:.3f}], outside the env's "
                   f"[{acts['env_low']}, {acts['env_high']}]")
    if record["observations"]["shape"] != record["observations"]["env_shape"]:
        out.append(f"observations have shape {record['observations']['shape']}, the env's is "
                   f"{record['observations']['env_shape']}")
    steps = record["episode_steps"]
    share = record["moved_share"].get("any")
    if gated and share is not None and steps["min"] >= GATE_MIN_STEPS and share < MIN_MOVING_SHARE:
        out.append(f"something moves in only {share:.0%} of episodes ({record['moved_share']}), below "
                   f"{MIN_MOVING_SHARE:.0%}: the behaviour policy (expert or oracle) does not do its task")
    return out
