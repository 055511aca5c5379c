"""Goal-conditioned batches, sampled on device from index arrays (jittable, no host work).

Follows OGBench's GCDataset: a goal is the current state (prob p_cur), a future state of the same
trajectory (p_traj; geometric offsets with success probability 1 - discount, or uniform over the rest of
the trajectory), or a uniformly random dataset state (the rest). This is the mixture p_m of Eq. (4) with
the current-state goals OGBench adds. Reward and mask follow OGBench: with `gc_negative`, reward 0 and
mask 0 when the goal index equals the state index, else reward -1 and mask 1.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

GOAL_CURRENT, GOAL_TRAJECTORY, GOAL_RANDOM = 0, 1, 2


class GCData(NamedTuple):
    """A dataset on device. Row t is a valid transition (observations[t], actions[t], next_observations[t]);
    `traj_end[t]` is the row of the last valid transition of t's trajectory."""
    observations: jax.Array
    next_observations: jax.Array
    actions: jax.Array
    traj_end: jax.Array

    @property
    def size(self) -> int:
        return self.observations.shape[0]


def from_ogbench(d: dict) -> GCData:
    """From the dict of `ogbench.utils.load_dataset(path, compact_dataset=False)`, where `terminals` marks
    the last valid transition of each trajectory."""
    terminal_locs = np.flatnonzero(d["terminals"] > 0)
    rows = np.arange(len(d["observations"]))
    traj_end = terminal_locs[np.searchsorted(terminal_locs, rows)]
    return GCData(
        observations=jnp.asarray(d["observations"], jnp.float32),
        next_observations=jnp.asarray(d["next_observations"], jnp.float32),
        actions=jnp.asarray(d["actions"], jnp.float32),
        traj_end=jnp.asarray(traj_end, jnp.int32),
    )


def load(path) -> GCData:
    """Load an OGBench-format file with OGBench's own loader."""
    from ogbench.utils import load_dataset

    return from_ogbench(load_dataset(str(path), compact_dataset=False))


@dataclass(frozen=True)
class GoalSpec:
    """Which goals a loss sees (hashable: it is static under jit)."""
    p_curgoal: float
    p_trajgoal: float
    p_randomgoal: float
    geom_sample: bool
    discount: float

    @classmethod
    def from_hp(cls, hp: dict, prefix: str) -> "GoalSpec":
        return cls(hp[f"{prefix}_p_curgoal"], hp[f"{prefix}_p_trajgoal"], hp[f"{prefix}_p_randomgoal"],
                   hp[f"{prefix}_geom_sample"], hp["discount"])


def goal_kinds(key, shape, spec: GoalSpec) -> jax.Array:
    """Per row, GOAL_CURRENT / GOAL_TRAJECTORY / GOAL_RANDOM, drawn as OGBench draws them: first
    trajectory-vs-random with p_traj / (1 - p_cur), then current with p_cur on top."""
    k_traj, k_cur = jax.random.split(key)
    p_traj_given_not_cur = spec.p_trajgoal / (1.0 - spec.p_curgoal + 1e-6)
    kind = jnp.where(jax.random.uniform(k_traj, shape) < p_traj_given_not_cur, GOAL_TRAJECTORY, GOAL_RANDOM)
    return jnp.where(jax.random.uniform(k_cur, shape) < spec.p_curgoal, GOAL_CURRENT, kind)


def future_idxs(key, data: GCData, idxs, spec: GoalSpec) -> jax.Array:
    """A later row of the same trajectory (the last one if the offset runs past its end)."""
    end = data.traj_end[idxs]
    if spec.geom_sample:
        offsets = jax.random.geometric(key, 1.0 - spec.discount, idxs.shape)  # in [1, inf)
        return jnp.minimum(idxs + offsets.astype(idxs.dtype), end)
    u = jax.random.uniform(key, idxs.shape)  # in [0, 1)
    return jnp.round(jnp.minimum(idxs + 1, end) * u + end * (1.0 - u)).astype(idxs.dtype)


def sample_goal_idxs(key, data: GCData, idxs, spec: GoalSpec) -> jax.Array:
    k_kind, k_future, k_random = jax.random.split(key, 3)
    kind = goal_kinds(k_kind, idxs.shape, spec)
    random = jax.random.randint(k_random, idxs.shape, 0, data.size, dtype=idxs.dtype)
    future = future_idxs(k_future, data, idxs, spec)
    return jnp.select([kind == GOAL_CURRENT, kind == GOAL_TRAJECTORY], [idxs, future], random)


@dataclass(frozen=True)
class BatchSpec:
    batch_size: int
    value: GoalSpec
    actor: GoalSpec
    gc_negative: bool
    subgoal_steps: int | None = None  # set for hierarchical agents (HIQL, CGCIVL)
    # Further goal sets an agent asks for by name: batch["<name>_goals"] (CGCIVL: distillation, random).
    extra_goals: tuple[tuple[str, GoalSpec], ...] = ()

    @classmethod
    def from_hp(cls, hp: dict, extra_goals: tuple[tuple[str, GoalSpec], ...] = ()) -> "BatchSpec":
        return cls(hp["batch_size"], GoalSpec.from_hp(hp, "value"), GoalSpec.from_hp(hp, "actor"),
                   hp["gc_negative"], hp.get("subgoal_steps"), extra_goals)


def hierarchical_goal_idxs(key, data: GCData, idxs, spec: GoalSpec, subgoal_steps: int) -> dict:
    """OGBench's HGCDataset. Low level: the state `subgoal_steps` ahead (clipped to the trajectory end).
    High level: a goal from the trajectory's future (p = 1 - p_random) or a random state, and as target the
    state `subgoal_steps` ahead on the way to that goal (for a random goal: `subgoal_steps` ahead)."""
    k_future, k_random, k_pick = jax.random.split(key, 3)
    end = data.traj_end[idxs]
    low = jnp.minimum(idxs + subgoal_steps, end)
    traj_goal = future_idxs(k_future, data, idxs, spec)
    random_goal = jax.random.randint(k_random, idxs.shape, 0, data.size, dtype=idxs.dtype)
    pick_random = jax.random.uniform(k_pick, idxs.shape) < spec.p_randomgoal
    return {
        "low_actor_goal_idxs": low,
        "high_actor_goal_idxs": jnp.where(pick_random, random_goal, traj_goal),
        "high_actor_target_idxs": jnp.where(pick_random, low, jnp.minimum(idxs + subgoal_steps, traj_goal)),
    }


def sample_batch(key, data: GCData, spec: BatchSpec) -> dict:
    k_idx, k_value, k_actor, k_hier = jax.random.split(key, 4)
    idxs = jax.random.randint(k_idx, (spec.batch_size,), 0, data.size, dtype=jnp.int32)
    value_goal_idxs = sample_goal_idxs(k_value, data, idxs, spec.value)
    actor_goal_idxs = sample_goal_idxs(k_actor, data, idxs, spec.actor)
    success = (idxs == value_goal_idxs).astype(jnp.float32)
    batch = {
        "observations": data.observations[idxs],
        "next_observations": data.next_observations[idxs],
        "actions": data.actions[idxs],
        "value_goals": data.observations[value_goal_idxs],
        "actor_goals": data.observations[actor_goal_idxs],
        "rewards": success - (1.0 if spec.gc_negative else 0.0),
        "masks": 1.0 - success,
        "idxs": idxs,
        "value_goal_idxs": value_goal_idxs,
        "actor_goal_idxs": actor_goal_idxs,
    }
    for i, (name, goal_spec) in enumerate(spec.extra_goals):
        rows = sample_goal_idxs(jax.random.fold_in(k_hier, i + 1), data, idxs, goal_spec)
        batch[f"{name}_goals"] = data.observations[rows]
        batch[f"{name}_goal_idxs"] = rows
        # Section 3's in-trajectory pairs: the goal is the state itself or a later one of its trajectory
        batch[f"{name}_goal_in_trajectory"] = (data.traj_end[rows] == data.traj_end[idxs]) & (rows >= idxs)
    if spec.subgoal_steps is not None:
        hier = hierarchical_goal_idxs(k_hier, data, idxs, spec.actor, spec.subgoal_steps)
        batch.update(hier)
        for name, rows in hier.items():
            batch[name.replace("_idxs", "s")] = data.observations[rows]
    return batch
