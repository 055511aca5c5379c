"""IQE: the fast exact union-length formulation against a brute-force interval union, and the
quasimetric properties."""
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cgcivl import nets


def brute_union_length(starts, ends):
    """Merge the intervals one by one after sorting them by start (plain Python)."""
    total, cur_start, cur_end = 0.0, None, None
    for a, b in sorted(zip(starts, ends)):
        if b <= a:
            continue
        if cur_end is None or a > cur_end:
            if cur_end is not None:
                total += cur_end - cur_start
            cur_start, cur_end = a, b
        else:
            cur_end = max(cur_end, b)
    if cur_end is not None:
        total += cur_end - cur_start
    return total


def brute_components(x, y, l):
    xs, ys = x.reshape(-1, l), y.reshape(-1, l)
    return np.array([brute_union_length(a, np.maximum(a, b)) for a, b in zip(xs, ys)])


def random_latents(key, n, dim, ties):
    kx, ky = jax.random.split(key)
    x = jax.random.normal(kx, (n, dim))
    y = jax.random.normal(ky, (n, dim))
    if ties:  # a coarse grid makes equal starts, equal ends, touching and empty intervals common
        x, y = jnp.round(x * 2) / 2, jnp.round(y * 2) / 2
    return x, y


@pytest.mark.parametrize("ties", [False, True])
@pytest.mark.parametrize("l", [1, 3, 8])
def test_union_length_equals_brute_force(ties, l):
    x, y = random_latents(jax.random.PRNGKey(l), 64, 8 * l, ties)
    fast = np.asarray(nets.iqe_components(x, y, l))
    sorted_ref = np.asarray(nets.iqe_components_sorted(x, y, l))
    brute = np.stack([brute_components(np.asarray(xi), np.asarray(yi), l) for xi, yi in zip(x, y)])
    np.testing.assert_allclose(fast, brute, atol=1e-5)
    np.testing.assert_allclose(sorted_ref, brute, atol=1e-5)


def test_union_handcrafted_cases():
    cases = [  # (starts, ends, union length)
        ([0.0, 1.0], [1.0, 2.0], 2.0),   # touching
        ([0.0, 1.0], [2.0, 3.0], 3.0),   # overlapping
        ([0.0, 1.0], [5.0, 2.0], 5.0),   # nested
        ([0.0, 0.0], [1.0, 1.0], 1.0),   # identical
        ([0.0, 0.0], [1.0, 3.0], 3.0),   # equal starts
        ([0.0, 4.0], [1.0, 4.0], 1.0),   # one empty
        ([3.0, 0.0], [4.0, 1.0], 2.0),   # disjoint, out of order
    ]
    for starts, ends, length in cases:
        got = float(nets.interval_union_length(jnp.array(starts), jnp.array(ends)))
        assert got == pytest.approx(length), (starts, ends)


def test_quasimetric_properties():
    key = jax.random.PRNGKey(0)
    x, y = random_latents(key, 256, 64, ties=False)
    z, _ = random_latents(jax.random.PRNGKey(1), 256, 64, ties=False)
    for mix in (0.0, 0.3, 1.0):
        d = lambda a, b: np.asarray(nets.iqe(a, b, 8, mix))  # noqa: E731
        np.testing.assert_allclose(d(x, x), 0.0, atol=1e-6)
        assert (d(x, y) >= 0).all()
        assert (d(x, z) <= d(x, y) + d(y, z) + 1e-5).all()
    assert not np.allclose(nets.iqe(x, y, 8, 0.5), nets.iqe(y, x, 8, 0.5))  # asymmetric


@pytest.mark.parametrize("ties", [False, True])
def test_gradients_finite_and_match_reference(ties):
    x, y = random_latents(jax.random.PRNGKey(2), 32, 64, ties)
    loss = lambda f: lambda a, b: f(a, b, 8).sum()  # noqa: E731
    gx, gy = jax.grad(loss(nets.iqe_components), argnums=(0, 1))(x, y)
    assert np.isfinite(gx).all() and np.isfinite(gy).all()
    # The gradient of a union length is +1 on block ends and -1 on block starts.
    assert set(np.unique(np.asarray(gx))) <= {-1.0, 0.0, 1.0}
    if not ties:  # away from ties the subgradient is unique, so both formulations agree
        rx, ry = jax.grad(loss(nets.iqe_components_sorted), argnums=(0, 1))(x, y)
        np.testing.assert_allclose(gx, rx, atol=1e-6)
        np.testing.assert_allclose(gy, ry, atol=1e-6)


def test_gciqe_value_module():
    net = nets.GCIQEValue((32,), latent_dim=16, dim_per_component=4)
    obs = jax.random.normal(jax.random.PRNGKey(0), (5, 3))
    params = net.init(jax.random.PRNGKey(1), obs, obs)
    np.testing.assert_allclose(net.apply(params, obs, obs), 0.0, atol=1e-6)
    z = net.apply(params, obs, method=nets.GCIQEValue.encode)
    assert z.shape == (5, 16)
