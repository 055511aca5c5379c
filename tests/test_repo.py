"""The repository as a fresh clone sees it: no tracked file may depend on the machine that committed it."""
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import REPO

# Absolute paths of someone's machine: a home directory (Linux, macOS, Windows) or root's home. The
# literals are split ("/ro" "ot/") so that this file, which the scan reads too, does not name them itself.
MACHINE_PATH = re.compile(rb"(/ho" rb"me/[A-Za-z0-9_.-]+/|/Us" rb"ers/[A-Za-z0-9_.-]+/|/ro" rb"ot/|[A-Za-z]:\\\\?Users\\)")


def tracked_entries() -> list[tuple[str, str]]:
    """(git mode, path) of every file in the index; mode 120000 is a symbolic link."""
    if not (REPO / ".git").exists():
        pytest.skip(f"{REPO} is not a git checkout: there is no index to read")
    out = subprocess.run(["git", "ls-files", "-s", "-z"], cwd=REPO, check=True, capture_output=True).stdout
    entries = []
    for record in out.split(b"\0"):
        if record:
            meta, path = record.split(b"\t", 1)
            entries.append((meta.split()[0].decode(), path.decode()))
    return entries


def symlinks_leaving_the_repo(entries, root: Path) -> list[str]:
    """Tracked symbolic links whose target is absolute or resolves outside `root`."""
    bad = []
    for mode, path in entries:
        if mode != "120000":
            continue
        target = subprocess.run(["git", "cat-file", "-p", f":{path}"], cwd=root, check=True,
                                capture_output=True).stdout.decode()
        resolved = os.path.normpath(os.path.join(root, os.path.dirname(path), target))
        if os.path.isabs(target) or os.path.commonpath([resolved, str(root)]) != str(root):
            bad.append(f"{path} -> {target}")
    return bad


def machine_paths_in(data: bytes, own_paths: list[bytes]) -> set[str]:
    """Absolute paths of a machine named in a file's bytes: any home directory, and this checkout's own
    location and this user's home (which a clone elsewhere does not have)."""
    found = {m.group(0).decode(errors="replace") for m in MACHINE_PATH.finditer(data)}
    found |= {p.decode() for p in own_paths if p and p in data}
    return found


def test_the_detectors_find_what_they_look_for(tmp_path):
    home, root_home = "/ho" "me/alice/", "/ro" "ot/"
    assert machine_paths_in(b'{"venv": "%s.cache/x"}' % home.encode(), []) == {home}
    assert machine_paths_in(b"cache at %s.cache/cgcivl-venv" % root_home.encode(), []) == {root_home}
    assert machine_paths_in(b"see /srv/ci/checkout/results", [b"/srv/ci/checkout"]) == {"/srv/ci/checkout"}
    assert machine_paths_in(b"results/<name>/runs/gcivl/seed0/eval.parquet", [b"/srv/ci/checkout"]) == set()
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    (tmp_path / "inside").write_text("x")
    for name, target in [("venv", root_home + ".cache/venv"), ("up", "../elsewhere"), ("ok", "inside")]:
        os.symlink(target, tmp_path / name)
    subprocess.run(["git", "add", "-A"], cwd=tmp_path, check=True)
    out = subprocess.run(["git", "ls-files", "-s"], cwd=tmp_path, check=True, capture_output=True, text=True)
    entries = [(line.split()[0], line.split("\t", 1)[1]) for line in out.stdout.splitlines()]
    assert sorted(symlinks_leaving_the_repo(entries, tmp_path)) == ["up -> ../elsewhere",
                                                                    f"venv -> {root_home}.cache/venv"]


def absolute_paths_in_json(obj) -> list[str]:
    """Every string in a JSON document that is an absolute file path (a directory and a name at least):
    what committed records must not carry, as it names the directories of the machine that wrote them,
    whoever's and wherever the checkout (a clone elsewhere finds no home or own path in them to flag)."""
    if isinstance(obj, dict):
        return [p for v in obj.values() for p in absolute_paths_in_json(v)]
    if isinstance(obj, list):
        return [p for v in obj for p in absolute_paths_in_json(v)]
    return [obj] if isinstance(obj, str) and ABSOLUTE_PATH.match(obj) else []


ABSOLUTE_PATH = re.compile(r"^(/[^/\s]+){2,}$|^[A-Za-z]:\\")


def test_the_json_path_detector_finds_absolute_paths_only():
    record = {"dataset_path": "/srv/ci/checkout/results/d.npz", "cell": {"dataset": "pointmaze-large-navigate-v0"},
              "list": ["results/default/datasets/d.npz", "C:\\data\\d.npz", "/", "a/b", "1/2 steps"],
              "versions": {"python": "3.11.9"}, "url": "https://example.org/x/y"}
    assert absolute_paths_in_json(record) == ["/srv/ci/checkout/results/d.npz", "C:\\data\\d.npz"]


def test_no_tracked_json_records_an_absolute_path():
    """Committed run records and provenance: every path in them is relative (cgcivl.records exports run.json so)."""
    offenders = {}
    for mode, path in tracked_entries():
        if mode != "120000" and path.endswith(".json") and (REPO / path).is_file():
            if hits := absolute_paths_in_json(json.loads((REPO / path).read_text())):
                offenders[path] = hits
    assert offenders == {}


def test_no_tracked_symlink_points_outside_the_repository():
    assert symlinks_leaving_the_repo(tracked_entries(), REPO) == []


def test_no_tracked_file_names_a_path_of_the_machine_it_was_made_on():
    own = [str(REPO).encode(), os.path.expanduser("~").encode() + b"/"]
    own = [p for p in own if p not in (b"/", b"//")]
    offenders = {}
    for mode, path in tracked_entries():
        if mode == "120000" or not (REPO / path).is_file():
            continue
        if hits := machine_paths_in((REPO / path).read_bytes(), own):
            offenders[path] = sorted(hits)
    assert offenders == {}


def test_venv_is_ignored_as_a_directory_and_as_a_link(tmp_path):
    """This .gitignore, in a scratch repository (whatever this checkout's own .venv is): a .venv link and a
    .venv directory are both ignored."""
    subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
    shutil.copy(REPO / ".gitignore", tmp_path / ".gitignore")
    ignored = lambda path: subprocess.run(["git", "check-ignore", "-q", path], cwd=tmp_path).returncode == 0  # noqa: E731
    os.symlink(tmp_path.parent, tmp_path / ".venv")
    assert ignored(".venv"), "a .venv link"
    os.remove(tmp_path / ".venv")
    (tmp_path / ".venv" / "bin").mkdir(parents=True)
    (tmp_path / ".venv" / "bin" / "python").write_text("")
    assert ignored(".venv/bin/python") and ignored(".venv/"), "a .venv directory"
