"""The user docs stay true to the repository: every file they name exists, the Table 1 rows README shows
are the rendered ones, and the costs README states are the ones the committed records sum to."""
import json
import re
from pathlib import Path

import pandas as pd
import pytest

REPO = Path(__file__).resolve().parents[1]
DOCS = ["README.md", "REPRODUCTION.md", "BENCHMARKS.md", "results/README.md", "paper_figs/README.md",
        "paper_figs/default/before-fix/README.md", "workflow/README.md", "config/README.md", "cgcivl/data/README.md",
        "cgcivl/agents/README.md", "cgcivl/report/README.md"]
TOP_LEVEL = ("cgcivl/", "config/", "workflow/", "tests/", "benchmarks/", "paper_figs/", ".ci/")


def not_yet_run(path: str) -> bool:
    """A scale's outputs that its config makes and this checkout does not commit: the smoke scale's (CI
    re-makes them) and those of a config whose folder is not here yet (a scale not run)."""
    parts = path.split("/")
    if parts[0] != "paper_figs" or len(parts) < 3:
        return False
    return parts[1] == "smoke" or ((REPO / "config" / f"{parts[1]}.yaml").exists()
                                   and not (REPO / "paper_figs" / parts[1]).exists())


def named_paths(text: str) -> list[str]:
    """The repository paths a doc names in backticks: a path under one of the top-level folders, without
    placeholders (<name>, {md,csv}, *) or a git revision (`git show c0ffee:path`)."""
    found = []
    for token in re.findall(r"`([^`\s]+)`", text):
        token = token.rstrip(".,:;)")
        if token.startswith(TOP_LEVEL) and not re.search(r"[<>{}*\[\]$|=:]", token):
            found.append(token)
    return found


@pytest.mark.parametrize("doc", DOCS)
def test_every_file_a_doc_names_exists(doc):
    missing = [p for p in named_paths((REPO / doc).read_text())
               if not (REPO / p).exists() and not not_yet_run(p)]
    assert not missing, f"{doc} names files that are not in the repository: {missing}"


def test_the_path_finder_sees_paths_and_skips_placeholders():
    text = ("`paper_figs/default/table1.md`, `results/<name>/runs`, `paper_figs/<name>/table1.{md,csv}`, "
            "`git show d07ce2f:paper_figs/default/run_log.txt`, `cgcivl/nope.py`.")
    assert named_paths(text) == ["paper_figs/default/table1.md", "cgcivl/nope.py"]
    assert not_yet_run("paper_figs/smoke/table1.md") and not not_yet_run("paper_figs/default/nope.md")


def test_reproduction_shows_table1_rows_as_rendered():
    doc = (REPO / "REPRODUCTION.md").read_text().splitlines()
    shown = [line for line in doc if line.startswith("| pointmaze")]
    rendered = {source: (REPO / source).read_text().splitlines()
                for source in ("paper_figs/default/table1.md", "paper_figs/long/table1.md")}
    assert len(shown) == 8 + 1  # the default's six rows and two averages, the long scale's row
    stale = [line for line in shown if not any(line in lines for lines in rendered.values())]
    assert not stale, f"REPRODUCTION.md shows Table 1 rows that the rendered tables do not have: {stale}"


def test_readme_states_the_default_table1_cost_the_records_sum_to():
    runs = pd.read_csv(REPO / "paper_figs" / "default" / "runs.csv")
    table1 = runs[runs["variant"] == "default"]
    collection = sum(json.loads(p.read_text())["wall_time_s"]
                     for p in (REPO / "paper_figs" / "default" / "datasets").glob("*.npz.json"))
    readme = (REPO / "README.md").read_text()
    job_hours = table1[["compile_time_s", "train_time_s", "eval_time_s"]].sum().sum() / 3600  # README's job-hour
    stated = (f"Table 1's {len(table1)} runs took {job_hours:.1f} job-hours", f"about {job_hours / 2:.1f} h on",
              f"after {collection / 60:.0f} min of dataset collection")
    for text in stated:
        assert text in " ".join(readme.split()), text
