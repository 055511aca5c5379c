import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cgcivl import sampling
from conftest import chain_dataset


@pytest.fixture(scope="module")
def data():
    return sampling.from_ogbench(chain_dataset(num_trajectories=50, length=40))


def spec(p_cur, p_traj, geom=True, discount=0.9):
    return sampling.GoalSpec(p_cur, p_traj, round(1 - p_cur - p_traj, 6), geom, discount)


def test_traj_end(data):
    ends = np.asarray(data.traj_end)
    assert ends[0] == 38 and ends[38] == 38 and ends[39] == 77  # 39 transitions per trajectory


@pytest.mark.parametrize("p_cur, p_traj", [(0.2, 0.5), (0.0, 1.0), (0.0, 0.0), (0.3, 0.0)])
def test_goal_kind_frequencies(p_cur, p_traj):
    n = 200_000
    kinds = np.asarray(sampling.goal_kinds(jax.random.PRNGKey(0), (n,), spec(p_cur, p_traj)))
    freq = np.bincount(kinds, minlength=3) / n
    expected = np.array([p_cur, p_traj, 1 - p_cur - p_traj])
    np.testing.assert_allclose(freq, expected, atol=4 * np.sqrt(0.25 / n) + 1e-5)


@pytest.mark.parametrize("geom", [True, False])
def test_future_goals_stay_in_trajectory(data, geom):
    idxs = jax.random.randint(jax.random.PRNGKey(1), (50_000,), 0, data.size)
    fut = np.asarray(sampling.future_idxs(jax.random.PRNGKey(2), data, idxs, spec(0.0, 1.0, geom)))
    idxs, ends = np.asarray(idxs), np.asarray(data.traj_end)[np.asarray(idxs)]
    assert np.all(fut <= ends)
    assert np.all(fut >= np.minimum(idxs + 1, ends))  # strictly later, unless the state is the last one
    assert np.all(ends - fut < 39)


def test_geometric_offsets_have_mean_one_over_one_minus_discount():
    big = sampling.from_ogbench(chain_dataset(num_trajectories=1, length=100_000))
    idxs = jnp.zeros(100_000, jnp.int32)
    off = np.asarray(sampling.future_idxs(jax.random.PRNGKey(3), big, idxs, spec(0.0, 1.0, True, 0.99)))
    assert abs(off.mean() - 100.0) < 2.0 and off.min() >= 1


def test_uniform_future_is_uniform_over_rest():
    one = sampling.from_ogbench(chain_dataset(num_trajectories=1, length=12))  # rows 0..10, end 10
    idxs = jnp.zeros(110_000, jnp.int32)
    fut = np.asarray(sampling.future_idxs(jax.random.PRNGKey(4), one, idxs, spec(0.0, 1.0, False)))
    counts = np.bincount(fut, minlength=11)[1:]
    # OGBench rounds u * 1 + (1 - u) * 10: the two end rows get half the weight of the inner rows.
    expected = np.array([0.5] + [1.0] * 8 + [0.5]) / 9
    np.testing.assert_allclose(counts / counts.sum(), expected, atol=0.01)


def test_reward_and_mask_rule(data):
    bspec = sampling.BatchSpec(4096, spec(0.2, 0.5), spec(0.0, 1.0, False), gc_negative=True)
    batch = jax.jit(sampling.sample_batch, static_argnums=2)(jax.random.PRNGKey(5), data, bspec)
    same = np.asarray(batch["idxs"] == batch["value_goal_idxs"])
    np.testing.assert_array_equal(np.asarray(batch["rewards"]), np.where(same, 0.0, -1.0))
    np.testing.assert_array_equal(np.asarray(batch["masks"]), np.where(same, 0.0, 1.0))
    assert 0.18 < same.mean() < 0.23  # p_cur plus rare coincidences
    np.testing.assert_array_equal(np.asarray(batch["value_goals"]),
                                  np.asarray(data.observations)[np.asarray(batch["value_goal_idxs"])])
    np.testing.assert_allclose(np.asarray(batch["next_observations"] - batch["observations"]), 1 / 40, rtol=1e-5)
    positive = sampling.BatchSpec(64, spec(0.2, 0.5), spec(0.0, 1.0), gc_negative=False)
    b = sampling.sample_batch(jax.random.PRNGKey(6), data, positive)
    np.testing.assert_array_equal(np.asarray(b["rewards"]), np.asarray(b["idxs"] == b["value_goal_idxs"], float))


def test_extra_goal_sets_flag_their_in_trajectory_pairs(data):
    """A named goal set's `<name>_goal_in_trajectory`: the goal row is the state's own or a later one of its
    trajectory. Random goals over 50 trajectories of 39 rows land there about 20 / 1950 of the time on average
    (half a trajectory ahead); current and trajectory goals always."""
    extra = (("random", spec(0.0, 0.0)), ("mixed", spec(0.2, 0.5)))
    bspec = sampling.BatchSpec(20_000, spec(0.2, 0.5), spec(0.0, 1.0), True, None, extra)
    batch = sampling.sample_batch(jax.random.PRNGKey(3), data, bspec)
    idxs, ends = np.asarray(batch["idxs"]), np.asarray(data.traj_end)
    for name, _ in extra:
        rows, flag = np.asarray(batch[f"{name}_goal_idxs"]), np.asarray(batch[f"{name}_goal_in_trajectory"])
        np.testing.assert_array_equal(flag, (ends[rows] == ends[idxs]) & (rows >= idxs))
    random = np.asarray(batch["random_goal_in_trajectory"]).mean()
    assert random == pytest.approx(20 / 1950, abs=0.004)
    assert np.asarray(batch["mixed_goal_in_trajectory"]).mean() >= 0.7  # 0.2 + 0.5 + the random ones
