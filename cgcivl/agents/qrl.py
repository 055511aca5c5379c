"""QRL: quasimetric RL (Wang et al., 2023), as OGBench runs it.

Value: a quasimetric distance d(s, g) = IQE(phi(s), phi(g)) (V = -d). Maximise distances to random goals
under the constraint that one-step distances stay at most 1: with OGBench's loss shaping,
    L_d = E[100 softplus(5 - d(s, g) / 100)] + lambda * E[relu(d(s, s') - 1)^2],
and the dual variable lambda = exp(log_lambda) ascends on lambda * (eps - E[relu(d(s, s') - 1)^2]).
Latent dynamics: phi(s') ~ phi(s) + f([phi(s); a]), trained on the symmetrised latent distance.
Actor by DDPG+BC (OGBench's default) through the latent dynamics, Q(s, a, g) = -d(phi(s) + f, phi(g)),
or by AWR on -d.
"""
from __future__ import annotations

import functools

import jax
import jax.numpy as jnp

from cgcivl import nets
from cgcivl.agents.common import (State, apply_gradients, awr_weight, clip_actions, dual_loss, init_state,
                                  make_optimizer, policy_actions)


def qrl_value_losses(d_neg, d_pos, lam, eps):
    """OGBench's shaped QRL objective: (value loss, dual loss, one-step penalty).
    value = mean 100 softplus(5 - d_neg / 100) + sg(lam) * mean relu(d_pos - 1)^2;
    dual = lam * (eps - sg(mean relu(d_pos - 1)^2)), so lam grows while the constraint is violated."""
    d_neg_loss = (100.0 * jax.nn.softplus(5.0 - d_neg / 100.0)).mean()
    d_pos_loss = (jax.nn.relu(d_pos - 1.0) ** 2).mean()
    constraint, lam_loss = dual_loss(d_pos_loss, lam, eps)
    return d_neg_loss + constraint, lam_loss, d_pos_loss


class QRL:
    def __init__(self, hp: dict, action_dim: int):
        if hp["actor_loss"] not in ("ddpgbc", "awr"):
            raise ValueError(f"qrl actor_loss {hp['actor_loss']!r}: allowed 'ddpgbc', 'awr'")
        if hp["quasimetric_type"] != "iqe":
            raise ValueError(f"qrl quasimetric_type {hp['quasimetric_type']!r}: allowed 'iqe'")
        self.hp = hp
        dims = tuple(hp["value_hidden_dims"])
        self.value_net = nets.GCIQEValue(dims, hp["latent_dim"], hp["iqe_dim_per_component"], hp["layer_norm"])
        self.dynamics_net = nets.MLP((*dims, hp["latent_dim"]), activate_final=False, layer_norm=hp["layer_norm"])
        self.lam_net = nets.Scalar(0.0)  # log lambda
        self.actor_net = nets.GCGaussianActor(tuple(hp["actor_hidden_dims"]), action_dim, const_std=hp["const_std"])
        self.optimizer = make_optimizer(hp["lr"])

    def init(self, key, observations, goals) -> State:
        k_v, k_dyn, k_a, k_state = jax.random.split(key, 4)
        action_dim = self.actor_net.action_dim
        z = jnp.zeros((observations.shape[0], self.hp["latent_dim"] + action_dim))
        params = {
            "value": self.value_net.init(k_v, observations, goals)["params"],
            "dynamics": self.dynamics_net.init(k_dyn, z)["params"],
            "log_lambda": self.lam_net.init(key)["params"],
            "actor": self.actor_net.init(k_a, observations, goals)["params"],
        }
        return init_state(k_state, params, (), self.optimizer)

    def _v(self, params, method, *args):
        return self.value_net.apply({"params": params}, *args, method=method)

    def encode(self, value_params, x):
        return self._v(value_params, nets.GCIQEValue.encode, x)

    def distance(self, value_params, z_s, z_g):
        return self._v(value_params, nets.GCIQEValue.distance, z_s, z_g)

    def goal_values(self, params, observations, goals) -> dict:
        """-d(s, g): QRL's distances are in steps (undiscounted), unlike the other agents' values."""
        return {"minus_d": -self.value_net.apply({"params": params["value"]}, observations, goals)}

    def predict_next(self, dynamics_params, z, actions):
        return z + self.dynamics_net.apply({"params": dynamics_params}, jnp.concatenate([z, actions], -1))

    def value_loss(self, d_neg, d_pos, log_lambda_params):
        """The shaped QRL objective on distances to random goals `d_neg` and one-step distances `d_pos`."""
        lam = jnp.exp(self.lam_net.apply({"params": log_lambda_params}))
        value_loss, lam_loss, d_pos_loss = qrl_value_losses(d_neg, d_pos, lam, self.hp["eps"])
        return value_loss + lam_loss, {"value_loss": value_loss, "d_neg": d_neg.mean(), "d_pos": d_pos.mean(),
                                       "d_pos_loss": d_pos_loss, "lambda": lam}

    @staticmethod
    def dynamics_loss(d_next_pred, d_pred_next):
        """Latent dynamics: the symmetrised distance between phi(s') and its prediction."""
        loss = (d_next_pred + d_pred_next).mean() / 2
        return loss, {"dynamics_loss": loss}

    def actor_loss(self, actor_params, value_params, dynamics_params, z_obs, z_next, batch, rng):
        """DDPG+BC through the latent dynamics, or AWR on -d; the encoder and IQE head frozen, phi(s) and
        phi(s') given (the value pass's, without gradient), phi(g) encoded here."""
        obs, goals = batch["observations"], batch["actor_goals"]
        mean, log_std = self.actor_net.apply({"params": actor_params}, obs, goals)
        log_prob = nets.gaussian_log_prob(mean, log_std, batch["actions"])
        z_goal = self.encode(value_params, goals)
        if self.hp["actor_loss"] == "awr":
            d_cur, d_next = nets.jointly(functools.partial(self.distance, value_params), (z_obs, z_goal),
                                         (z_next, z_goal))
            adv = d_cur - d_next
            loss = -(awr_weight(adv, self.hp["alpha"]) * log_prob).mean()
            return loss, {"actor_loss": loss, "adv": adv.mean()}
        actions = policy_actions(rng, mean, log_std, self.hp["const_std"])
        q = -self.distance(value_params, self.predict_next(dynamics_params, z_obs, actions), z_goal)
        loss, q_loss, bc_loss = nets.ddpgbc_actor_loss(q, log_prob, self.hp["alpha"])
        return loss, {"actor_loss": loss, "q_loss": q_loss, "bc_loss": bc_loss}

    def total_loss(self, params, target_params, batch, rng):
        """One encoder forward on s, s' and the random goals and one IQE head on all four distances serve the
        value and dynamics losses (both train phi); the actor reads them without gradient."""
        sg = jax.lax.stop_gradient
        encode = functools.partial(self.encode, params["value"])
        z_obs, z_next, z_goal = nets.jointly(encode, (batch["observations"],), (batch["next_observations"],),
                                             (batch["value_goals"],), axis=0)
        pred = self.predict_next(params["dynamics"], z_obs, batch["actions"])
        d_neg, d_pos, d_next_pred, d_pred_next = nets.jointly(functools.partial(self.distance, params["value"]),
                                                              (z_obs, z_goal), (z_obs, z_next), (z_next, pred),
                                                              (pred, z_next))
        value_loss, vi = self.value_loss(d_neg, d_pos, params["log_lambda"])
        dyn_loss, di = self.dynamics_loss(d_next_pred, d_pred_next)
        actor_loss, ai = self.actor_loss(params["actor"], sg(params["value"]), sg(params["dynamics"]), sg(z_obs),
                                         sg(z_next), batch, rng)
        return value_loss + dyn_loss + actor_loss, {**vi, **di, **ai}

    def update(self, state: State, batch) -> tuple[State, dict]:
        return apply_gradients(state, self.total_loss, batch, self.optimizer, tau=0.0)

    def act(self, params, observations, goals, key, temperature=0.0):
        mean, log_std = self.actor_net.apply({"params": params["actor"]}, observations, goals)
        return clip_actions(nets.gaussian_sample(key, mean, log_std, temperature))
