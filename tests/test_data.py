import json

import numpy as np
import pytest
from ogbench.utils import load_dataset

from cgcivl.data import format as fmt
from cgcivl.data import locomaze


def test_files_have_ogbench_keys_dtypes_and_sizes(tiny_pointmaze):
    path, proto = tiny_pointmaze
    for p, episodes in [(path, proto["num_train_episodes"]), (fmt.val_path(path), proto["num_val_episodes"])]:
        with np.load(p) as f:
            assert set(f.files) == {"observations", "actions", "terminals", "qpos", "qvel"}
            assert f["observations"].dtype == np.float32 and f["observations"].shape[1] == 2
            assert f["actions"].dtype == np.float32 and f["actions"].shape[1] == 2
            assert f["terminals"].dtype == bool
            assert f["qpos"].dtype == np.float32 and f["qvel"].dtype == np.float32
            n = len(f["observations"])
            assert n == episodes * proto["max_episode_steps"]  # no early termination while collecting
            ends = np.flatnonzero(f["terminals"])
            assert len(ends) == episodes and ends[-1] == n - 1
            assert np.all(np.diff(np.r_[-1, ends]) == proto["max_episode_steps"])
            assert np.all(np.abs(f["actions"]) <= 1.0)
            # Pointmaze observations are the agent's xy, which is qpos.
            np.testing.assert_allclose(f["observations"], f["qpos"], atol=1e-6)


def test_loadable_by_ogbench(tiny_pointmaze):
    path, proto = tiny_pointmaze
    d = load_dataset(str(path), compact_dataset=False)
    per_episode = proto["max_episode_steps"] - 1  # the last step of each episode has no next observation
    assert len(d["observations"]) == proto["num_train_episodes"] * per_episode
    np.testing.assert_allclose(d["next_observations"][:-1][d["terminals"][:-1] == 0], d["observations"][1:][d["terminals"][:-1] == 0])


def test_sidecar_records_provenance(tiny_pointmaze):
    path, proto = tiny_pointmaze
    side = json.loads(open(str(path) + ".json").read())
    assert side["protocol"] == proto and side["source"] == "generated"
    assert side["files"][path.name]["episodes"] == proto["num_train_episodes"]
    assert {"jax", "ogbench", "mujoco"} <= set(side["versions"]) and "git_commit" in side


def test_same_seed_same_bytes(tiny_pointmaze, tmp_path):
    from cgcivl.data.generate import generate

    path, proto = tiny_pointmaze
    again = tmp_path / path.name
    generate(proto, again, show_progress=False)
    with np.load(path) as a, np.load(again) as b:
        for k in a.files:
            np.testing.assert_array_equal(a[k], b[k])


def test_navigate_goal_cells_exclude_straight_hallways():
    maze = np.array([
        [1, 1, 1, 1, 1],
        [1, 0, 0, 0, 1],
        [1, 1, 1, 0, 1],
        [1, 1, 1, 0, 1],
        [1, 1, 1, 1, 1],
    ])
    # (1,2) is a horizontal hallway and (2,3) a vertical one; (1,1) is a dead end and (1,3) a corner.
    assert locomaze.navigate_goal_cells(maze) == [(1, 1), (1, 3), (3, 3)]


def test_stitch_goals_are_four_cells_away():
    maze = np.array([[1] * 8, [1, 0, 0, 0, 0, 0, 0, 1], [1] * 8])
    np.random.seed(0)
    for _ in range(20):
        assert locomaze.stitch_goal_cell(maze, (1, 1)) == (1, 5)
    assert locomaze.stitch_goal_cell(np.array([[1, 1, 1], [1, 0, 1], [1, 1, 1]]), (1, 1)) == (1, 1)


def write_npz(path, arrays):
    with open(path, "wb") as f:
        np.savez(f, **arrays)


def good_arrays(tiny_pointmaze):
    with np.load(tiny_pointmaze[0]) as f:
        return {k: f[k].copy() for k in f.files}


def test_validator_accepts_generated(tiny_pointmaze):
    fmt.validate_file(tiny_pointmaze[0], num_episodes=4, max_episode_steps=60, ob_dim=2, act_dim=2)


@pytest.mark.parametrize("corrupt, reason", [
    (lambda a: a.pop("actions"), "missing keys ['actions']"),
    (lambda a: a.__setitem__("observations", np.where(np.arange(len(a["observations"]))[:, None] == 7, np.nan, a["observations"]).astype(np.float32)), "non-finite value at row 7"),
    (lambda a: [a.__setitem__(k, v[:-10]) for k, v in list(a.items())], "the last episode has no terminal"),
    (lambda a: a.__setitem__("terminals", a["terminals"].astype(np.float32)), "dtype float32, expected bool"),
])
def test_validator_rejects_bad_files(tiny_pointmaze, tmp_path, corrupt, reason):
    arrays = good_arrays(tiny_pointmaze)
    corrupt(arrays)
    bad = tmp_path / "bad.npz"
    write_npz(bad, arrays)
    with pytest.raises(fmt.DatasetError) as err:
        fmt.validate_file(bad)
    assert str(bad) in str(err.value) and reason in str(err.value)


def test_validator_rejects_wrong_obs_dim_and_truncated_zip(tiny_pointmaze, tmp_path):
    with pytest.raises(fmt.DatasetError, match=r"the env's is \(29,\)"):
        fmt.validate_file(tiny_pointmaze[0], ob_dim=29)
    truncated = tmp_path / "trunc.npz"
    truncated.write_bytes(tiny_pointmaze[0].read_bytes()[:500])
    with pytest.raises(fmt.DatasetError, match="cannot be read"):
        fmt.validate_file(truncated)
    with pytest.raises(fmt.DatasetError, match="does not exist"):
        fmt.validate_file(tmp_path / "missing.npz")
