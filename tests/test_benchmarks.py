"""The benchmark command (benchmarks/bench.py) runs from the checkout; what it measures is in BENCHMARKS.md."""
import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
BENCH = [sys.executable, str(REPO / "benchmarks" / "bench.py")]


def test_comparisons_ask_for_the_commit_they_compare_against():
    proc = subprocess.run([*BENCH, "--only", "compare"], capture_output=True, text=True, cwd=REPO)
    assert proc.returncode == 2 and "give --baseline COMMIT" in proc.stderr


def test_the_recorded_measurements_render_as_tables():
    records = REPO / "benchmarks" / "cpu-2core.jsonl"
    names = {json.loads(line)["name"] for line in records.read_text().splitlines() if line.strip()}
    out = subprocess.run([*BENCH, "--render", str(records)], capture_output=True, text=True, cwd=REPO, check=True).stdout
    assert all(f"**{name}**" in out for name in names)


def test_the_memory_probe_reports_a_peak_above_its_dataset(tmp_path):
    rows, ob_dim = 200_000, 50  # 2 x 40 MB of observations (and next observations)
    out = subprocess.run([sys.executable, str(REPO / "benchmarks" / "probe.py"), "memory", "--kind", "load",
                          "--rows", str(rows), "--ob-dim", str(ob_dim), "--act-dim", "2"],
                         capture_output=True, text=True, cwd=tmp_path, check=True).stdout
    assert float(out.split()[-1]) > 2 * rows * ob_dim * 4 / 2**20
