"""CRL: contrastive RL (Eysenbach et al., 2022), as OGBench runs it.

Critic: an ensemble of two bilinear critics f_i(s, a, g) = phi_i([s; a]) . psi_i(g) / sqrt(latent_dim),
trained by binary NCE over the batch: for every (s_i, a_i) the goal g_i (a future state of its own
trajectory) is the positive, the other rows' goals the negatives. Q = exp(f). Actor by DDPG+BC
(OGBench's default) maximising log Q = f when `actor_log_q` (OGBench's default) or Q itself, or by AWR
with a second, action-free contrastive value V(s, g) for the advantage.
"""
from __future__ import annotations

import jax
import jax.numpy as jnp
import optax

from cgcivl import nets
from cgcivl.agents.common import (State, apply_gradients, awr_weight, clip_actions, init_state, make_optimizer,
                                  policy_actions)


def binary_nce_loss(phi, psi):
    """Mean sigmoid cross-entropy of logits phi_i . psi_j / sqrt(d) against the identity, per ensemble
    member (phi, psi: [E, B, d])."""
    logits = jnp.einsum("eik,ejk->eij", phi, psi) / jnp.sqrt(phi.shape[-1])
    labels = jnp.eye(phi.shape[1])
    loss = optax.sigmoid_binary_cross_entropy(logits, labels[None]).mean()
    diag = jnp.diagonal(logits, axis1=1, axis2=2)
    return loss, logits, diag


class CRL:
    def __init__(self, hp: dict, action_dim: int):
        if hp["actor_loss"] not in ("ddpgbc", "awr"):
            raise ValueError(f"crl actor_loss {hp['actor_loss']!r}: allowed 'ddpgbc', 'awr'")
        self.hp = hp
        dims = tuple(hp["value_hidden_dims"])
        self.critic_net = nets.GCBilinearValue(dims, hp["latent_dim"], hp["layer_norm"], num_ensemble=2)
        self.value_net = nets.GCBilinearValue(dims, hp["latent_dim"], hp["layer_norm"], num_ensemble=1)
        self.actor_net = nets.GCGaussianActor(tuple(hp["actor_hidden_dims"]), action_dim, const_std=hp["const_std"])
        self.optimizer = make_optimizer(hp["lr"])

    @property
    def uses_value(self) -> bool:
        return self.hp["actor_loss"] == "awr"

    def init(self, key, observations, goals) -> State:
        k_q, k_v, k_a, k_state = jax.random.split(key, 4)
        actions = jnp.zeros((observations.shape[0], self.actor_net.action_dim))
        params = {
            "critic": self.critic_net.init(k_q, observations, goals, actions)["params"],
            "actor": self.actor_net.init(k_a, observations, goals)["params"],
        }
        if self.uses_value:
            params["value"] = self.value_net.init(k_v, observations, goals)["params"]
        return init_state(k_state, params, (), self.optimizer)

    def critic(self, critic_params, observations, goals, actions):
        return self.critic_net.apply({"params": critic_params}, observations, goals, actions)

    def contrastive_loss(self, net, net_params, batch, actions, name):
        _, phi, psi = net.apply({"params": net_params}, batch["observations"], batch["value_goals"], actions)
        loss, logits, diag = binary_nce_loss(phi, psi)
        off_diag = (logits.sum((1, 2)) - diag.sum(1)) / (logits.shape[1] * (logits.shape[1] - 1))
        return loss, {f"{name}_loss": loss, f"{name}_pos_logit": diag.mean(), f"{name}_neg_logit": off_diag.mean()}

    def actor_loss(self, actor_params, critic_params, value_params, batch, rng):
        obs, goals = batch["observations"], batch["actor_goals"]
        mean, log_std = self.actor_net.apply({"params": actor_params}, obs, goals)
        log_prob = nets.gaussian_log_prob(mean, log_std, batch["actions"])
        if self.uses_value:
            q = jnp.exp(self.critic(critic_params, obs, goals, batch["actions"])[0]).min(0)
            v = jnp.exp(self.value_net.apply({"params": value_params}, obs, goals)[0][0])
            adv = q - v
            loss = -(awr_weight(adv, self.hp["alpha"]) * log_prob).mean()
            return loss, {"actor_loss": loss, "adv": adv.mean()}
        f = self.critic(critic_params, obs, goals, policy_actions(rng, mean, log_std, self.hp["const_std"]))[0]
        q = f.min(0) if self.hp["actor_log_q"] else jnp.exp(f).min(0)
        loss, q_loss, bc_loss = nets.ddpgbc_actor_loss(q, log_prob, self.hp["alpha"])
        return loss, {"actor_loss": loss, "q_loss": q_loss, "bc_loss": bc_loss}

    def total_loss(self, params, target_params, batch, rng):
        sg = jax.lax.stop_gradient
        loss, info = self.contrastive_loss(self.critic_net, params["critic"], batch, batch["actions"], "critic")
        value_params = None
        if self.uses_value:
            v_loss, v_info = self.contrastive_loss(self.value_net, params["value"], batch, None, "value")
            loss, info = loss + v_loss, {**info, **v_info}
            value_params = sg(params["value"])
        actor_loss, ai = self.actor_loss(params["actor"], sg(params["critic"]), value_params, batch, rng)
        return loss + actor_loss, {**info, **ai}

    def update(self, state: State, batch) -> tuple[State, dict]:
        return apply_gradients(state, self.total_loss, batch, self.optimizer, tau=0.0)

    def act(self, params, observations, goals, key, temperature=0.0):
        mean, log_std = self.actor_net.apply({"params": params["actor"]}, observations, goals)
        return clip_actions(nets.gaussian_sample(key, mean, log_std, temperature))
