"""Soft actor-critic (Haarnoja et al., 2018) for OGBench's low-level locomotion experts.

OGBench collects its ant and humanoid maze datasets with an expert that walks in a commanded direction:
SAC trained in `online-{ant,humanoid}-xy-v0`, whose observation is the proprioceptive state without xy
followed by a unit direction z (redrawn every 100 / 200 steps) and whose reward is the displacement along
z (humanoid: times a standing bonus). The settings (config/experts.yaml) are OGBench's published ones.

Learning runs on device: the replay buffer is a pytree of fixed-size arrays, and every chunk of
`env_steps_per_chunk` host env steps is followed by one compiled `lax.scan` that writes the chunk into
the buffer and runs its `env_steps_per_chunk / update_every` gradient steps. The policy that acts therefore
lags the learner by at most one chunk (10 steps by default), where a step-by-step loop lags by none: a
deliberate trade of host round trips for a negligible change of the data.

Losses (one Adam step on their sum; the stop-gradients keep each loss on its own parameters):
  critic:      (Q_i(s, a) - [r + gamma * m * (agg_j Qbar_j(s', a') - alpha * log pi(a'|s'))])^2, a' ~ pi(s')
  actor:       alpha * log pi(a|s) - agg_j Q_j(s, a),  a ~ pi(s) (reparameterised, tanh-squashed)
  temperature: -log alpha * (log pi(a|s) + target_entropy),  target_entropy = multiplier * dim(A)
with agg = min (ant) or mean (humanoid) over the twin critics.
"""
from __future__ import annotations

import functools
import json
import time
from pathlib import Path
from typing import Callable, NamedTuple

import flax.linen as nn
import gymnasium
import jax
import jax.numpy as jnp
import numpy as np
import optax
import pandas as pd
from flax import serialization

from cgcivl import io, nets
from cgcivl.config import check_expert_hp
from cgcivl.agents import common

# The directional env each expert kind learns in, and how often its wrapper redraws the direction.
XY_ENVS = {"ant": ("online-ant-v0", 100), "humanoid": ("online-humanoid-v0", 200)}


# ------------------------------------------------------------------------------------------- networks
class TanhGaussianActor(nn.Module):
    """a = tanh(u), u ~ N(mu(s), diag(sigma(s)^2)); returns (mu, log sigma), log sigma clipped."""
    hidden_dims: tuple
    action_dim: int
    log_std_min: float = -5.0
    log_std_max: float = 2.0

    @nn.compact
    def __call__(self, observations):
        x = nets.MLP(self.hidden_dims, activate_final=True)(observations)
        mean = nn.Dense(self.action_dim, kernel_init=nets.default_init(1e-2))(x)
        log_std = nn.Dense(self.action_dim, kernel_init=nets.default_init(1e-2))(x)
        return mean, jnp.clip(log_std, self.log_std_min, self.log_std_max)


class TwinCritic(nn.Module):
    """Q_1(s, a), Q_2(s, a) from two independent MLPs on [s; a]: shape [2, B]."""
    hidden_dims: tuple
    layer_norm: bool = False

    @nn.compact
    def __call__(self, observations, actions):
        x = jnp.concatenate([observations, actions], axis=-1)
        q = nets.ensemble(nets.MLP, 2)((*self.hidden_dims, 1), layer_norm=self.layer_norm)(x)
        return q.squeeze(-1)


def tanh_sample(key, mean, log_std):
    """A reparameterised squashed sample and its log-density (change of variables through tanh)."""
    u = mean + jnp.exp(log_std) * jax.random.normal(key, mean.shape)
    # log(1 - tanh(u)^2) = 2 * (log 2 - u - softplus(-2u)), stable for large |u|.
    log_det = jnp.sum(2.0 * (jnp.log(2.0) - u - jax.nn.softplus(-2.0 * u)), axis=-1)
    return jnp.tanh(u), nets.gaussian_log_prob(mean, log_std, u) - log_det


def aggregate(qs, how: str):
    return qs.min(axis=0) if how == "min" else qs.mean(axis=0)


# ------------------------------------------------------------------------------------------- agent
class Buffer(NamedTuple):
    """A replay buffer on device: fixed-size arrays, a write position and the number of valid rows."""
    data: dict
    pos: jax.Array
    size: jax.Array


def empty_buffer(capacity: int, ob_dim: int, act_dim: int) -> Buffer:
    shapes = {"observations": ob_dim, "actions": act_dim, "rewards": None, "masks": None,
              "next_observations": ob_dim}
    data = {k: jnp.zeros((capacity,) if d is None else (capacity, d), jnp.float32) for k, d in shapes.items()}
    return Buffer(data, jnp.zeros((), jnp.int32), jnp.zeros((), jnp.int32))


def buffer_insert(buffer: Buffer, chunk: dict) -> Buffer:
    """Write a chunk of rows at the write position, wrapping around (oldest rows are overwritten)."""
    capacity = buffer.data["rewards"].shape[0]
    n = chunk["rewards"].shape[0]
    idx = (buffer.pos + jnp.arange(n)) % capacity
    data = {k: v.at[idx].set(chunk[k]) for k, v in buffer.data.items()}
    return Buffer(data, (buffer.pos + n) % capacity, jnp.minimum(buffer.size + n, capacity))


class SAC:
    """Networks and losses of one expert; `hp` is a config/experts.yaml entry."""

    def __init__(self, hp: dict, ob_dim: int, act_dim: int):
        self.hp, self.ob_dim, self.act_dim = hp, ob_dim, act_dim
        self.actor = TanhGaussianActor(tuple(hp["actor_hidden_dims"]), act_dim)
        self.critic = TwinCritic(tuple(hp["critic_hidden_dims"]), hp["critic_layer_norm"])
        self.log_alpha = nets.Scalar(float(np.log(hp["init_temperature"])))
        self.target_entropy = hp["target_entropy_multiplier"] * act_dim
        self.optimizer = optax.adam(hp["lr"])

    def init(self, key) -> common.State:
        k_actor, k_critic, k_state = jax.random.split(key, 3)
        ob, act = jnp.zeros((1, self.ob_dim)), jnp.zeros((1, self.act_dim))
        params = {"actor": self.actor.init(k_actor, ob)["params"],
                  "critic": self.critic.init(k_critic, ob, act)["params"],
                  "log_alpha": self.log_alpha.init(k_state)["params"]}
        return common.init_state(k_state, params, ("critic",), self.optimizer)

    def loss(self, params, target_params, batch, rng):
        hp = self.hp
        k_next, k_pi = jax.random.split(rng)
        alpha = jnp.exp(params["log_alpha"]["value"])
        sg_alpha = jax.lax.stop_gradient(alpha)

        # Critic: soft Bellman backup through the target critic; the actor is not trained by it.
        next_mean, next_log_std = self.actor.apply({"params": jax.lax.stop_gradient(params["actor"])},
                                                   batch["next_observations"])
        next_actions, next_log_prob = tanh_sample(k_next, next_mean, next_log_std)
        next_q = aggregate(self.critic.apply({"params": target_params["critic"]}, batch["next_observations"],
                                             next_actions), hp["q_aggregation"])
        if hp["backup_entropy"]:
            next_q = next_q - sg_alpha * next_log_prob
        target_q = batch["rewards"] + hp["discount"] * batch["masks"] * next_q
        qs = self.critic.apply({"params": params["critic"]}, batch["observations"], batch["actions"])
        critic_loss = ((qs - target_q) ** 2).mean()

        # Actor: through a critic whose parameters do not move with this loss.
        mean, log_std = self.actor.apply({"params": params["actor"]}, batch["observations"])
        actions, log_prob = tanh_sample(k_pi, mean, log_std)
        q_pi = aggregate(self.critic.apply({"params": jax.lax.stop_gradient(params["critic"])},
                                           batch["observations"], actions), hp["q_aggregation"])
        actor_loss = (sg_alpha * log_prob - q_pi).mean()

        # Temperature: towards the target entropy.
        entropy = -jax.lax.stop_gradient(log_prob).mean()
        alpha_loss = alpha * (entropy - self.target_entropy)

        info = {"critic_loss": critic_loss, "actor_loss": actor_loss, "alpha": alpha, "entropy": entropy,
                "q_mean": qs.mean()}
        return critic_loss + actor_loss + alpha_loss, info

    def update(self, state: common.State, batch) -> tuple[common.State, dict]:
        return common.apply_gradients(state, self.loss, batch, self.optimizer, self.hp["tau"])

    def explore(self, params, observation, key):
        """A sampled action for one observation, and the next key (one dispatch per env step)."""
        key, sample_key = jax.random.split(key)
        mean, log_std = self.actor.apply({"params": params["actor"]}, observation[None])
        return tanh_sample(sample_key, mean, log_std)[0][0], key


def make_train_chunk(agent: SAC, num_updates: int) -> Callable:
    """(state, buffer, chunk) -> (state, buffer, mean metrics): insert the chunk, then `num_updates`
    gradient steps on uniform minibatches of the buffer, as one compiled scan."""
    batch_size = agent.hp["batch_size"]

    @functools.partial(jax.jit, donate_argnums=(0, 1))
    def train_chunk(state, buffer, chunk):
        buffer = buffer_insert(buffer, chunk)

        def step(state, _):  # the buffer is a constant of the scan, not carried through it
            rng, k_idx = jax.random.split(state.rng)
            idx = jax.random.randint(k_idx, (batch_size,), 0, buffer.size)
            batch = jax.tree_util.tree_map(lambda x: x[idx], buffer.data)
            return agent.update(state._replace(rng=rng), batch)

        state, infos = jax.lax.scan(step, state, None, length=num_updates)
        return state, buffer, jax.tree_util.tree_map(jnp.mean, infos)

    return train_chunk


# ------------------------------------------------------------------------------------------- envs
def make_xy_env(kind: str, resample_interval: int | None = None):
    """OGBench's `online-<kind>-xy-v0`: the locomotion env wrapped with its directional wrapper."""
    import ogbench.online_locomotion  # noqa: F401  (registers the envs)
    from ogbench.online_locomotion.wrappers import DMCHumanoidXYWrapper, GymXYWrapper

    if kind not in XY_ENVS:
        raise ValueError(f"expert kind {kind!r}: allowed {sorted(XY_ENVS)}")
    env_id, default_interval = XY_ENVS[kind]
    wrapper = DMCHumanoidXYWrapper if kind == "humanoid" else GymXYWrapper
    return wrapper(gymnasium.make(env_id), resample_interval=resample_interval or default_interval)


def _seed_env(env, seed: int) -> None:
    # The wrappers draw directions from NumPy's global RNG.
    np.random.seed(seed)
    env.reset(seed=seed)
    env.action_space.seed(seed)


# ------------------------------------------------------------------------------------------- training
def train(kind: str, hp: dict, seed: int, out_dir, log=print) -> dict:
    """Train an expert; write `params.msgpack`, `curve.parquet` (episode returns and losses by step) and
    `expert.json` (settings, dims, provenance) under `out_dir`, each atomically. Returns the record."""
    check_expert_hp(hp)
    out_dir = Path(out_dir)
    env = make_xy_env(kind)
    _seed_env(env, seed)
    ob_dim, act_dim = env.observation_space.shape[0], env.action_space.shape[0]
    agent = SAC(hp, ob_dim, act_dim)
    state = agent.init(jax.random.PRNGKey(seed))
    buffer = empty_buffer(min(hp["buffer_size"], hp["train_steps"]), ob_dim, act_dim)
    chunk_len = hp["env_steps_per_chunk"]
    train_chunk = make_train_chunk(agent, chunk_len // hp["update_every"])
    explore = jax.jit(agent.explore)
    store = jax.jit(buffer_insert, donate_argnums=0)  # in place: an eager insert would copy the buffer
    provenance = io.provenance()  # of the code that trains, taken before training starts
    act_key = jax.random.PRNGKey(seed + 1)

    rows, returns, ep_return = [], [], 0.0
    ob, _ = env.reset()
    start = time.perf_counter()
    metrics = {}
    for chunk_start in range(0, hp["train_steps"], chunk_len):
        chunk = {k: [] for k in ("observations", "actions", "rewards", "masks", "next_observations")}
        for t in range(chunk_start, chunk_start + chunk_len):
            if t < hp["seed_steps"]:
                action = env.action_space.sample()
            else:
                action, act_key = explore(state.params, ob.astype(np.float32), act_key)
                action = np.asarray(action)
            next_ob, reward, terminated, truncated, _ = env.step(action)
            for key, value in zip(chunk, (ob, action, reward, 1.0 - float(terminated), next_ob)):
                chunk[key].append(value)
            ep_return += reward
            ob = next_ob
            if terminated or truncated:
                returns.append(ep_return)
                ep_return, (ob, _) = 0.0, env.reset()
        chunk = {k: np.asarray(v, np.float32) for k, v in chunk.items()}
        if chunk_start + chunk_len <= hp["seed_steps"]:
            buffer = store(buffer, chunk)  # seed data: stored, nothing learned yet
        else:
            state, buffer, info = train_chunk(state, buffer, chunk)
            metrics = info
        step = chunk_start + chunk_len
        if step % hp["log_interval"] == 0 or step >= hp["train_steps"]:
            row = {"step": step, "episodes": len(returns),
                   "episode_return": float(np.mean(returns[-10:])) if returns else float("nan"),
                   "wall_time_s": time.perf_counter() - start,
                   **{k: float(v) for k, v in metrics.items()}}
            _check_finite(row, step)
            rows.append(row)
            log(f"expert {kind} step {step}: return {row['episode_return']:.1f} "
                f"({step / row['wall_time_s']:.0f} env steps/s)")
    env.close()

    wall = time.perf_counter() - start
    record = {"kind": kind, "seed": seed, "hyperparameters": hp, "ob_dim": ob_dim, "act_dim": act_dim,
              "wall_time_s": wall, "env_steps_per_s": hp["train_steps"] / wall, "created": io.utc_now(),
              **provenance}
    io.save_bytes(out_dir / "params.msgpack", serialization.to_bytes(state.params["actor"]))
    io.save_parquet(out_dir / "curve.parquet", pd.DataFrame(rows), {"expert": record})
    io.save_json(out_dir / "expert.json", record)
    return record


def _check_finite(row: dict, step: int) -> None:
    for name, value in row.items():
        if name != "episode_return" and not np.isfinite(value):
            raise FloatingPointError(f"expert training diverged at step {step}: {name} = {value}")


# ------------------------------------------------------------------------------------------- use
def load_policy(expert_dir) -> Callable[[np.ndarray], np.ndarray]:
    """The expert's deterministic action tanh(mu(s)) as a NumPy function of one observation
    (proprioception without xy, then the unit direction)."""
    expert_dir = Path(expert_dir)
    record = json.loads((expert_dir / "expert.json").read_text())
    actor = TanhGaussianActor(tuple(record["hyperparameters"]["actor_hidden_dims"]), record["act_dim"])
    template = actor.init(jax.random.PRNGKey(0), jnp.zeros((1, record["ob_dim"])))["params"]
    params = serialization.from_bytes(template, (expert_dir / "params.msgpack").read_bytes())
    apply = jax.jit(lambda p, x: jnp.tanh(actor.apply({"params": p}, x)[0]))

    def policy(agent_ob: np.ndarray) -> np.ndarray:
        if agent_ob.shape != (record["ob_dim"],):
            raise ValueError(f"expert {expert_dir}: observation shape {agent_ob.shape}, "
                             f"expected ({record['ob_dim']},)")
        return np.asarray(apply(params, agent_ob[None].astype(np.float32)))[0].astype(np.float64)

    policy.record = record
    return policy


def expert_record(expert_dir) -> dict:
    """What is committed of a trained expert: its record (`expert.json`: settings, dims, wall time,
    provenance) with its gate's result and its training curve (one row per log interval) inside."""
    expert_dir = Path(expert_dir)
    record = json.loads((expert_dir / "expert.json").read_text())
    gate_path = expert_dir / "gate.json"
    curve = pd.read_parquet(expert_dir / "curve.parquet")
    return {**record, "gate": json.loads(gate_path.read_text()) if gate_path.exists() else None,
            "curve": json.loads(curve.to_json(orient="records"))}


def direction_velocities(policy, env, directions: np.ndarray, steps: int) -> np.ndarray:
    """Mean velocity along each commanded direction over `steps` steps of the deterministic policy
    (an episode that ends early, e.g. by a fall, counts the distance covered over the full time)."""
    dt = env.unwrapped.dt
    out = []
    for z in directions:
        ob, _ = env.reset()
        env.z = z.copy()  # commanded for the whole rollout: the eval env never redraws it
        ob = np.concatenate([ob[:-2], z])
        start_xy = env.unwrapped.data.qpos[:2].copy()
        for _ in range(steps):
            ob, _, terminated, truncated, _ = env.step(policy(ob))
            if terminated or truncated:
                break
        out.append(float((env.unwrapped.data.qpos[:2] - start_xy) @ z) / (steps * dt))
    return np.asarray(out)


def held_out_directions(n: int) -> np.ndarray:
    """`n` evenly spaced unit vectors, offset by half a spacing from the axes."""
    angles = 2.0 * np.pi * (np.arange(n) + 0.5) / n
    return np.stack([np.cos(angles), np.sin(angles)], axis=1)


def gate(expert_dir, gate_hp: dict, seed: int, out_path) -> dict:
    """Check that the expert walks where it is told: mean velocity along held-out commanded directions
    at least `min_speed`. Writes `out_path` (JSON) only when it passes; raises otherwise.

    A smoke gate (`smoke: true`, for CI-sized experts that cannot walk) measures and records the same, and
    passes whatever it finds; its record, and so every dataset collected with it, says `"smoke": true`."""
    policy = load_policy(expert_dir)
    kind = policy.record["kind"]
    env = make_xy_env(kind, resample_interval=10**9)
    _seed_env(env, seed)
    velocities = direction_velocities(policy, env, held_out_directions(gate_hp["directions"]),
                                      gate_hp["steps"])
    env.close()
    result = {"kind": kind, "expert_dir": str(expert_dir), "min_speed": gate_hp["min_speed"],
              "mean_velocity": float(velocities.mean()), "velocities": velocities.tolist(),
              "steps": gate_hp["steps"], "walks": bool(velocities.mean() >= gate_hp["min_speed"]),
              "smoke": bool(gate_hp.get("smoke", False)), "created": io.utc_now()}
    result["passed"] = result["walks"] or result["smoke"]
    if not result["passed"]:
        raise RuntimeError(
            f"expert {expert_dir} fails the direction gate: mean velocity along the commanded direction "
            f"{result['mean_velocity']:.3f} < min_speed {gate_hp['min_speed']} (per direction: "
            f"{np.round(velocities, 3).tolist()}); train it longer (experts.{kind}.train_steps) before "
            f"collecting {kind} mazes with it")
    io.save_json(out_path, result)
    return result
