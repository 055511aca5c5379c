"""Atomic file writes and run provenance.

Nothing half-written is ever taken for a result: every output is written to a temporary file in the same
directory and renamed into place, so a killed job leaves either the old file or none (and at most a
`<name>.tmp-<pid>` beside it, removed by the next write of that file).
"""
from __future__ import annotations

import contextlib
import datetime
import errno
import functools
import glob
import hashlib
import importlib.metadata
import json
import os
import platform
import subprocess
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

PACKAGES = (
    "cgcivl", "jax", "jaxlib", "flax", "optax", "numpy", "mujoco", "gymnasium", "ogbench",
    "pandas", "pyarrow", "snakemake",
)


class DiskFullError(OSError):
    """The device ran out of space (or quota) while an output was written; nothing took its name."""


# Crash-recovery tests only (tests/test_workflow.py): seconds to hold each finished temporary file before
# its rename, so that a kill can be made to land while an output is being written. Unset: no wait.
HOLD_ENV = "CGCIVL_TEST_HOLD_BEFORE_RENAME"


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike):
    """Yield a temporary path next to `path`; rename it onto `path` only if the block succeeds. A full
    device raises DiskFullError naming `path`; the previous file there, if any, is untouched."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # A temporary file of `path` left by a writer that was killed: Snakemake gives each output one job, so
    # any such file is stale (never a result, the rename never came) and goes before the new write.
    for stale in path.parent.glob(f"{glob.escape(path.name)}.tmp-*"):
        stale.unlink(missing_ok=True)
    tmp = path.with_name(f"{path.name}.tmp-{os.getpid()}")
    try:
        yield tmp
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        if os.environ.get(HOLD_ENV):
            time.sleep(float(os.environ[HOLD_ENV]))
        os.replace(tmp, path)
    except OSError as err:
        if err.errno not in (errno.ENOSPC, errno.EDQUOT):
            raise
        previous = "the previous file is untouched" if path.exists() else "no file was there before"
        raise DiskFullError(err.errno, f"no space left on the device while writing {path} ({err.strerror}); "
                                       f"nothing was written under its name and {previous}; free space "
                                       f"and run again") from err
    finally:
        if tmp.exists():
            tmp.unlink()


def save_npz(path, arrays: dict[str, np.ndarray]) -> None:
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:  # a file object: np.savez would append '.npz' to a bare name
            np.savez_compressed(f, **arrays)


def save_bytes(path, blob: bytes) -> None:
    with atomic_path(path) as tmp:
        tmp.write_bytes(blob)


def save_json(path, obj) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(obj, indent=2, sort_keys=True, default=_json_default) + "\n")


def save_parquet(path, frame: pd.DataFrame, metadata: dict | None = None) -> None:
    """Write a frame with `metadata` (JSON) in the file's schema, so a Parquet file carries its provenance."""
    table = pa.Table.from_pandas(frame, preserve_index=False)
    if metadata:
        merged = dict(table.schema.metadata or {})
        merged[b"cgcivl"] = json.dumps(metadata, sort_keys=True, default=_json_default).encode()
        table = table.replace_schema_metadata(merged)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)


def parquet_metadata(path) -> dict:
    meta = pq.read_schema(path).metadata or {}
    return json.loads(meta.get(b"cgcivl", b"{}"))


def _json_default(obj):
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def sha256(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def package_versions() -> dict[str, str]:
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def git_commit() -> str:
    """The commit of the cgcivl checkout, with '-dirty' when tracked files differ from it."""
    try:
        commit = _git("rev-parse", "HEAD").strip()
        dirty = bool(_git("status", "--porcelain", "--untracked-files=no").strip())
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return commit + ("-dirty" if dirty else "")


REPO_ROOT = Path(__file__).resolve().parent.parent
# What a run's numbers depend on besides its hyperparameters (its config hash), seed, dataset and packages:
# the code training and evaluation read. Its fingerprint (`code_fingerprint`) is recorded with every run.
TRAINING_CODE = ("cgcivl/agents", "cgcivl/nets.py", "cgcivl/sampling.py", "cgcivl/train.py", "cgcivl/evaluate.py",
                 "cgcivl/data/format.py", "workflow/scripts/train.py")
TRAINING_CODE_WORDS = "the files under " + ", ".join(TRAINING_CODE)
# What a rendered report depends on besides the runs it reads: the code and configuration that render it.
RENDER_CODE = ("Snakefile", "cgcivl", "config", "workflow")


def _git(*args, root: Path = REPO_ROOT) -> str:
    return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, check=True).stdout


def _blob_id(content: bytes) -> str:
    """git's id of a file's content (what `git ls-tree` lists), so a working tree and a commit compare."""
    return hashlib.sha1(b"blob %d\0" % len(content) + content).hexdigest()


def _fingerprint(entries: dict[str, str]) -> str:
    return hashlib.sha256("".join(f"{p} {b}\n" for p, b in sorted(entries.items())).encode()).hexdigest()[:16]


def code_fingerprint(paths=TRAINING_CODE, root: Path = REPO_ROOT) -> str:
    """A short hash of the Python files under `paths` as the checkout holds them now (committed or not)."""
    files = {}
    for path in paths:
        found = [root / path] if (root / path).is_file() else sorted((root / path).rglob("*.py"))
        files.update({f.relative_to(root).as_posix(): _blob_id(f.read_bytes()) for f in found
                      if "__pycache__" not in f.parts})
    return _fingerprint(files)


@functools.lru_cache(maxsize=None)
def code_fingerprint_at(commit: str, paths=TRAINING_CODE, root: Path = REPO_ROOT) -> str | None:
    """`code_fingerprint` of `paths` as commit `commit` holds them (None where git does not know it)."""
    try:
        listing = _git("ls-tree", "-r", commit, "--", *paths, root=root)
    except (OSError, subprocess.CalledProcessError):
        return None
    entries = {}
    for line in listing.splitlines():
        meta, path = line.split("\t", 1)
        if path.endswith(".py"):
            entries[path] = meta.split()[2]
    return _fingerprint(entries)


def code_commit(paths=RENDER_CODE, root: Path = REPO_ROOT) -> str:
    """The commit that last changed `paths`, with '-dirty' where the checkout's copies differ from HEAD's:
    what a render names as its maker, the same before and after commits that only add its outputs."""
    try:
        commit = _git("log", "-1", "--format=%H", "--", *paths, root=root).strip()
        dirty = bool(_git("status", "--porcelain", "--untracked-files=no", "--", *paths, root=root).strip())
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return (commit or "unknown") + ("-dirty" if dirty else "")


# Vector extensions XLA's CPU code generation targets when the host has them: runs of the same code, config
# and seed on hosts that differ here need not agree bit for bit (REPRODUCTION.md).
VECTOR_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512bw", "avx512_bf16", "amx_tile", "asimd", "sve")


def cpu_description() -> dict:
    """The host CPU's model name and which of VECTOR_FLAGS it has (from /proc/cpuinfo; empty where absent)."""
    try:
        info = Path("/proc/cpuinfo").read_text()
    except OSError:
        return {}
    fields = dict(line.split(":", 1) for line in info.splitlines() if ":" in line)
    fields = {k.strip(): v.strip() for k, v in fields.items()}
    flags = set((fields.get("flags") or fields.get("Features") or "").split())
    return {"cpu_model": fields.get("model name", ""), "vector_flags": [f for f in VECTOR_FLAGS if f in flags]}


def made_by_code(record: dict, root: Path = REPO_ROOT) -> str | None:
    """The training-code fingerprint of the run a record (run.json) describes: as it records it, else of its
    recorded commit where that is clean and known to git; None where neither tells."""
    commit = record.get("git_commit") or ""
    if record.get("training_code") or commit.endswith("-dirty") or commit in ("", "unknown"):
        return record.get("training_code")
    return code_fingerprint_at(commit, root=root)


def provenance() -> dict:
    """What every result records beside its config and seed."""
    return {
        "git_commit": git_commit(),
        "training_code": code_fingerprint(),
        "versions": package_versions(),
        "machine": {"platform": platform.platform(), "processor": platform.machine(), "cpus": os.cpu_count(),
                    **cpu_description()},
    }


def utc_now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def cli_description(doc: str) -> str:
    """A command's --help description: its module docstring's first paragraph, on one line."""
    return " ".join(doc.strip().split("\n\n")[0].split())


def markdown_table(header, rows) -> list[str]:
    """A GitHub-flavoured Markdown table as lines: the header, the rule, then one line per row (cells
    rendered with str); the one table writer every report uses."""
    header = [str(h) for h in header]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in rows:
        cells = [str(c) for c in row]
        if len(cells) != len(header):
            raise ValueError(f"markdown table row has {len(cells)} cells, the header {len(header)}: {cells}")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def span(values, fmt: str = "{}") -> str:
    """The range of `values` for a caption: '128' where all are equal, else '64-256' (each by `fmt`)."""
    values = sorted(set(values))
    return fmt.format(values[0]) if len(values) == 1 else f"{fmt.format(values[0])}-{fmt.format(values[-1])}"


def counted(n: int, noun: str) -> str:
    """`n` of a regular noun for a caption or legend: '1 dataset', '3 datasets'."""
    return f"{n} {noun}{'s' if n != 1 else ''}"
