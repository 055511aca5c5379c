"""Training jobs claim cores of their own (cgcivl.cores): distinct cores while both live, none for a job
beyond the free ones, and a dead job's core free again at once."""
import json
import os
import subprocess
import sys

import pytest

from cgcivl.cores import claim_cores

CORES = sorted(os.sched_getaffinity(0))

# A claimant: claims, reports its claim and affinity, then holds them until its stdin closes.
CLAIMANT = """
import json, os, sys
from cgcivl.cores import claim_cores
got = claim_cores(int(sys.argv[1]), sys.argv[2])
print(json.dumps({"claimed": got, "affinity": sorted(os.sched_getaffinity(0))}), flush=True)
sys.stdin.read()
"""


def start_claimant(count, lock_dir):
    proc = subprocess.Popen([sys.executable, "-c", CLAIMANT, str(count), str(lock_dir)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True)
    return proc, json.loads(proc.stdout.readline())


def stop(proc):
    proc.stdin.close()
    proc.wait(timeout=30)


@pytest.mark.skipif(len(CORES) < 2, reason="needs at least 2 cores")
def test_jobs_side_by_side_get_distinct_cores_and_a_dead_jobs_core_is_free_again(tmp_path):
    first, a = start_claimant(1, tmp_path)
    others = [start_claimant(1, tmp_path) for _ in range(len(CORES) - 1)]
    try:
        claims = [a["claimed"]] + [info["claimed"] for _, info in others]
        assert all(c is not None and len(c) == 1 for c in claims)
        assert sorted(c[0] for c in claims) == CORES  # every core once
        assert all(info["affinity"] == info["claimed"] for info in [a] + [i for _, i in others])
        extra, info = start_claimant(1, tmp_path)  # no core free: runs unpinned on all of them
        assert info == {"claimed": None, "affinity": CORES}
        stop(extra)
        stop(first)  # its lock goes with the process
        again, info = start_claimant(1, tmp_path)
        assert info["claimed"] == a["claimed"]
        stop(again)
    finally:
        for proc, _ in others:
            stop(proc)


def test_claiming_every_core_pins_nothing(tmp_path):
    assert claim_cores(len(CORES), str(tmp_path)) is None
    assert sorted(os.sched_getaffinity(0)) == CORES
    assert not list(tmp_path.iterdir())


def test_a_count_below_one_is_refused(tmp_path):
    with pytest.raises(ValueError, match="count 0: allowed at least 1"):
        claim_cores(0, str(tmp_path))
