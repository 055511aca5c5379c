"""Policy extraction by advantage-weighted regression, shared by the value-based agents.

FlatAWR: pi(a | s, g), weight exp(alpha * (V(s', g) - V(s, g))) (GCIVL; CGCIVL's `nohf`).
Hierarchical: HIQL's two levels (the paper's Eq. 14, 15). The high level pi^h(z | s, g) regresses
z = phi([s; s_{t+k}]) with weight exp(high_alpha * (V(s_{t+k}, g) - V(s, g))); the low level
pi^l(a | s, z), z = phi([s; s_{t+k}]), regresses dataset actions with weight
exp(low_alpha * (V(s', s_{t+k}) - V(s, s_{t+k}))). Acting samples z, length-normalises it, then acts.

`v_fn(observations, goals) -> [B]` is the (frozen) value the advantages come from; `rep_fn` is phi.
"""
from __future__ import annotations

import jax

from cgcivl import nets
from cgcivl.agents.common import awr_weight, clip_actions


def awr_regression(actor_net, actor_params, v_fn, obs, goals, next_obs, inputs, targets, alpha):
    """-E[exp(alpha * (V(next_obs, goals) - V(obs, goals))) log pi(targets | obs, inputs)]."""
    adv = jax.lax.stop_gradient(v_fn(next_obs, goals) - v_fn(obs, goals))
    mean, log_std = actor_net.apply({"params": actor_params}, obs, inputs)
    log_prob = nets.gaussian_log_prob(mean, log_std, targets)
    return -(awr_weight(adv, alpha) * log_prob).mean(), adv, log_prob


class FlatAWR:
    def __init__(self, actor_dims, action_dim: int, const_std: bool, alpha: float):
        self.net = nets.GCGaussianActor(tuple(actor_dims), action_dim, const_std=const_std)
        self.alpha = alpha

    def init(self, key, observations, goals) -> dict:
        return {"actor": self.net.init(key, observations, goals)["params"]}

    def loss(self, params, v_fn, batch):
        loss, adv, log_prob = awr_regression(self.net, params["actor"], v_fn, batch["observations"],
                                             batch["actor_goals"], batch["next_observations"],
                                             batch["actor_goals"], batch["actions"], self.alpha)
        return loss, {"actor_loss": loss, "adv": adv.mean(), "bc_log_prob": log_prob.mean()}

    def act(self, params, observations, goals, key, temperature=0.0):
        mean, log_std = self.net.apply({"params": params["actor"]}, observations, goals)
        return clip_actions(nets.gaussian_sample(key, mean, log_std, temperature))


class Hierarchical:
    def __init__(self, actor_dims, rep_dim: int, action_dim: int, const_std: bool, high_alpha: float,
                 low_alpha: float):
        self.high_net = nets.GCGaussianActor(tuple(actor_dims), rep_dim, const_std=const_std)
        self.low_net = nets.GCGaussianActor(tuple(actor_dims), action_dim, const_std=const_std)
        self.rep_dim, self.high_alpha, self.low_alpha = rep_dim, high_alpha, low_alpha

    def init(self, key, observations, goals) -> dict:
        k_high, k_low = jax.random.split(key)
        z = jax.numpy.zeros((observations.shape[0], self.rep_dim))
        return {"high_actor": self.high_net.init(k_high, observations, goals)["params"],
                "low_actor": self.low_net.init(k_low, observations, z)["params"]}

    def loss(self, params, v_fn, rep_fn, batch, low_rep_fn=None):
        """Eq. (14) + Eq. (15). `low_rep_fn` (default `rep_fn`) encodes the low level's subgoals; HIQL
        passes one with gradients when `low_actor_rep_grad`."""
        obs = batch["observations"]
        high_targets = jax.lax.stop_gradient(rep_fn(obs, batch["high_actor_targets"]))
        high, high_adv, _ = awr_regression(self.high_net, params["high_actor"], v_fn, obs, batch["high_actor_goals"],
                                           batch["high_actor_targets"], batch["high_actor_goals"], high_targets,
                                           self.high_alpha)
        low_reps = (low_rep_fn or rep_fn)(obs, batch["low_actor_goals"])
        low, low_adv, _ = awr_regression(self.low_net, params["low_actor"], v_fn, obs, batch["low_actor_goals"],
                                         batch["next_observations"], low_reps, batch["actions"], self.low_alpha)
        return high + low, {"high_actor_loss": high, "high_adv": high_adv.mean(), "low_actor_loss": low,
                            "low_adv": low_adv.mean()}

    def act(self, params, observations, goals, key, temperature=0.0):
        k_high, k_low = jax.random.split(key)
        mean, log_std = self.high_net.apply({"params": params["high_actor"]}, observations, goals)
        z = nets.length_normalize(nets.gaussian_sample(k_high, mean, log_std, temperature))
        mean, log_std = self.low_net.apply({"params": params["low_actor"]}, observations, z)
        return clip_actions(nets.gaussian_sample(k_low, mean, log_std, temperature))
