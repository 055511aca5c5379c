"""Shared building blocks: MLP, ensembles, goal-conditioned value and Gaussian actor, expectile loss,
Polyak target update. Written once, imported by every agent; architecture as in OGBench's agents."""
from __future__ import annotations

from typing import Sequence

import flax.linen as nn
import jax
import jax.numpy as jnp


def default_init(scale: float = 1.0):
    return nn.initializers.variance_scaling(scale, "fan_avg", "uniform")


class MLP(nn.Module):
    """Dense layers with GELU; layer norm after each hidden activation when `layer_norm`."""
    hidden_dims: Sequence[int]
    activate_final: bool = False
    layer_norm: bool = False

    @nn.compact
    def __call__(self, x):
        for i, size in enumerate(self.hidden_dims):
            x = nn.Dense(size, kernel_init=default_init())(x)
            if i + 1 < len(self.hidden_dims) or self.activate_final:
                x = nn.gelu(x)
                if self.layer_norm:
                    x = nn.LayerNorm()(x)
        return x


def ensemble(module_cls, num: int):
    """`num` independently initialised copies of `module_cls`, evaluated on the same input; outputs are
    stacked on a new leading axis."""
    return nn.vmap(module_cls, variable_axes={"params": 0}, split_rngs={"params": True},
                   in_axes=None, out_axes=0, axis_size=num)


class GCValue(nn.Module):
    """V(s, g) from an MLP on [s; g]; with `num_ensemble` > 1 returns one value per member, shape [E, B]."""
    hidden_dims: Sequence[int]
    layer_norm: bool = True
    num_ensemble: int = 2

    @nn.compact
    def __call__(self, observations, goals):
        mlp_cls = ensemble(MLP, self.num_ensemble) if self.num_ensemble > 1 else MLP
        x = jnp.concatenate([observations, goals], axis=-1)
        v = mlp_cls((*self.hidden_dims, 1), activate_final=False, layer_norm=self.layer_norm)(x)
        return v.squeeze(-1)


class GCGaussianActor(nn.Module):
    """pi(a | s, g) = N(mu(s, g), diag(sigma^2)); sigma is 1 when `const_std` (OGBench's default), else a
    state-dependent log-std clipped to [log_std_min, log_std_max]. Returns (mean, log_std)."""
    hidden_dims: Sequence[int]
    action_dim: int
    const_std: bool = True
    log_std_min: float = -5.0
    log_std_max: float = 2.0
    final_fc_init_scale: float = 1e-2

    @nn.compact
    def __call__(self, observations, goals):
        x = MLP(self.hidden_dims, activate_final=True)(jnp.concatenate([observations, goals], axis=-1))
        mean = nn.Dense(self.action_dim, kernel_init=default_init(self.final_fc_init_scale))(x)
        if self.const_std:
            log_std = jnp.zeros_like(mean)
        else:
            log_std = nn.Dense(self.action_dim, kernel_init=default_init(self.final_fc_init_scale))(x)
            log_std = jnp.clip(log_std, self.log_std_min, self.log_std_max)
        return mean, log_std


def gaussian_log_prob(mean, log_std, x):
    """log N(x; mean, diag(exp(log_std)^2)), summed over the last axis."""
    z = (x - mean) * jnp.exp(-log_std)
    return jnp.sum(-0.5 * z**2 - log_std - 0.5 * jnp.log(2.0 * jnp.pi), axis=-1)


def gaussian_sample(key, mean, log_std, temperature):
    """A sample with the std scaled by `temperature`; temperature 0 gives the mean (evaluation)."""
    return mean + temperature * jnp.exp(log_std) * jax.random.normal(key, mean.shape)


def expectile_loss(adv, diff, expectile):
    """Asymmetric squared loss |tau - 1(adv < 0)| * diff^2 (Eq. 11's L_2^tau, with the weight taken from
    the advantage `adv` as in OGBench's GCIVL)."""
    weight = jnp.where(adv >= 0, expectile, 1.0 - expectile)
    return weight * diff**2


def polyak_update(target, online, tau):
    """target <- tau * online + (1 - tau) * target, leaf by leaf."""
    return jax.tree_util.tree_map(lambda t, o: tau * o + (1.0 - tau) * t, target, online)
