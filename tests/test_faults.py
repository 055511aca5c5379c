"""Faults never turn into wrong numbers: kill -9 mid-training or mid-collection, a failed write, divergence."""
import errno
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pandas as pd
import pytest

from cgcivl import io
from cgcivl.data import format as fmt
from cgcivl import train as T
from conftest import REPO
from test_train import CELL, OUTPUTS, tiny_hp

pytestmark = pytest.mark.usefixtures("shared_compile_cache")  # the same cell trains several times


def long_hp():
    # Two evaluations and eight checkpoints, with the task's own episode limit (not the smoke cap): the
    # resumed run must redo evaluation as well as training to match the uninterrupted one.
    hp = {**tiny_hp(), "train_steps": 400, "eval_interval": 200}
    hp.pop("eval_max_episode_steps", None)
    return hp


def _spawn(code: str) -> subprocess.Popen:
    env = {**os.environ, "XLA_FLAGS": "--xla_cpu_multi_thread_eigen=false"}
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], cwd=REPO, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def _wait_for(path, proc, timeout=300):
    start = time.time()
    while not path.exists():
        if proc.poll() is not None:
            raise AssertionError(f"process ended before {path} appeared: {proc.stderr.read().decode()[-2000:]}")
        if time.time() - start > timeout:
            raise AssertionError(f"{path} did not appear in {timeout}s")
        time.sleep(0.05)


def test_kill_9_during_training_then_resume_equals_uninterrupted(tiny_pointmaze, tmp_path):
    full, killed = tmp_path / "full", tmp_path / "killed"
    T.train_cell(CELL, long_hp(), tiny_pointmaze[0], full, show_progress=False, checkpoint_interval=50)
    # The child trains past its first checkpoint (step 50) and stops just before saving the second (step
    # 100), touching a file to say so: the kill lands there on any machine, and the 50 steps after the
    # checkpoint are lost and redone.
    parked = tmp_path / "parked"
    proc = _spawn(f"""
        import pathlib, time
        import sys; sys.path.insert(0, 'tests')
        from cgcivl import train as T
        from test_faults import long_hp
        from test_train import CELL
        save, saves = T.save_checkpoint, []
        def park_before_the_second(*args, **kw):
            saves.append(1)
            if len(saves) == 2:
                pathlib.Path({str(parked)!r}).touch()
                time.sleep(3600)
            return save(*args, **kw)
        T.save_checkpoint = park_before_the_second
        T.train_cell(CELL, long_hp(), {str(tiny_pointmaze[0])!r}, {str(killed)!r}, show_progress=False,
                     checkpoint_interval=50)
    """)
    _wait_for(parked, proc)
    assert (killed / T.CHECKPOINT).exists()
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (killed / "eval.parquet").exists() and not (killed / "run.json").exists()
    T.train_cell(CELL, long_hp(), tiny_pointmaze[0], killed, show_progress=False, checkpoint_interval=50)
    import json
    assert json.loads((killed / "run.json").read_text())["resumed_from_step"] >= 50
    for name in OUTPUTS:
        assert (killed / name).read_bytes() == (full / name).read_bytes(), name


def test_kill_9_during_collection_leaves_no_dataset(tmp_path):
    target = tmp_path / "pointmaze-medium-navigate-v0.npz"
    proto = {"dataset": "pointmaze-medium-navigate-v0", "env_name": "pointmaze-medium-v0", "generator": "locomaze",
             "dataset_type": "navigate", "num_train_episodes": 200, "num_val_episodes": 20, "max_episode_steps": 1001,
             "action_noise": 0.5, "behavior_policy": "none", "seed": 0}
    proc = _spawn(f"""
        from cgcivl.data.generate import generate
        generate({proto!r}, {str(target)!r}, show_progress=False)
    """)
    time.sleep(4.0)  # mid-collection (200k steps take ~30 s)
    assert proc.poll() is None, "collection finished before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    leftovers = sorted(p.name for p in tmp_path.iterdir())
    assert not target.exists() and not (tmp_path / (target.name + ".json")).exists(), leftovers


def test_failed_write_leaves_neither_file_nor_temp(tmp_path, monkeypatch):
    import pyarrow.parquet as pq

    def write_half_then_fail(table, where, **kw):
        with open(where, "wb") as f:
            f.write(b"PAR1 half")
        raise OSError("disk full")
    monkeypatch.setattr(pq, "write_table", write_half_then_fail)
    with pytest.raises(OSError, match="disk full"):
        io.save_parquet(tmp_path / "eval.parquet", pd.DataFrame({"a": [1]}))
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("change", ["flipped byte", "truncated"])
def test_a_dataset_changed_after_it_was_made_is_refused_before_any_step(tiny_pointmaze, tmp_path, change):
    src = tiny_pointmaze[0]
    path, sidecar = tmp_path / src.name, fmt.sidecar_path(tmp_path / src.name)
    shutil.copy(src, path)
    shutil.copy(fmt.sidecar_path(src), sidecar)
    blob = bytearray(path.read_bytes())
    if change == "flipped byte":
        blob[len(blob) // 2] ^= 0x01
    else:
        del blob[-200:]
    path.write_bytes(bytes(blob))
    recorded = sidecar.read_bytes()
    with pytest.raises(fmt.DatasetError, match=rf"{path}: changed since it was made: sha256 [0-9a-f]{{64}}, "
                                               rf"its sidecar {sidecar} recorded [0-9a-f]{{64}}"):
        T.train_cell(CELL, tiny_hp(), path, tmp_path / "run", show_progress=False)
    assert sidecar.read_bytes() == recorded  # never rewritten to match
    assert not (tmp_path / "run" / T.CHECKPOINT).exists() and not (tmp_path / "run" / "eval.parquet").exists()
    # the untouched file passes the same check
    assert fmt.check_sidecar(src)["files"][src.name]["sha256"] == io.sha256(src)


def _small_disk(tmp_path, monkeypatch, kilobytes: int):
    """A directory on a device with `kilobytes` of space: a real tmpfs where the tests may mount one (root),
    else a plain directory whose writes fail with ENOSPC once they pass that size."""
    mount = tmp_path / "small"
    mount.mkdir()
    if os.geteuid() == 0 and subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={kilobytes}k", "tmpfs",
                                             str(mount)], capture_output=True).returncode == 0:
        return mount, lambda: subprocess.run(["umount", str(mount)], check=True)
    real_fsync = os.fsync

    def fsync_full(fd):
        if os.fstat(fd).st_size > kilobytes * 1024:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real_fsync(fd)
    monkeypatch.setattr(io.os, "fsync", fsync_full)
    return mount, lambda: None


@pytest.mark.parametrize("what", ["dataset", "checkpoint", "parquet"])
def test_a_full_disk_is_a_clear_error_and_the_previous_file_stays(tmp_path, monkeypatch, what):
    disk, release = _small_disk(tmp_path, monkeypatch, kilobytes=256)
    rng = np.random.default_rng(0)
    small, big = rng.normal(size=(100, 4)), rng.normal(size=(200_000, 4))  # ~3 KB and ~6 MB of floats
    write, path = {
        "dataset": (lambda x: io.save_npz(disk / "d.npz", {"observations": x}), disk / "d.npz"),
        "checkpoint": (lambda x: io.save_bytes(disk / T.CHECKPOINT, x.tobytes()), disk / T.CHECKPOINT),
        "parquet": (lambda x: io.save_parquet(disk / "eval.parquet", pd.DataFrame(x, columns=list("abcd"))),
                    disk / "eval.parquet"),
    }[what]
    try:
        write(small)
        good = path.read_bytes()
        with pytest.raises(io.DiskFullError, match=rf"no space left on the device while writing {path} .*"
                                                   r"the previous file is untouched"):
            write(big)
        assert path.read_bytes() == good
        assert sorted(p.name for p in disk.iterdir()) == [path.name]  # no temporary file left
    finally:
        release()


def test_divergence_stops_with_step_and_loss_and_writes_no_result(tiny_pointmaze, tmp_path):
    hp = {**tiny_hp(), "lr": 1e30}
    with pytest.raises(T.DivergenceError, match=r"diverged at step \d+: (loss '\w+'|a parameter)"):
        T.train_cell(CELL, hp, tiny_pointmaze[0], tmp_path, show_progress=False)
    assert not any((tmp_path / n).exists() for n in ("eval.parquet", "train.parquet", "run.json", "params.msgpack"))


def test_headless_cpu_is_said_once(capsys):
    T._ANNOUNCED.clear()
    line = T.announce_platform()
    T.announce_platform()
    out = capsys.readouterr()
    assert (out.out + out.err).count("cgcivl: JAX on") == 1
    assert "MUJOCO_GL=disabled" in line and ("no GPU found" in line or "cpu" not in line)


def test_runs_without_a_display():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "MUJOCO_GL")}
    code = ("import cgcivl\n"
            "from cgcivl.evaluate import make_eval_env\n"
            "e = make_eval_env('pointmaze-medium-navigate-v0'); e.reset(seed=0); e.step(e.action_space.sample())")
    proc = subprocess.run([sys.executable, "-W", "ignore::DeprecationWarning", "-c", code], env=env,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "DISPLAY" not in proc.stderr  # no GLFW complaint about a missing display


def test_missing_ogbench_asset_is_named(monkeypatch):
    import ogbench

    from cgcivl.evaluate import make_eval_env

    def missing(*a, **k):
        raise FileNotFoundError("assets/point.xml")
    monkeypatch.setattr(ogbench, "make_env_and_datasets", missing)
    with pytest.raises(RuntimeError, match="ogbench asset is missing or broken.*point.xml|point.xml.*ogbench asset"):
        make_eval_env("pointmaze-medium-navigate-v0")
