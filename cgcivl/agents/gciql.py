"""GCIQL: goal-conditioned implicit Q-learning (Kostrikov et al., 2021), as OGBench runs it.

V(s, g) regresses on min of the twin target critics by expectile regression; twin Q(s, a, g) regresses
on r + gamma * m * V(s', g) by squared error; the target critic is a Polyak copy. Actor by DDPG+BC
(OGBench's default: maximise min_i Q_i(s, pi(s, g), g) normalised by its mean magnitude, plus alpha times
the log-likelihood of dataset actions) or by AWR (weight exp(alpha * (min_i Q_i - V)) clipped at 100).
"""
from __future__ import annotations

import jax
import jax.numpy as jnp

from cgcivl import nets
from cgcivl.agents.common import (State, apply_gradients, awr_weight, clip_actions, init_state, make_optimizer,
                                  policy_actions)


def iql_critic_loss(q, rewards, masks, next_v, discount):
    """Sum over the twin critics of mean (q_i - (r + discount * m * V(s', g)))^2; q: [2, B]."""
    target = rewards + discount * masks * next_v
    return ((q - target) ** 2).mean(1).sum()


class GCIQL:
    def __init__(self, hp: dict, action_dim: int):
        if hp["actor_loss"] not in ("ddpgbc", "awr"):
            raise ValueError(f"gciql actor_loss {hp['actor_loss']!r}: allowed 'ddpgbc', 'awr'")
        self.hp = hp
        dims = tuple(hp["value_hidden_dims"])
        self.value_net = nets.GCValue(dims, layer_norm=hp["layer_norm"], num_ensemble=1)
        self.critic_net = nets.GCValue(dims, layer_norm=hp["layer_norm"], num_ensemble=2)
        self.actor_net = nets.GCGaussianActor(tuple(hp["actor_hidden_dims"]), action_dim, const_std=hp["const_std"])
        self.optimizer = make_optimizer(hp["lr"])

    def init(self, key, observations, goals) -> State:
        k_v, k_q, k_a, k_state = jax.random.split(key, 4)
        actions = jnp.zeros((observations.shape[0], self.actor_net.action_dim))
        params = {
            "value": self.value_net.init(k_v, observations, goals)["params"],
            "critic": self.critic_net.init(k_q, observations, jnp.concatenate([goals, actions], -1))["params"],
            "actor": self.actor_net.init(k_a, observations, goals)["params"],
        }
        return init_state(k_state, params, ("critic",), self.optimizer)

    def q(self, critic_params, observations, goals, actions):
        """Twin Q(s, a, g), shape [2, B]: the critic's MLP sees [s; g; a]."""
        return self.critic_net.apply({"params": critic_params}, observations, jnp.concatenate([goals, actions], -1))

    def v(self, value_params, observations, goals):
        return self.value_net.apply({"params": value_params}, observations, goals)

    def goal_values(self, params, observations, goals) -> dict:
        return {"V": self.v(params["value"], observations, goals)}

    def value_loss(self, value_params, target_critic_params, batch):
        q = self.q(target_critic_params, batch["observations"], batch["value_goals"], batch["actions"]).min(0)
        v = self.v(value_params, batch["observations"], batch["value_goals"])
        loss = nets.expectile_loss(q - v, q - v, self.hp["expectile"]).mean()
        return loss, {"value_loss": loss, "v_mean": v.mean()}

    def critic_loss(self, critic_params, value_params, batch):
        next_v = self.v(value_params, batch["next_observations"], batch["value_goals"])
        q = self.q(critic_params, batch["observations"], batch["value_goals"], batch["actions"])
        loss = iql_critic_loss(q, batch["rewards"], batch["masks"], next_v, self.hp["discount"])
        return loss, {"critic_loss": loss, "q_mean": q.mean()}

    def actor_loss(self, actor_params, critic_params, value_params, batch, rng):
        obs, goals = batch["observations"], batch["actor_goals"]
        mean, log_std = self.actor_net.apply({"params": actor_params}, obs, goals)
        log_prob = nets.gaussian_log_prob(mean, log_std, batch["actions"])
        if self.hp["actor_loss"] == "awr":
            adv = self.q(critic_params, obs, goals, batch["actions"]).min(0) - self.v(value_params, obs, goals)
            loss = -(awr_weight(adv, self.hp["alpha"]) * log_prob).mean()
            return loss, {"actor_loss": loss, "adv": adv.mean()}
        q = self.q(critic_params, obs, goals, policy_actions(rng, mean, log_std, self.hp["const_std"])).min(0)
        loss, q_loss, bc_loss = nets.ddpgbc_actor_loss(q, log_prob, self.hp["alpha"])
        return loss, {"actor_loss": loss, "q_loss": q_loss, "bc_loss": bc_loss}

    def total_loss(self, params, target_params, batch, rng):
        sg = jax.lax.stop_gradient
        value_loss, vi = self.value_loss(params["value"], target_params["critic"], batch)
        critic_loss, ci = self.critic_loss(params["critic"], sg(params["value"]), batch)
        actor_loss, ai = self.actor_loss(params["actor"], sg(params["critic"]), sg(params["value"]), batch, rng)
        return value_loss + critic_loss + actor_loss, {**vi, **ci, **ai}

    def update(self, state: State, batch) -> tuple[State, dict]:
        return apply_gradients(state, self.total_loss, batch, self.optimizer, self.hp["tau"])

    def act(self, params, observations, goals, key, temperature=0.0):
        mean, log_std = self.actor_net.apply({"params": params["actor"]}, observations, goals)
        return clip_actions(nets.gaussian_sample(key, mean, log_std, temperature))
