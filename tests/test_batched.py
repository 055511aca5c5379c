"""A joint forward of a network on several (state, goal) sets (nets.jointly) computes the same losses and
gradients as one forward per set: for every agent and every variant that changes which sets are read."""
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cgcivl import nets, sampling
from cgcivl.agents import batch_spec, make_agent
from conftest import chain_dataset, small_hp

# Every agent whose losses read a network jointly on several sets (GCBC, GCIQL and CRL read none), and every
# variant that changes which sets are read or with which gradient.
CASES = [("gcivl", {}), ("qrl", {}), ("qrl", {"actor_loss": "awr"}), ("hiql", {}),
         ("hiql", {"low_actor_rep_grad": True}), ("cgcivl", {}), ("cgcivl", {"hierarchical": False}),
         ("cgcivl", {"quasimetric_distillation": False}), ("cgcivl", {"policy_value": "theta_d"})]


def one_forward_per_set(fn, *sets, axis=-1):
    return [fn(*args) for args in sets]


def test_jointly_splits_what_it_concatenates():
    w = jnp.arange(6.0).reshape(3, 2)
    fn = lambda x, y: jnp.stack([x @ w, y @ w])  # noqa: E731  output batch axis 1, like a twin ensemble
    sets = [(jnp.ones((2, 3)), jnp.zeros((2, 3))), (jnp.full((4, 3), 2.0), jnp.ones((4, 3)))]
    got = nets.jointly(fn, *sets, axis=1)
    assert [o.shape for o in got] == [(2, 2, 2), (2, 4, 2)]
    for out, (x, y) in zip(got, sets):
        np.testing.assert_array_equal(out, fn(x, y))


@pytest.mark.parametrize("method, overrides", CASES, ids=[f"{m}-{'-'.join(o) or 'default'}" for m, o in CASES])
def test_joint_losses_and_gradients_equal_the_plain_ones(method, overrides, monkeypatch):
    data = sampling.from_ogbench(chain_dataset(num_trajectories=8, length=12, dim=3))
    hp = small_hp(method, batch_size=32, value_hidden_dims=[32, 32], actor_hidden_dims=[32, 32], **overrides)
    agent = make_agent(method, hp, 1)
    state = agent.init(jax.random.PRNGKey(0), data.observations[:1], data.observations[:1])
    target = jax.tree_util.tree_map(lambda x: 0.9 * x + 0.01, state.target_params)  # online != target
    batch = sampling.sample_batch(jax.random.PRNGKey(1), data, batch_spec(agent))
    rng = jax.random.PRNGKey(2)
    # eagerly (op by op): no compilation, and nothing XLA could rewrite differently in the two
    g_b, info_b = jax.grad(agent.total_loss, has_aux=True)(state.params, target, batch, rng)
    calls = []
    monkeypatch.setattr(nets, "jointly", lambda *args, **kw: calls.append(1) or one_forward_per_set(*args, **kw))
    g_p, info_p = jax.grad(agent.total_loss, has_aux=True)(state.params, target, batch, rng)
    assert calls and set(info_b) == set(info_p)
    for name in info_b:
        np.testing.assert_allclose(info_b[name], info_p[name], rtol=1e-4, atol=1e-5, err_msg=name)
    flat_b, flat_p = jax.tree_util.tree_leaves_with_path(g_b), jax.tree_util.tree_leaves(g_p)
    assert len(flat_b) == len(flat_p)
    for (path, a), b in zip(flat_b, flat_p):
        scale = max(float(jnp.abs(b).max()), 1e-3)
        assert float(jnp.abs(a - b).max()) <= 1e-4 * scale + 1e-6, jax.tree_util.keystr(path)
