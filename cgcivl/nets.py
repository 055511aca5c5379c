"""Shared building blocks: MLP, ensembles, goal-conditioned value and Gaussian actor, expectile loss,
Polyak target update. Written once, imported by every agent; architecture as in OGBench's agents."""
from __future__ import annotations

from typing import Sequence

import flax.linen as nn
import jax
import jax.numpy as jnp
import numpy as np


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
    """A sample with the std scaled by `temperature`; temperature 0 gives the mean (evaluation). At a
    temperature of 0 the noise is not drawn: XLA does not fold `0 * noise` away, and drawing it was most of
    an evaluation step's policy call (CGCIVL: 540 -> 126 lines of HLO, 0.63 -> 0.37 ms per call)."""
    if isinstance(temperature, (int, float)) and temperature == 0:
        return mean
    return mean + temperature * jnp.exp(log_std) * jax.random.normal(key, mean.shape)


def jointly(fn, *sets, axis: int = -1) -> list:
    """`[fn(*args) for args in sets]`, computed as one call: the sets' arrays concatenated along their batch
    axis (axis 0 of every argument), the output split back along the output's batch `axis`. One forward of a
    network on several (state, goal) sets instead of one per set: fewer, larger ops, measured to pay at the
    default size for the agents that use it (BENCHMARKS.md, "One forward per network"). Every row of a joint
    forward shares its backward pass, so a set whose output no loss reads belongs in a gradient-free call.
    tests/test_batched.py swaps this for the per-set list above and checks every agent's losses and
    gradients are the same."""
    if len(sets) <= 1:
        return [fn(*args) for args in sets]
    sizes = np.cumsum([args[0].shape[0] for args in sets])[:-1]
    out = fn(*(jnp.concatenate(parts, axis=0) for parts in zip(*sets)))
    return jnp.split(out, sizes, axis=axis)


def expectile_loss(adv, diff, expectile):
    """Asymmetric squared loss |tau - 1(adv < 0)| * diff^2 (Eq. 11's L_2^tau, with the weight taken from
    the advantage `adv` as in OGBench's GCIVL)."""
    weight = jnp.where(adv >= 0, expectile, 1.0 - expectile)
    return weight * diff**2


def polyak_update(target, online, tau):
    """target <- tau * online + (1 - tau) * target, leaf by leaf."""
    return jax.tree_util.tree_map(lambda t, o: tau * o + (1.0 - tau) * t, target, online)


class Scalar(nn.Module):
    """One learned scalar parameter (e.g. QRL's log Lagrange multiplier, IQE's raw mixing weight)."""
    init_value: float = 0.0

    @nn.compact
    def __call__(self):
        return self.param("value", lambda _: jnp.asarray(self.init_value, jnp.float32))


# ---------------------------------------------------------------------------------------------------
# Interval quasimetric embedding (IQE; Wang & Isola, 2022), the quasimetric head of QRL and CGCIVL.
#
# Latents x, y in R^(k*l) are read as k components of l intervals: interval j of component i is
# [x_ij, max(x_ij, y_ij)]. A component's distance is the total length of the union of its intervals;
# d(x, y) = a * max_i d_i + (1 - a) * mean_i d_i with a = sigmoid(learned weight).
#
# `interval_union_length` is exact and needs no argsort or gather. The union of a component's intervals
# is a set of disjoint blocks, so its length is sum(block ends) - sum(block starts). Order the intervals by
# start (equal starts broken by index): interval j's start opens a block iff it is non-empty and no
# earlier-starting interval reaches past it (max of their ends <= a_j; empty intervals end where they
# start, so they never do). Symmetrically, order by end (equal ends broken by index): its end closes a
# block iff no later-ending interval starts before it (min of their starts >= b_j). Each test is one dense
# [l, l] comparison and a masked max (min) per component, reduced along the last axis. The masks carry no
# gradient, so the length is linear in the endpoints given the masks: the backward pass is two selects,
# where autodiff through a sort (or through a sorting network's chain of min/max) costs several times
# the forward.
# ---------------------------------------------------------------------------------------------------


def union_endpoint_masks(starts, ends):
    """(is_block_start, is_block_end) per interval, each [..., l] bool (ends >= starts)."""
    l = starts.shape[-1]
    idx = jnp.arange(l)
    m_first = idx[None, :] < idx[:, None]  # [j, m]: the other interval m has the lower index
    a_j, a_m = starts[..., :, None], starts[..., None, :]
    b_j, b_m = ends[..., :, None], ends[..., None, :]
    starts_earlier = (a_m < a_j) | ((a_m == a_j) & m_first)
    ends_later = (b_m > b_j) | ((b_m == b_j) & m_first)
    reach_of_earlier = jnp.max(jnp.where(starts_earlier, b_m, -jnp.inf), axis=-1)
    start_of_later = jnp.min(jnp.where(ends_later, a_m, jnp.inf), axis=-1)
    nonempty = ends > starts
    return nonempty & (reach_of_earlier <= starts), nonempty & (start_of_later >= ends)


def interval_union_length(starts, ends):
    """Total length of the union of intervals [starts_j, ends_j] over the last axis (ends >= starts)."""
    is_start, is_end = union_endpoint_masks(jax.lax.stop_gradient(starts), jax.lax.stop_gradient(ends))
    return jnp.sum(jnp.where(is_end, ends, 0.0) - jnp.where(is_start, starts, 0.0), axis=-1)


def iqe_components(x, y, dim_per_component: int):
    """Per-component IQE distances, shape [..., k], for latents x, y of shape [..., k * dim_per_component]."""
    shape = (*x.shape[:-1], x.shape[-1] // dim_per_component, dim_per_component)
    xs, ys = x.reshape(shape), y.reshape(shape)
    return interval_union_length(xs, jnp.maximum(xs, ys))


def iqe(x, y, dim_per_component: int, mix):
    """The IQE quasimetric d(x, y) with max-mean mixing weight `mix` in [0, 1]."""
    d = iqe_components(x, y, dim_per_component)
    return mix * d.max(-1) + (1.0 - mix) * d.mean(-1)


def iqe_components_sorted(x, y, dim_per_component: int):
    """OGBench's (and QRL's) formulation of the same per-component distances: argsort the 2l endpoints,
    gather each one's +-1 coverage step (only for intervals with x < y), cumulative-sum the coverage, and
    add up the endpoints where coverage switches on or off. The reference for tests and the benchmark;
    not used in training."""
    shape = (*x.shape[:-1], x.shape[-1] // dim_per_component, dim_per_component)
    x, y = x.reshape(shape), y.reshape(shape)
    valid = x < y
    xy = jnp.concatenate([x, y], axis=-1)
    order = jnp.argsort(xy, axis=-1)
    sorted_xy = jnp.take_along_axis(xy, order, axis=-1)
    steps = jnp.take_along_axis(valid, order % dim_per_component, axis=-1) * jnp.where(order < dim_per_component, -1, 1)
    uncovered_sign = (jnp.cumsum(steps, axis=-1) < 0) * -1.0  # -1 while covered
    switches = jnp.concatenate([uncovered_sign[..., :1], uncovered_sign[..., 1:] - uncovered_sign[..., :-1]], axis=-1)
    return (sorted_xy * switches).sum(-1)


class GCIQEValue(nn.Module):
    """Quasimetric distance d(s, g) = IQE(phi(s), phi(g)) with an MLP encoder phi. `encode` gives phi;
    `distance` takes latents directly (QRL's latent dynamics needs both)."""
    hidden_dims: Sequence[int]
    latent_dim: int
    dim_per_component: int = 8
    layer_norm: bool = True

    def setup(self):
        self.phi = MLP((*self.hidden_dims, self.latent_dim), activate_final=False, layer_norm=self.layer_norm)
        self.raw_mix = Scalar(0.0)

    def encode(self, observations):
        return self.phi(observations)

    def distance(self, z_s, z_g):
        return iqe(z_s, z_g, self.dim_per_component, jax.nn.sigmoid(self.raw_mix()))

    def __call__(self, observations, goals):
        return self.distance(self.encode(observations), self.encode(goals))


class GCBilinearValue(nn.Module):
    """Contrastive critic f(s, [a], g) = phi([s; a]) . psi(g) / sqrt(latent_dim), an ensemble of `num_ensemble`.
    Returns (f, phi, psi) with the ensemble on the leading axis; CRL's Q is exp(f)."""
    hidden_dims: Sequence[int]
    latent_dim: int
    layer_norm: bool = True
    num_ensemble: int = 2

    @nn.compact
    def __call__(self, observations, goals, actions=None):
        mlp_cls = ensemble(MLP, self.num_ensemble)
        dims = (*self.hidden_dims, self.latent_dim)
        sa = observations if actions is None else jnp.concatenate([observations, actions], axis=-1)
        phi = mlp_cls(dims, activate_final=False, layer_norm=self.layer_norm)(sa)
        psi = mlp_cls(dims, activate_final=False, layer_norm=self.layer_norm)(goals)
        f = (phi * psi).sum(-1) / jnp.sqrt(self.latent_dim)
        return f, phi, psi


def ddpgbc_actor_loss(q, log_prob, alpha):
    """DDPG+BC: maximise Q normalised by its mean magnitude (no gradient through the scale), plus
    alpha-weighted behaviour cloning. Returns (loss, q_loss, bc_loss)."""
    q_loss = -q.mean() / jax.lax.stop_gradient(jnp.abs(q).mean() + 1e-6)
    bc_loss = -(alpha * log_prob).mean()
    return q_loss + bc_loss, q_loss, bc_loss


def length_normalize(x):
    """Scale to norm sqrt(dim) (HIQL's subgoal representations live on this sphere). The floor on the norm
    only matters for an exactly zero vector (an all-zero input through zero-bias layers), which would
    otherwise give 0 / 0."""
    norm = jnp.sqrt(jnp.maximum(jnp.sum(x**2, axis=-1, keepdims=True), 1e-24))  # finite gradient at 0 too
    return x / norm * jnp.sqrt(x.shape[-1])


class GoalRep(nn.Module):
    """HIQL's subgoal representation phi([s; g]): an MLP to `rep_dim`, length-normalised (its value network
    reads [s; phi([s; g])]: agents.hiql.SubgoalRepValue)."""
    hidden_dims: Sequence[int]
    rep_dim: int
    layer_norm: bool = True

    @nn.compact
    def __call__(self, observations, goals):
        x = MLP((*self.hidden_dims, self.rep_dim), activate_final=False, layer_norm=self.layer_norm)(
            jnp.concatenate([observations, goals], axis=-1))
        return length_normalize(x)
