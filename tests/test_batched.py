"""One forward per network and parameter set (nets.apply_on_sets) computes the same losses and gradients as
one forward per (state, goal) set: for every agent and every variant that changes which sets are read."""
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cgcivl import nets, sampling
from cgcivl.agents import batch_spec, make_agent
from conftest import chain_dataset, small_hp

# Every agent whose losses read a network on several sets (GCBC reads none), and every variant that
# changes which sets are read or with which gradient.
CASES = [("gcivl", {}), ("gciql", {}), ("qrl", {}), ("qrl", {"actor_loss": "awr"}), ("crl", {}), ("hiql", {}),
         ("hiql", {"low_actor_rep_grad": True}), ("cgcivl", {}), ("cgcivl", {"hierarchical": False}),
         ("cgcivl", {"quasimetric_distillation": False}), ("cgcivl", {"policy_value": "theta_d"})]


def test_apply_on_sets_splits_what_it_concatenates():
    w = jnp.arange(6.0).reshape(3, 2)
    fn = lambda x, y: jnp.stack([x @ w, y @ w])  # noqa: E731  output batch axis 1, like a twin ensemble
    sets = [(jnp.ones((2, 3)), jnp.zeros((2, 3))), (jnp.full((4, 3), 2.0), jnp.ones((4, 3)))]
    for got, (x, y) in zip(nets.apply_on_sets(fn, sets, axis=1), sets):
        np.testing.assert_array_equal(got, fn(x, y))
    assert [o.shape for o in nets.apply_on_sets(fn, sets, batched=False, axis=1)] == [(2, 2, 2), (2, 4, 2)]


@pytest.mark.parametrize("method, overrides", CASES, ids=[f"{m}-{'-'.join(o) or 'default'}" for m, o in CASES])
def test_batched_losses_and_gradients_equal_the_plain_ones(method, overrides):
    data = sampling.from_ogbench(chain_dataset(num_trajectories=8, length=12, dim=3))
    hp = small_hp(method, batch_size=32, value_hidden_dims=[32, 32], actor_hidden_dims=[32, 32], **overrides)
    batched, plain = make_agent(method, hp, 1, batched=True), make_agent(method, hp, 1, batched=False)
    state = batched.init(jax.random.PRNGKey(0), data.observations[:1], data.observations[:1])
    target = jax.tree_util.tree_map(lambda x: 0.9 * x + 0.01, state.target_params)  # online != target
    batch = sampling.sample_batch(jax.random.PRNGKey(1), data, batch_spec(batched))
    rng = jax.random.PRNGKey(2)
    # eagerly (op by op): no compilation, and nothing XLA could rewrite differently in the two
    results = [jax.grad(agent.total_loss, has_aux=True)(state.params, target, batch, rng) for agent in (batched, plain)]
    (g_b, info_b), (g_p, info_p) = results
    assert set(info_b) == set(info_p)
    for name in info_b:
        np.testing.assert_allclose(info_b[name], info_p[name], rtol=1e-4, atol=1e-5, err_msg=name)
    flat_b, flat_p = jax.tree_util.tree_leaves_with_path(g_b), jax.tree_util.tree_leaves(g_p)
    assert len(flat_b) == len(flat_p)
    for (path, a), b in zip(flat_b, flat_p):
        scale = max(float(jnp.abs(b).max()), 1e-3)
        assert float(jnp.abs(a - b).max()) <= 1e-4 * scale + 1e-6, jax.tree_util.keystr(path)
