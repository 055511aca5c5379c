"""HIQL: hierarchical implicit Q-learning (Park et al., 2023), as OGBench runs it.

Value: GCIVL's twin expectile value (Eq. 11, inherited), on inputs [s; phi([s; g])] with phi a learned
subgoal representation (length-normalised, rep_dim 10) trained only through the value loss (the target
network has its own copy of phi).
Policy: the two-level AWR of `policies.Hierarchical` (the paper's Eq. 14, 15) on the mean of the twin
values; the low level reads phi without gradient unless `low_actor_rep_grad` (OGBench: False).
"""
from __future__ import annotations

import functools

import jax
import optax

from cgcivl import nets
from cgcivl.agents.gcivl import GCIVL
from cgcivl.agents.policies import Hierarchical


class HIQL(GCIVL):
    def __init__(self, hp: dict, action_dim: int):
        self.hp = hp
        self.value_net = nets.RepGCValue(tuple(hp["value_hidden_dims"]), hp["rep_dim"], hp["layer_norm"], num_ensemble=2)
        self.policy = Hierarchical(hp["actor_hidden_dims"], hp["rep_dim"], action_dim, hp["const_std"],
                                   hp["high_alpha"], hp["low_alpha"])
        self.optimizer = optax.adam(hp["lr"])

    def goal_rep(self, value_params, observations, goals):
        return self.value_net.apply({"params": value_params}, observations, goals, method=nets.RepGCValue.rep)

    def total_loss(self, params, target_params, batch, rng):
        value_loss, vi = self.value_loss(params["value"], target_params["value"], batch)
        frozen = jax.lax.stop_gradient(params["value"])
        v_fn = lambda o, g: self.value(frozen, o, g).mean(0)  # noqa: E731
        rep_fn = functools.partial(self.goal_rep, frozen)
        low_rep_fn = functools.partial(self.goal_rep, params["value"]) if self.hp["low_actor_rep_grad"] else None
        actor_loss, ai = self.policy.loss(params, v_fn, rep_fn, batch, low_rep_fn)
        return value_loss + actor_loss, {**vi, **ai}
