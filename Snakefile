# cgcivl: dataset generation -> training per cell -> evaluation -> Parquet -> Table 1.
#   snakemake --cores 2 table1                                   (default scale, config/config.yaml)
#   snakemake --cores 2 table1 --configfile config/smoke.yaml    (CI scale, minutes)
import sys
from pathlib import Path

from snakemake.utils import min_version, validate

min_version("9.0")


# The default config only when no --configfile is given: a `configfile:` directive would be deep-merged
# *under* a --configfile, leaking default-scale overrides into the smoke and paper scales. (--config values
# alone, e.g. `--config restrict=...`, still land on top of the default config.)
if not workflow.overwrite_configfiles:

    configfile: "config/config.yaml"


validate(config, str(Path(workflow.basedir) / "workflow" / "schemas" / "config.schema.yaml"))

from cgcivl import config as C  # noqa: E402
from cgcivl import records as R  # noqa: E402

try:
    C.check_semantics(config)
except C.ConfigError as err:
    sys.exit(f"error: {err}")
from cgcivl.analysis.exact import check_variants  # noqa: E402

try:
    check_variants(config.get("exact", {}).get("variants") or [])
except ValueError as err:
    sys.exit(f"error: exact.variants: {err}")

NAME = config["name"]
RESULTS = f"results/{NAME}"
FIGS = f"paper_figs/{NAME}"
CELLS = C.cells(config)
FIGURE_RULES = [f for f in C.FIGURES if f in config.get("figures", {})]

# `snakemake --report paper_figs/<name>/report.html --configfile ...` after a run: one self-contained page
# of the items marked report(...) in the rules, with captions from workflow/report/.


report: "workflow/report/workflow.rst"


wildcard_constraints:
    dataset="|".join(d.replace(".", r"\.") for d in C.dataset_protocols()),
    method="[a-z]+",
    variant="[A-Za-z0-9_.-]+",
    seed=r"\d+",
    kind="ant|humanoid",
    task=r"[1-5]",


rule all:
    input:
        expand(f"{FIGS}/table1.{{ext}}", ext=["md", "csv", "tex"]),
        expand(f"{FIGS}/performance_profile.{{ext}}", ext=["png", "pdf", "csv"]),
        expand(f"{FIGS}/{{fig}}.{{ext}}", fig=FIGURE_RULES, ext=["png", "pdf"]),
        f"{FIGS}/runs.csv",
        f"{FIGS}/provenance.json",
        f"{FIGS}/reproduction_tables.md",
        [f"{FIGS}/section3.md"] if C.report_cells(config) else [],


# `snakemake --lint` reports two kinds of item, each left on purpose (tests/test_workflow.py fails on any other):
# - "No log directive defined": jobs print their progress and errors to the terminal, where a user running
#   a cell watches them (under SLURM the executor keeps each job's output in .snakemake/slurm_logs/), and
#   every result records its own provenance (run.json, dataset sidecars, Parquet metadata).
# - "Specify a conda environment or container for each rule": one locked virtual environment
#   (environment.lock, every package pinned) serves every rule, so per-rule environments would only repeat it.
include: "workflow/rules/common.smk"
include: "workflow/rules/experts.smk"
include: "workflow/rules/datasets.smk"
include: "workflow/rules/train.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/analysis.smk"
