"""The update step every agent shares: one Adam step on the sum of its losses, then a Polyak update of
its target networks. Agents differ only in their networks, losses and action selection."""
from __future__ import annotations

from typing import Callable, NamedTuple

import jax
import jax.numpy as jnp
import optax

from cgcivl import nets


class State(NamedTuple):
    """An agent's whole training state (a pytree; donated to each compiled chunk)."""
    params: dict
    target_params: dict
    opt_state: optax.OptState
    rng: jax.Array
    step: jax.Array


def make_optimizer(lr: float):
    """Adam (OGBench's optimizer for every agent), applied to all parameters as one flat vector: the same
    elementwise update, a handful of fused ops instead of a handful per parameter leaf."""
    return optax.flatten(optax.adam(lr))


def init_state(key, params: dict, target_names: tuple[str, ...], optimizer) -> State:
    # Targets get their own buffers: the state is donated, and donated buffers must not alias.
    target = {name: jax.tree_util.tree_map(jnp.copy, params[name]) for name in target_names}
    return State(params, target, optimizer.init(params), key, jnp.zeros((), jnp.int32))


def apply_gradients(state: State, loss_fn: Callable, batch, optimizer, tau: float) -> tuple[State, dict]:
    """`loss_fn(params, target_params, batch, rng) -> (loss, info)`; targets of every network in
    `state.target_params` move towards the updated online networks by `tau`."""
    rng, loss_rng = jax.random.split(state.rng)
    grads, info = jax.grad(loss_fn, has_aux=True)(state.params, state.target_params, batch, loss_rng)
    updates, opt_state = optimizer.update(grads, state.opt_state, state.params)
    params = optax.apply_updates(state.params, updates)
    target = {name: nets.polyak_update(t, params[name], tau) for name, t in state.target_params.items()}
    return State(params, target, opt_state, rng, state.step + 1), info


def dual_loss(violation, lam, eps):
    """A constraint E[...] = `violation` <= `eps` held by a Lagrange multiplier `lam`: (the primal term
    sg(lam) * violation, the dual term lam * (eps - sg(violation))); descending the dual term raises lam
    while the constraint is violated and lowers it while it holds."""
    sg = jax.lax.stop_gradient
    return violation * sg(lam), lam * (eps - sg(violation))


def awr_weight(adv, alpha, max_weight: float = 100.0):
    """Advantage-weighted regression weight exp(alpha * adv), clipped at `max_weight` (OGBench: 100)."""
    return jnp.minimum(jnp.exp(alpha * adv), max_weight)


def clip_actions(actions):
    return jnp.clip(actions, -1.0, 1.0)


def policy_actions(key, mean, log_std, const_std: bool):
    """Actions the DDPG+BC term differentiates through: the mode for a constant std, else a sample."""
    return clip_actions(mean if const_std else nets.gaussian_sample(key, mean, log_std, 1.0))
