"""The low-level SAC experts (cgcivl.data.sac) and the ant / humanoid maze collection that uses them."""
import json

import jax
import jax.numpy as jnp
import numpy as np
import pandas as pd
import pytest

from cgcivl import config as C
from cgcivl.data import generate, sac


def tiny_hp(kind: str, **over) -> dict:
    hp = C.expert_defaults()[kind]
    hp.update(train_steps=120, seed_steps=40, log_interval=40, env_steps_per_chunk=hp["update_every"] * 10,
              actor_hidden_dims=[16, 16], critic_hidden_dims=[16, 16], buffer_size=1000)
    hp.update(over)
    return hp


@pytest.fixture(scope="module", params=["ant", "humanoid"])
def tiny_expert(request, tmp_path_factory):
    kind = request.param
    out = tmp_path_factory.mktemp(f"expert_{kind}")
    record = sac.train(kind, tiny_hp(kind), seed=0, out_dir=out, log=lambda _: None)
    return kind, out, record


def test_tanh_sample_log_prob_is_the_change_of_variables():
    mean, log_std = jnp.array([[0.3, -1.2]]), jnp.array([[-0.5, 0.2]])
    actions, log_prob = sac.tanh_sample(jax.random.PRNGKey(0), mean, log_std)
    u = np.arctanh(np.asarray(actions, np.float64))
    std = np.exp(np.asarray(log_std, np.float64))
    gauss = -0.5 * ((u - np.asarray(mean)) / std) ** 2 - np.log(std) - 0.5 * np.log(2 * np.pi)
    expected = (gauss - np.log(1 - np.tanh(u) ** 2)).sum()
    assert float(log_prob[0]) == pytest.approx(expected, rel=1e-4)
    assert np.all(np.abs(actions) < 1)


def test_buffer_wraps_around_and_counts_rows():
    buf = sac.empty_buffer(5, ob_dim=1, act_dim=1)
    rows = lambda lo, n: {k: jnp.arange(lo, lo + n, dtype=jnp.float32).reshape((n, 1) if k not in  # noqa: E731
                          ("rewards", "masks") else (n,)) for k in buf.data}
    buf = sac.buffer_insert(buf, rows(0, 3))
    assert int(buf.size) == 3 and int(buf.pos) == 3
    buf = sac.buffer_insert(buf, rows(3, 4))  # rows 3..6: 5 and 6 overwrite slots 0 and 1
    assert int(buf.size) == 5 and int(buf.pos) == 2
    np.testing.assert_array_equal(np.asarray(buf.data["rewards"]), [5, 6, 2, 3, 4])


def test_sac_solves_a_contextual_bandit():
    """One-step episodes (mask 0), reward -(a - s)^2: Q learns the reward, the policy's mode goes to a = s."""
    hp = tiny_hp("ant", actor_hidden_dims=[32, 32], critic_hidden_dims=[64, 64], lr=3e-3, batch_size=128,
                 target_entropy_multiplier=-4.0)
    agent = sac.SAC(hp, ob_dim=1, act_dim=1)
    state = agent.init(jax.random.PRNGKey(0))
    rng = np.random.default_rng(0)
    s = rng.uniform(-0.8, 0.8, (2000, 1)).astype(np.float32)
    a = rng.uniform(-1, 1, (2000, 1)).astype(np.float32)
    data = {"observations": s, "actions": a, "rewards": -((a - s) ** 2)[:, 0], "masks": np.zeros(2000, np.float32),
            "next_observations": s}
    buffer = sac.buffer_insert(sac.empty_buffer(2000, 1, 1), data)
    no_new_rows = {k: v[:0] for k, v in data.items()}
    train_chunk = sac.make_train_chunk(agent, 500)
    for _ in range(6):
        state, buffer, info = train_chunk(state, buffer, no_new_rows)
    probe = jnp.array([[-0.6], [0.0], [0.6]])
    mode = np.tanh(np.asarray(agent.actor.apply({"params": state.params["actor"]}, probe)[0]))[:, 0]
    np.testing.assert_allclose(mode, [-0.6, 0.0, 0.6], atol=0.15)
    assert float(info["critic_loss"]) < 0.02


def test_tiny_expert_writes_checkpoint_curve_and_record(tiny_expert):
    kind, out, record = tiny_expert
    curve = pd.read_parquet(out / "curve.parquet")
    assert list(curve["step"]) == [40, 80, 120]
    assert curve["critic_loss"].iloc[1:].notna().all()  # learning starts after the seed steps
    assert json.loads((out / "expert.json").read_text())["kind"] == kind
    policy = sac.load_policy(out)
    action = policy(np.zeros(record["ob_dim"]))
    assert action.shape == (record["act_dim"],) and np.all(np.abs(action) <= 1)
    with pytest.raises(ValueError, match="observation shape"):
        policy(np.zeros(record["ob_dim"] + 1))


def test_gate_rejects_an_expert_that_does_not_walk(tiny_expert, tmp_path):
    kind, out, _ = tiny_expert
    gate = {"directions": 4, "steps": 30, "min_speed": C.expert_defaults()[kind]["gate"]["min_speed"]}
    with pytest.raises(RuntimeError, match="fails the direction gate"):
        sac.gate(out, gate, seed=1, out_path=tmp_path / "gate.json")
    assert not (tmp_path / "gate.json").exists()
    # The same expert under a smoke gate: measured and recorded the same, passed, and marked as smoke.
    record = sac.gate(out, {**gate, "smoke": True}, seed=1, out_path=tmp_path / "gate.json")
    assert record["passed"] and record["smoke"] and not record["walks"]
    assert json.loads((tmp_path / "gate.json").read_text())["smoke"] is True


def test_expert_record_holds_record_gate_and_curve(tiny_expert):
    kind, out, record = tiny_expert
    committed = json.loads(json.dumps(sac.expert_record(out)))  # what cgcivl.records exports, as JSON
    assert committed["hyperparameters"] == record["hyperparameters"] and committed["wall_time_s"] > 0
    assert [row["step"] for row in committed["curve"]] == [40, 80, 120]
    assert committed["gate"] == (json.loads((out / "gate.json").read_text()) if (out / "gate.json").exists()
                                 else None)


class _Walker:
    """A stand-in for a directional env: xy moves by `speed * dt` along the action's first two entries."""

    def __init__(self, speed):
        self.speed, self.z = speed, np.array([1.0, 0.0])
        self.unwrapped = self
        self.dt = 0.1
        self.data = type("Data", (), {"qpos": np.zeros(3)})()

    def reset(self):
        self.data.qpos[:] = 0
        return np.concatenate([np.zeros(3), self.z]), {}

    def step(self, action):
        self.data.qpos[:2] += self.speed * self.dt * np.asarray(action[:2])
        return np.concatenate([self.data.qpos, self.z]), 0.0, False, False, {}


def test_direction_velocities_measure_speed_along_the_command():
    directions = sac.held_out_directions(6)
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1.0)
    follow = lambda ob: ob[-2:]  # noqa: E731  walks where commanded
    np.testing.assert_allclose(sac.direction_velocities(follow, _Walker(2.0), directions, 20), 2.0)
    east = lambda ob: np.array([1.0, 0.0])  # noqa: E731  ignores the command
    assert abs(sac.direction_velocities(east, _Walker(2.0), directions, 20).mean()) < 1e-9


@pytest.mark.parametrize("dataset_type", ["stitch", "navigate"])
def test_maze_generation_with_a_tiny_expert(tiny_expert, tmp_path, dataset_type):
    kind, out, record = tiny_expert
    dataset = f"{kind}maze-medium-{dataset_type}-v0"
    cfg = C.load("config/smoke.yaml")
    proto = C.dataset_protocol(cfg, dataset)
    proto.update(num_train_episodes=2, num_val_episodes=1, max_episode_steps=60, expert_dir=str(out))
    side = generate.generate(proto, tmp_path / f"{dataset}.npz", show_progress=False)
    train = dict(np.load(tmp_path / f"{dataset}.npz"))
    # The maze observes xy where the expert observes the direction: the same width.
    assert train["observations"].shape == (120, record["ob_dim"])
    assert train["actions"].shape == (120, record["act_dim"])
    assert side["expert"]["kind"] == kind and side["expert"]["params_sha256"]


def test_maze_generation_refuses_a_missing_or_wrong_expert(tiny_expert, tmp_path):
    kind, out, _ = tiny_expert
    other = "humanoid" if kind == "ant" else "ant"
    proto = C.dataset_protocol(C.load("config/smoke.yaml"), f"{other}maze-medium-stitch-v0")
    with pytest.raises(ValueError, match=f"not {other}"):
        generate.collect({**proto, "expert_dir": str(out)}, 1)
    with pytest.raises(ValueError, match="need a low-level expert"):
        generate.collect({**proto, "expert_dir": None}, 1)


def test_expert_overrides_merge_into_defaults():
    cfg = {"experts": {"ant": {"train_steps": 5000, "gate": {"min_speed": 0.1}}}, "datasets": []}
    hp = C.expert_hp(cfg, "ant")
    assert hp["train_steps"] == 5000 and hp["gate"]["min_speed"] == 0.1 and hp["gate"]["directions"] == 8
    assert hp["lr"] == 1e-4 and C.expert_hp({}, "humanoid")["q_aggregation"] == "mean"
    assert C.expert_kind("antmaze-giant-stitch-v0") == "ant" and C.expert_kind("pointmaze-giant-stitch-v0") is None
