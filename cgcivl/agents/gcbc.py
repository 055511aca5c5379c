"""GCBC: goal-conditioned behaviour cloning (Lynch et al., 2020; Ghosh et al., 2021), as OGBench runs it.

Maximise log pi(a | s, g) of dataset actions, with goals drawn from the same trajectory's future
(OGBench: actor_p_trajgoal = 1, uniform offsets).
"""
from __future__ import annotations

import jax

from cgcivl import nets
from cgcivl.agents.common import State, apply_gradients, clip_actions, init_state, make_optimizer


class GCBC:
    def __init__(self, hp: dict, action_dim: int):
        self.hp = hp
        self.actor_net = nets.GCGaussianActor(tuple(hp["actor_hidden_dims"]), action_dim, const_std=hp["const_std"])
        self.optimizer = make_optimizer(hp["lr"])

    def init(self, key, observations, goals) -> State:
        k_actor, k_state = jax.random.split(key)
        params = {"actor": self.actor_net.init(k_actor, observations, goals)["params"]}
        return init_state(k_state, params, (), self.optimizer)

    def total_loss(self, params, target_params, batch, rng):
        mean, log_std = self.actor_net.apply({"params": params["actor"]}, batch["observations"], batch["actor_goals"])
        log_prob = nets.gaussian_log_prob(mean, log_std, batch["actions"])
        loss = -log_prob.mean()
        return loss, {"actor_loss": loss, "bc_log_prob": log_prob.mean(),
                      "mse": ((mean - batch["actions"]) ** 2).mean()}

    def update(self, state: State, batch) -> tuple[State, dict]:
        return apply_gradients(state, self.total_loss, batch, self.optimizer, tau=0.0)

    def act(self, params, observations, goals, key, temperature=0.0):
        mean, log_std = self.actor_net.apply({"params": params["actor"]}, observations, goals)
        return clip_actions(nets.gaussian_sample(key, mean, log_std, temperature))
