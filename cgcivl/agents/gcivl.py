"""GCIVL: goal-conditioned implicit V-learning (Park et al., 2023), as OGBench runs it.

Value: twin V(s, g) with a Polyak target. Expectile TD regression (Eq. 11 without CGCIVL's penalty): each
member i regresses onto its own target q_i = r + gamma * m * V_target_i(s', g), weighted by the expectile
of the advantage computed from the target network, adv = r + gamma * m * min_i V_target_i(s', g)
- mean_i V_target_i(s, g).

Actor: AWR with a constant-std Gaussian. Weight exp(alpha * (V(s', g) - V(s, g))) clipped at 100, with V the
mean of the twin values (no gradient), on goals from the actor's goal distribution.
"""
from __future__ import annotations

from typing import NamedTuple

import jax
import jax.numpy as jnp
import optax

from cgcivl import nets

AWR_MAX_WEIGHT = 100.0


def expectile_td_loss(v, v_target, next_v_target, rewards, masks, discount, expectile):
    """Sum over the twin members of mean_b w_b * (q_ib - v_ib)^2, where q_i = r + discount * mask * next_v_target_i
    and the expectile weight w = expectile if adv >= 0 else 1 - expectile, with
    adv = r + discount * mask * min_i next_v_target_i - mean_i v_target_i. Shapes: values [2, B], rest [B]."""
    discount_mask = discount * masks
    adv = rewards + discount_mask * next_v_target.min(0) - v_target.mean(0)
    q = rewards + discount_mask * next_v_target
    return nets.expectile_loss(adv, q - v, expectile).mean(1).sum()


def awr_weight(adv, alpha):
    """Advantage-weighted regression weight exp(alpha * adv), clipped at AWR_MAX_WEIGHT."""
    return jnp.minimum(jnp.exp(alpha * adv), AWR_MAX_WEIGHT)


class State(NamedTuple):
    params: dict
    target_params: dict
    opt_state: optax.OptState
    step: jax.Array


class GCIVL:
    """Pure functions over a `State`; `hp` is the cell's resolved hyperparameter dict."""

    def __init__(self, hp: dict, action_dim: int):
        self.hp = hp
        self.value_net = nets.GCValue(tuple(hp["value_hidden_dims"]), layer_norm=hp["layer_norm"], num_ensemble=2)
        self.actor_net = nets.GCGaussianActor(tuple(hp["actor_hidden_dims"]), action_dim, const_std=hp["const_std"])
        self.optimizer = optax.adam(hp["lr"])

    def init(self, key, observations, goals) -> State:
        k_value, k_actor = jax.random.split(key)
        params = {
            "value": self.value_net.init(k_value, observations, goals)["params"],
            "actor": self.actor_net.init(k_actor, observations, goals)["params"],
        }
        target = {"value": jax.tree_util.tree_map(jnp.copy, params["value"])}  # own buffers: the state is donated
        return State(params, target, self.optimizer.init(params), jnp.zeros((), jnp.int32))

    def value(self, value_params, observations, goals):
        return self.value_net.apply({"params": value_params}, observations, goals)

    def value_loss(self, value_params, target_value_params, batch):
        """Eq. (11): expectile TD regression of the twin V onto targets from the target network."""
        next_v_t = self.value(target_value_params, batch["next_observations"], batch["value_goals"])  # [2, B]
        v_t = self.value(target_value_params, batch["observations"], batch["value_goals"])
        v = self.value(value_params, batch["observations"], batch["value_goals"])
        loss = expectile_td_loss(v, v_t, next_v_t, batch["rewards"], batch["masks"], self.hp["discount"],
                                 self.hp["expectile"])
        return loss, {"value_loss": loss, "v_mean": v.mean(), "v_max": v.max(), "v_min": v.min()}

    def actor_loss(self, actor_params, value_params, batch):
        v = self.value(value_params, batch["observations"], batch["actor_goals"]).mean(0)
        next_v = self.value(value_params, batch["next_observations"], batch["actor_goals"]).mean(0)
        adv = jax.lax.stop_gradient(next_v - v)
        weight = awr_weight(adv, self.hp["alpha"])
        mean, log_std = self.actor_net.apply({"params": actor_params}, batch["observations"], batch["actor_goals"])
        log_prob = nets.gaussian_log_prob(mean, log_std, batch["actions"])
        loss = -(weight * log_prob).mean()
        return loss, {"actor_loss": loss, "adv": adv.mean(), "bc_log_prob": log_prob.mean(),
                      "mse": ((mean - batch["actions"]) ** 2).mean()}

    def total_loss(self, params, target_params, batch):
        value_loss, value_info = self.value_loss(params["value"], target_params["value"], batch)
        actor_loss, actor_info = self.actor_loss(params["actor"], jax.lax.stop_gradient(params["value"]), batch)
        return value_loss + actor_loss, {**value_info, **actor_info}

    def update(self, state: State, batch) -> tuple[State, dict]:
        grads, info = jax.grad(self.total_loss, has_aux=True)(state.params, state.target_params, batch)
        updates, opt_state = self.optimizer.update(grads, state.opt_state, state.params)
        params = optax.apply_updates(state.params, updates)
        target = {"value": nets.polyak_update(state.target_params["value"], params["value"], self.hp["tau"])}
        return State(params, target, opt_state, state.step + 1), info

    def act(self, params, observations, goals, key, temperature=0.0):
        mean, log_std = self.actor_net.apply({"params": params["actor"]}, observations, goals)
        return jnp.clip(nets.gaussian_sample(key, mean, log_std, temperature), -1.0, 1.0)
