"""HIQL: hierarchical implicit Q-learning (Park et al., 2023), as OGBench runs it.

Value: GCIVL's twin expectile value (Eq. 11), on inputs [s; phi([s; g])] with phi a learned subgoal
representation (length-normalised, rep_dim 10) trained only through the value loss.
High-level actor pi^h(z | s, g) predicts z = phi([s; s_{t+k}]) of the state k = subgoal_steps ahead,
by AWR with advantage V(s_{t+k}, g) - V(s, g) (Eq. 14). Low-level actor pi^l(a | s, z) with z =
phi([s; s_{t+k}]) (no gradient into phi unless low_actor_rep_grad; OGBench: False), by AWR with advantage
V(s', s_{t+k}) - V(s, s_{t+k}) (Eq. 15). Acting: sample z from pi^h, length-normalise it, then act with
pi^l(s, z).
"""
from __future__ import annotations

import jax
import optax

from cgcivl import nets
from cgcivl.agents.common import State, apply_gradients, awr_weight, clip_actions, init_state
from cgcivl.agents.gcivl import expectile_td_loss


class HIQL:
    def __init__(self, hp: dict, action_dim: int):
        self.hp = hp
        dims = tuple(hp["value_hidden_dims"])
        self.value_net = nets.RepGCValue(dims, hp["rep_dim"], hp["layer_norm"], num_ensemble=2)
        actor_dims = tuple(hp["actor_hidden_dims"])
        self.high_actor_net = nets.GCGaussianActor(actor_dims, hp["rep_dim"], const_std=hp["const_std"])
        self.low_actor_net = nets.GCGaussianActor(actor_dims, action_dim, const_std=hp["const_std"])
        self.optimizer = optax.adam(hp["lr"])

    def init(self, key, observations, goals) -> State:
        k_v, k_h, k_l, k_state = jax.random.split(key, 4)
        z = jax.numpy.zeros((observations.shape[0], self.hp["rep_dim"]))
        params = {
            "value": self.value_net.init(k_v, observations, goals)["params"],
            "high_actor": self.high_actor_net.init(k_h, observations, goals)["params"],
            "low_actor": self.low_actor_net.init(k_l, observations, z)["params"],
        }
        return init_state(k_state, params, ("value",), self.optimizer)

    def value(self, value_params, observations, goals):
        return self.value_net.apply({"params": value_params}, observations, goals)

    def goal_rep(self, value_params, observations, goals):
        return self.value_net.apply({"params": value_params}, observations, goals, method=nets.RepGCValue.rep)

    def value_loss(self, value_params, target_value_params, batch):
        next_v_t = self.value(target_value_params, batch["next_observations"], batch["value_goals"])
        v_t = self.value(target_value_params, batch["observations"], batch["value_goals"])
        v = self.value(value_params, batch["observations"], batch["value_goals"])
        loss = expectile_td_loss(v, v_t, next_v_t, batch["rewards"], batch["masks"], self.hp["discount"],
                                 self.hp["expectile"])
        return loss, {"value_loss": loss, "v_mean": v.mean(), "v_max": v.max(), "v_min": v.min()}

    def awr_loss(self, actor_net, actor_params, value_params, obs, goals, next_obs, inputs, targets, alpha):
        """-E[exp(alpha * (V(next, goal) - V(obs, goal))) log pi(targets | obs, inputs)] (Eq. 14 / 15)."""
        adv = self.value(value_params, next_obs, goals).mean(0) - self.value(value_params, obs, goals).mean(0)
        mean, log_std = actor_net.apply({"params": actor_params}, obs, inputs)
        log_prob = nets.gaussian_log_prob(mean, log_std, targets)
        return -(awr_weight(adv, alpha) * log_prob).mean(), adv

    def total_loss(self, params, target_params, batch, rng):
        sg = jax.lax.stop_gradient
        value_loss, vi = self.value_loss(params["value"], target_params["value"], batch)
        value_params = sg(params["value"])
        obs = batch["observations"]
        high_targets = self.goal_rep(value_params, obs, batch["high_actor_targets"])
        high_loss, high_adv = self.awr_loss(
            self.high_actor_net, params["high_actor"], value_params, obs, batch["high_actor_goals"],
            batch["high_actor_targets"], batch["high_actor_goals"], high_targets, self.hp["high_alpha"])
        rep_params = params["value"] if self.hp["low_actor_rep_grad"] else value_params
        low_goal_reps = self.goal_rep(rep_params, obs, batch["low_actor_goals"])
        low_loss, low_adv = self.awr_loss(
            self.low_actor_net, params["low_actor"], value_params, obs, batch["low_actor_goals"],
            batch["next_observations"], low_goal_reps, batch["actions"], self.hp["low_alpha"])
        info = {**vi, "high_actor_loss": high_loss, "high_adv": high_adv.mean(),
                "low_actor_loss": low_loss, "low_adv": low_adv.mean()}
        return value_loss + high_loss + low_loss, info

    def update(self, state: State, batch) -> tuple[State, dict]:
        return apply_gradients(state, self.total_loss, batch, self.optimizer, self.hp["tau"])

    def act(self, params, observations, goals, key, temperature=0.0):
        k_high, k_low = jax.random.split(key)
        mean, log_std = self.high_actor_net.apply({"params": params["high_actor"]}, observations, goals)
        z = nets.length_normalize(nets.gaussian_sample(k_high, mean, log_std, temperature))
        mean, log_std = self.low_actor_net.apply({"params": params["low_actor"]}, observations, z)
        return clip_actions(nets.gaussian_sample(k_low, mean, log_std, temperature))
