"""Training runs: checkpoints, resuming after an interruption, and refusing a checkpoint it cannot trust."""
import json

import pytest

from cgcivl import config as C
from cgcivl import train as T


def tiny_hp(method="gcivl"):
    cfg = C.load("config/smoke.yaml")
    hp = C.resolve(cfg, C.Cell(method, "pointmaze-medium-navigate-v0", "default", 0))
    hp.update(train_steps=40, log_interval=10, eval_interval=20, eval_episodes=1, eval_tasks=[1],
              value_hidden_dims=[16, 16], actor_hidden_dims=[16, 16], batch_size=32)
    return hp


CELL = C.Cell("gcivl", "pointmaze-medium-navigate-v0", "default", 0)
OUTPUTS = ("eval.parquet", "train.parquet", "params.msgpack")


@pytest.fixture(scope="module")
def uninterrupted(tiny_pointmaze, tmp_path_factory):
    out = tmp_path_factory.mktemp("full")
    T.train_cell(CELL, tiny_hp(), tiny_pointmaze[0], out, show_progress=False, checkpoint_interval=10)
    return out


def test_finished_run_leaves_no_checkpoint(uninterrupted):
    assert not (uninterrupted / T.CHECKPOINT).exists()
    assert json.loads((uninterrupted / "run.json").read_text())["resumed_from_step"] is None


def _interrupt_after_checkpoints(monkeypatch, n):
    saved = []
    real = T.save_checkpoint

    def save_then_maybe_die(*args, **kwargs):
        real(*args, **kwargs)
        saved.append(args[3])
        if len(saved) == n:
            raise KeyboardInterrupt("simulated kill")
    monkeypatch.setattr(T, "save_checkpoint", save_then_maybe_die)
    return saved


@pytest.mark.parametrize("interrupt_after", [1, 3])  # before and after the first evaluation (step 20)
def test_resumed_run_equals_uninterrupted(tiny_pointmaze, uninterrupted, tmp_path, monkeypatch, interrupt_after):
    saved = _interrupt_after_checkpoints(monkeypatch, interrupt_after)
    with pytest.raises(KeyboardInterrupt):
        T.train_cell(CELL, tiny_hp(), tiny_pointmaze[0], tmp_path, show_progress=False, checkpoint_interval=10)
    assert (tmp_path / T.CHECKPOINT).exists() and not (tmp_path / "eval.parquet").exists()
    monkeypatch.undo()
    T.train_cell(CELL, tiny_hp(), tiny_pointmaze[0], tmp_path, show_progress=False, checkpoint_interval=10)
    assert json.loads((tmp_path / "run.json").read_text())["resumed_from_step"] == saved[-1]
    for name in OUTPUTS:
        assert (tmp_path / name).read_bytes() == (uninterrupted / name).read_bytes(), name


def test_corrupt_checkpoint_is_reported(tiny_pointmaze, tmp_path):
    (tmp_path / T.CHECKPOINT).write_bytes(b"\x00not a checkpoint")
    with pytest.raises(T.CheckpointError, match="corrupt checkpoint"):
        T.train_cell(CELL, tiny_hp(), tiny_pointmaze[0], tmp_path, show_progress=False)
    assert not (tmp_path / "eval.parquet").exists()


def test_checkpoint_of_other_hyperparameters_is_refused(tiny_pointmaze, tmp_path, monkeypatch):
    _interrupt_after_checkpoints(monkeypatch, 1)
    with pytest.raises(KeyboardInterrupt):
        T.train_cell(CELL, tiny_hp(), tiny_pointmaze[0], tmp_path, show_progress=False, checkpoint_interval=10)
    monkeypatch.undo()
    other = {**tiny_hp(), "lr": 1e-3}
    with pytest.raises(T.CheckpointError, match="another cell, config or dataset"):
        T.train_cell(CELL, other, tiny_pointmaze[0], tmp_path, show_progress=False, checkpoint_interval=10)
