"""HIQL: hierarchical implicit Q-learning (Park et al., 2023), as OGBench runs it.

Value: GCIVL's twin expectile value (Eq. 11, inherited), V(s, g) = MLP_i([s; phi([s; g])]) with phi a learned
subgoal representation (length-normalised, rep_dim 10) trained only through the value loss.
Parameters as OGBench holds them: phi (`goal_rep`) is one module, shared by the value network, the target
value network and the low-level actor; the target network is a Polyak copy of the value MLP only, so TD
targets read the online phi (without gradient).
Policy: the two-level AWR of `policies.Hierarchical` (the paper's Eq. 14, 15) on the mean of the twin
values; the low level reads phi without gradient unless `low_actor_rep_grad` (OGBench: False).
"""
from __future__ import annotations

import functools

import jax
import optax

from cgcivl import nets
from cgcivl.agents.common import State, apply_gradients, init_state
from cgcivl.agents.gcivl import expectile_td_loss
from cgcivl.agents.policies import Hierarchical


class SubgoalRepValue:
    """V(s, g) = twin MLP on [s; phi([s; g])] as two parameter sets: `goal_rep` (phi) and `value` (the MLP,
    the only part a target network copies). Shared by HIQL and CGCIVL's theta_v."""

    def __init__(self, hidden_dims, rep_dim: int, layer_norm: bool):
        self.rep_net = nets.GoalRep(tuple(hidden_dims), rep_dim, layer_norm)
        self.mlp = nets.GCValue(tuple(hidden_dims), layer_norm, num_ensemble=2)
        self.rep_dim = rep_dim

    def init(self, key, observations, goals) -> dict:
        k_rep, k_mlp = jax.random.split(key)
        z = jax.numpy.zeros((observations.shape[0], self.rep_dim))
        return {"goal_rep": self.rep_net.init(k_rep, observations, goals)["params"],
                "value": self.mlp.init(k_mlp, observations, z)["params"]}

    def rep(self, rep_params, observations, goals):
        """phi([s; g]), [B, rep_dim]."""
        return self.rep_net.apply({"params": rep_params}, observations, goals)

    def __call__(self, rep_params, mlp_params, observations, goals):
        """Twin V(s, g), [2, B], with phi from `rep_params` and the MLP from `mlp_params` (online or target)."""
        return self.mlp.apply({"params": mlp_params}, observations, self.rep(rep_params, observations, goals))


def rep_value_td_loss(value: SubgoalRepValue, params: dict, target_mlp_params, batch, discount, expectile):
    """Eq. (11) for a SubgoalRepValue: the online phi and MLP regress onto targets from the target MLP on the
    online phi (OGBench: the target network holds no phi of its own), with no gradient through the
    targets. Returns (loss, online values [2, B])."""
    rep_t = jax.lax.stop_gradient(params["goal_rep"])
    next_v_t = value(rep_t, target_mlp_params, batch["next_observations"], batch["value_goals"])
    v_t = value(rep_t, target_mlp_params, batch["observations"], batch["value_goals"])
    v = value(params["goal_rep"], params["value"], batch["observations"], batch["value_goals"])
    loss = expectile_td_loss(v, v_t, next_v_t, batch["rewards"], batch["masks"], discount, expectile)
    return loss, v


class HIQL:
    """Pure functions over a `State`; `hp` is the cell's resolved hyperparameter dict."""

    def __init__(self, hp: dict, action_dim: int):
        self.hp = hp
        self.value_net = SubgoalRepValue(hp["value_hidden_dims"], hp["rep_dim"], hp["layer_norm"])
        self.policy = Hierarchical(hp["actor_hidden_dims"], hp["rep_dim"], action_dim, hp["const_std"],
                                   hp["high_alpha"], hp["low_alpha"])
        self.optimizer = optax.adam(hp["lr"])

    def init(self, key, observations, goals) -> State:
        k_value, k_actor, k_state = jax.random.split(key, 3)
        params = {**self.value_net.init(k_value, observations, goals), **self.policy.init(k_actor, observations, goals)}
        return init_state(k_state, params, ("value",), self.optimizer)

    def value(self, params, observations, goals):
        """Twin V(s, g) of the online network, [2, B]."""
        return self.value_net(params["goal_rep"], params["value"], observations, goals)

    def target_value(self, params, target_params, observations, goals):
        """Twin V(s, g) of the target network: the target MLP on the online phi, [2, B]."""
        return self.value_net(params["goal_rep"], target_params["value"], observations, goals)

    def goal_values(self, params, observations, goals) -> dict:
        return {"V": self.value(params, observations, goals).mean(0)}

    def total_loss(self, params, target_params, batch, rng):
        hp = self.hp
        value_loss, v = rep_value_td_loss(self.value_net, params, target_params["value"], batch, hp["discount"],
                                          hp["expectile"])
        frozen = jax.lax.stop_gradient(params)
        v_fn = lambda o, g: self.value(frozen, o, g).mean(0)  # noqa: E731
        rep_fn = functools.partial(self.value_net.rep, frozen["goal_rep"])
        low_rep_fn = functools.partial(self.value_net.rep, params["goal_rep"]) if hp["low_actor_rep_grad"] else None
        actor_loss, ai = self.policy.loss(params, v_fn, rep_fn, batch, low_rep_fn)
        vi = {"value_loss": value_loss, "v_mean": v.mean(), "v_max": v.max(), "v_min": v.min()}
        return value_loss + actor_loss, {**vi, **ai}

    def update(self, state: State, batch) -> tuple[State, dict]:
        return apply_gradients(state, self.total_loss, batch, self.optimizer, self.hp["tau"])

    def act(self, params, observations, goals, key, temperature=0.0):
        return self.policy.act(params, observations, goals, key, temperature)
