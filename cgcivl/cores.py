"""Pinning a training process to CPU cores no other training process holds.

XLA's CPU runtime runs independent ops of one program concurrently on a thread pool sized by the cores the
process may use, whatever `--xla_cpu_multi_thread_eigen=false` says: two training jobs side by side on a
2-core machine each spread over both cores and get in each other's way. Pinned to a core each, they train
faster together (BENCHMARKS.md, "How a 2-core machine trains"). Snakemake names no cores, so jobs claim
them themselves: one lock file per core in a directory every job of this user shares, held (flock) for
the life of the process, so a killed job's cores are free again at once.

Pinning must happen before JAX starts its runtime (the thread pool is sized then): call `claim_cores`
before the first JAX computation.
"""
from __future__ import annotations

import fcntl
import os
import tempfile

_held: list = []  # open lock files: a claim lasts as long as the process


def default_lock_dir() -> str:
    return os.path.join(tempfile.gettempdir(), f"cgcivl-cores-{os.getuid()}")


def claim_cores(count: int, lock_dir: str | None = None) -> list[int] | None:
    """Pin this process to `count` of the cores it may run on that no other claimant holds, and return
    them; None (and no pinning) when `count` covers every core it may use anyway, or when fewer than
    `count` are free (more jobs than cores: the OS shares them as before)."""
    if count < 1:
        raise ValueError(f"claim_cores: count {count}: allowed at least 1")
    available = sorted(os.sched_getaffinity(0))
    if count >= len(available):
        return None
    lock_dir = lock_dir or default_lock_dir()
    os.makedirs(lock_dir, exist_ok=True)
    claimed, files = [], []
    for cpu in available:
        handle = open(os.path.join(lock_dir, f"cpu{cpu}.lock"), "a")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.close()
            continue
        claimed.append(cpu)
        files.append(handle)
        if len(claimed) == count:
            break
    if len(claimed) < count:
        for handle in files:
            handle.close()
        return None
    os.sched_setaffinity(0, claimed)
    _held.extend(files)
    return claimed
