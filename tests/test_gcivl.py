import functools

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cgcivl import config as C
from cgcivl import nets, sampling
from cgcivl.agents import batch_spec, make_agent
from cgcivl.agents.common import awr_weight
from cgcivl.agents.gcivl import expectile_td_loss
from cgcivl.train import train_chunk
from conftest import chain_dataset


def test_value_loss_on_hand_computed_batch():
    v = jnp.array([[-1.0, -2.0], [-1.5, -2.5]])
    v_target = jnp.array([[-1.2, -2.2], [-1.0, -2.0]])
    next_v_target = jnp.array([[-0.5, 0.0], [-0.7, 0.0]])
    rewards, masks = jnp.array([-1.0, 0.0]), jnp.array([1.0, 0.0])
    # adv = (-1 + 0.9 * -0.7 + 1.1, 0 + 0 + 2.1) = (-0.53, 2.1) -> weights (0.1, 0.9)
    # member 0: q = (-1.45, 0), diff = (-0.45, 2.0); member 1: q = (-1.63, 0), diff = (-0.13, 2.5)
    expected = (0.1 * 0.45**2 + 0.9 * 2.0**2) / 2 + (0.1 * 0.13**2 + 0.9 * 2.5**2) / 2
    loss = expectile_td_loss(v, v_target, next_v_target, rewards, masks, 0.9, 0.9)
    assert float(loss) == pytest.approx(expected, rel=1e-6)
    assert expected == pytest.approx(4.62347, rel=1e-6)


def test_awr_weight_and_gaussian_log_prob():
    np.testing.assert_allclose(awr_weight(jnp.array([0.0, 0.1, 1.0]), 10.0), [1.0, np.e, 100.0], rtol=1e-6)
    lp = nets.gaussian_log_prob(jnp.zeros(2), jnp.zeros(2), jnp.array([1.0, 0.0]))
    assert float(lp) == pytest.approx(-0.5 - np.log(2 * np.pi), rel=1e-6)
    lp = nets.gaussian_log_prob(jnp.zeros(1), jnp.log(jnp.array([2.0])), jnp.array([2.0]))
    assert float(lp) == pytest.approx(-0.5 - np.log(2.0) - 0.5 * np.log(2 * np.pi), rel=1e-6)


def test_expectile_loss_is_asymmetric():
    w = nets.expectile_loss(jnp.array([1.0, -1.0]), jnp.array([2.0, 2.0]), 0.9)
    np.testing.assert_allclose(w, [3.6, 0.4], rtol=1e-6)


def gcivl_hp(**kw):
    hp = dict(C.agent_defaults()["gcivl"])
    hp.update(value_hidden_dims=[64, 64], actor_hidden_dims=[64, 64], batch_size=256, lr=1e-3, tau=0.05)
    hp.update(kw)
    return hp


def test_values_approach_minus_discounted_distance_on_a_chain():
    """On a deterministic chain, V(s_i, s_j) -> -(1 - gamma^(j-i)) / (1 - gamma) for every j >= i."""
    discount, length = 0.95, 11
    data = sampling.from_ogbench(chain_dataset(num_trajectories=20, length=length))
    hp = gcivl_hp(discount=discount, value_p_curgoal=0.2, value_p_trajgoal=0.8, value_p_randomgoal=0.0,
                  value_geom_sample=False)
    agent = make_agent("gcivl", hp, action_dim=1)
    state = agent.init(jax.random.PRNGKey(0), data.observations[:1], data.observations[:1])
    chunk = jax.jit(functools.partial(train_chunk, agent, batch_spec(agent), 1000))
    key = jax.random.PRNGKey(1)
    for _ in range(4):
        state, key, _ = chunk(state, key, data)
    i, j = np.triu_indices(length - 1)
    obs = jnp.asarray(i[:, None] / length, jnp.float32)
    goals = jnp.asarray(j[:, None] / length, jnp.float32)
    v = np.asarray(agent.value(state.params["value"], obs, goals).mean(0))
    truth = -(1 - discount ** (j - i)) / (1 - discount)
    assert np.abs(v - truth).max() < 0.5, np.c_[i, j, v, truth][np.abs(v - truth) > 0.5]
    assert np.corrcoef(v, truth)[0, 1] > 0.995


def test_update_is_pure_and_vmappable_over_seeds():
    data = sampling.from_ogbench(chain_dataset(num_trajectories=5, length=11))
    hp = gcivl_hp()
    agent = make_agent("gcivl", hp, action_dim=1)
    spec = batch_spec(agent)
    keys = jax.random.split(jax.random.PRNGKey(0), 2)
    init = jax.vmap(lambda k: agent.init(k, data.observations[:1], data.observations[:1]))(keys)
    run = jax.jit(jax.vmap(functools.partial(train_chunk, agent, spec, 5), in_axes=(0, 0, None)))
    states, _, metrics = run(init, keys, data)
    single = jax.jit(functools.partial(train_chunk, agent, spec, 5))
    s0, _, m0 = single(jax.tree_util.tree_map(lambda x: x[0], init), keys[0], data)
    np.testing.assert_allclose(metrics["value_loss"][0], m0["value_loss"], rtol=1e-5)
    assert int(states.step[1]) == 5
