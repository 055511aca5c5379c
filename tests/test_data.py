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
    (lambda a: a.__setitem__("terminals", a["terminals"] * np.float32(2)), "values other than 0/1"),
    (lambda a: a.__setitem__("actions", a["actions"].astype(np.int32)), "expected a float type"),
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


@pytest.mark.parametrize("dataset, buttons", [("cube-double-play-v0", None), ("scene-play-v0", 2),
                                              ("puzzle-3x3-play-v0", 9)])
def test_manipspace_play_generation(tmp_path, dataset, buttons):
    from cgcivl import config as C
    from cgcivl.data.generate import generate

    proto = dict(C.dataset_protocols()[dataset])
    proto.update(dataset=dataset, num_train_episodes=2, num_val_episodes=1, max_episode_steps=60, seed=1)
    path = tmp_path / f"{dataset}.npz"
    generate(proto, path, show_progress=False)
    env = __import__("ogbench").make_env_and_datasets(dataset, env_only=True)
    fmt.validate_file(path, num_episodes=2, max_episode_steps=60, ob_dim=env.observation_space.shape[0],
                      act_dim=env.action_space.shape[0])
    with np.load(path) as f:
        if buttons is None:
            assert "button_states" not in f.files
        else:
            assert f["button_states"].dtype == np.int64 and f["button_states"].shape == (120, buttons)
            assert set(np.unique(f["button_states"])) <= {0, 1}
        assert np.abs(f["actions"]).max() <= 1.0 and np.abs(np.diff(f["observations"], axis=0)).max() > 0


def test_scene_health_check():
    from cgcivl.data.manipspace import scene_episode_ok

    qpos = np.zeros((5, 25), np.float32)
    qpos[:, 14:17] = [0.4, 0.0, 0.02]
    assert scene_episode_ok(qpos)
    qpos[2, 15] = 0.29                                  # cube behind the visible area
    assert not scene_episode_ok(qpos)
    qpos[2, 15], qpos[3, 15:17] = 0.0, [-0.31, 0.07]    # in front, at drawer height: fine
    assert scene_episode_ok(qpos)
    qpos[3, 16] = 0.02                                  # in front, not in the drawer
    assert not scene_episode_ok(qpos)


def test_p_stack_ranges():
    from cgcivl.data.manipspace import episode_p_stack

    np.random.seed(0)
    assert episode_p_stack("cube-single-v0") == 0.0
    draws = [episode_p_stack("cube-quadruple-v0") for _ in range(200)]
    assert 0.1 <= min(draws) and max(draws) <= 0.5
    assert episode_p_stack("scene-v0") == 0.5 and episode_p_stack("puzzle-4x4-v0") == 0.5


def test_official_files_are_validated_and_used(tiny_pointmaze, tmp_path):
    from cgcivl.data.generate import prepare

    path, proto = tiny_pointmaze
    official = tmp_path / "official"
    official.mkdir()
    for src in (path, fmt.val_path(path)):
        (official / src.name).write_bytes(src.read_bytes())
    proto = {**proto, "num_full_train_episodes": 4}  # the full protocol an official file must match
    out = tmp_path / "run" / path.name
    side = prepare(proto, out, official_dir=official, show_progress=False)
    assert side["source"] == "official" and out.read_bytes() == path.read_bytes()
    assert json.loads(open(str(out) + ".json").read())["files"][path.name]["sha256"] == side["files"][path.name]["sha256"]

    arrays = good_arrays(tiny_pointmaze)
    arrays["qvel"][3, 0] = np.inf
    write_npz(official / path.name, arrays)
    with pytest.raises(fmt.DatasetError, match=rf"{official / path.name}: key 'qvel' has a non-finite value at row 3"):
        prepare(proto, tmp_path / "run2" / path.name, official_dir=official, show_progress=False)
    assert not (tmp_path / "run2" / path.name).exists()


def test_without_official_files_it_generates(tiny_pointmaze, tmp_path):
    from cgcivl.data.generate import prepare

    _, proto = tiny_pointmaze
    side = prepare(proto, tmp_path / "gen.npz", official_dir=tmp_path / "empty", show_progress=False)
    assert side["source"] == "generated"


def test_workers_do_not_change_the_data(tiny_pointmaze, tmp_path):
    from cgcivl.data import generate as G

    _, proto = tiny_pointmaze
    proto = {**proto, "num_train_episodes": 3, "num_val_episodes": 1, "max_episode_steps": 30}
    old = G.CHUNK_EPISODES
    G.CHUNK_EPISODES = 2  # several chunks from 4 episodes
    try:
        one = G.collect(proto, 4, workers=1)
        two = G.collect(proto, 4, workers=2)
    finally:
        G.CHUNK_EPISODES = old
    assert len(one) == len(two) == 4
    for a, b in zip(one, two):
        np.testing.assert_array_equal(np.asarray(a["observations"]), np.asarray(b["observations"]))
        np.testing.assert_array_equal(np.asarray(a["actions"]), np.asarray(b["actions"]))
    assert not np.array_equal(np.asarray(one[0]["observations"]), np.asarray(one[2]["observations"]))


class _Space:
    def __init__(self, shape, low=-1.0, high=1.0):
        self.shape, self.low, self.high = shape, np.full(shape, low), np.full(shape, high)


def test_protocol_check_counts_moving_episodes_and_gates_long_ones():
    from cgcivl.data import check

    # Three 250-step maze episodes: the first walks 5 units, the second stays, the third steps 2 units out.
    qpos = np.zeros((750, 2), np.float32)
    qpos[:250, 0] = np.linspace(0, 5, 250)
    qpos[500:, 1] = np.linspace(0, 2, 250)
    terminals = np.zeros(750, bool)
    terminals[[249, 499, 749]] = True
    arrays = {"observations": qpos, "actions": np.full((750, 2), 0.5, np.float32), "terminals": terminals,
              "qpos": qpos}
    env = type("Env", (), {"observation_space": _Space((2,)), "action_space": _Space((2,))})()
    env.unwrapped = type("Maze", (), {"_maze_unit": 4.0})()
    record = check.check(arrays, {"num_episodes": 3, "max_episode_steps": 250}, env)
    assert record["episodes"] == {"count": 3, "expected": 3}
    assert record["episode_steps"] == {"min": 250, "max": 250, "cap": 250}
    assert record["moved_share"] == pytest.approx({"agent": 1 / 3, "any": 1 / 3})
    problems = check.failures(record)
    assert len(problems) == 1 and "33%" in problems[0]
    assert check.failures(record, gated=False) == []
    # With a 2-unit cell the third episode moves too: 2 of 3, above the 50% gate.
    env.unwrapped._maze_unit = 2.0
    assert check.failures(check.check(arrays, {}, env)) == []
    # Actions outside the env's box are named.
    arrays["actions"][3, 1] = 1.5
    assert "outside the env's" in check.failures(check.check(arrays, {}, env), gated=False)[0]


def test_protocol_check_of_manipspace_objects_and_buttons():
    from cgcivl.data import check

    env = __import__("ogbench").make_env_and_datasets("scene-play-v0", env_only=True)
    objects = check.moving_objects(env)
    assert set(objects) == {"object_joint_0", "drawer_slide", "window_slide"}
    assert objects["object_joint_0"] == ("free", 14) and objects["drawer_slide"] == ("slide", 23)
    n = 400
    qpos = np.zeros((2 * n, 25), np.float32)
    qpos[:n, 14] = np.linspace(0, 0.01, n)          # episode 1: the cube creeps 1 cm (not a move)
    qpos[n:, 23] = np.linspace(0, -0.1, n)          # episode 2: the drawer opens 10 cm
    buttons = np.zeros((2 * n, 2), np.int64)
    buttons[100:, 0] = 1                            # episode 1: a button toggled
    terminals = np.zeros(2 * n, bool)
    terminals[[n - 1, 2 * n - 1]] = True
    share = check.moved_share({"qpos": qpos, "button_states": buttons}, check.episode_bounds(terminals),
                              objects, None)
    assert share == {"object_joint_0": 0.0, "drawer_slide": 0.5, "window_slide": 0.0, "buttons": 0.5, "any": 1.0}
