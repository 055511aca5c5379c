# cgcivl: dataset generation -> training per cell -> evaluation -> Parquet -> Table 1.
#   snakemake --cores 2 table1                                   (default scale, config/config.yaml)
#   snakemake --cores 2 --configfile config/smoke.yaml table1    (CI scale, minutes)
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

try:
    C.check_semantics(config)
except C.ConfigError as err:
    sys.exit(f"error: {err}")

NAME = config["name"]
RESULTS = f"results/{NAME}"
FIGS = f"paper_figs/{NAME}"
CELLS = C.cells(config)
FIGURE_RULES = [f for f in C.FIGURES if f in config.get("figures", {})]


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
        expand(f"{FIGS}/{{fig}}.{{ext}}", fig=FIGURE_RULES, ext=["png", "pdf"]),
        f"{FIGS}/runs.csv",
        f"{FIGS}/provenance.json",
        [f"{FIGS}/section3.md"] if C.report_cells(config) else [],
        [f"{FIGS}/{cell.run_dir}.csv" for cell in CELLS] if config["report"]["run_rows"] else [],


include: "workflow/rules/experts.smk"
include: "workflow/rules/datasets.smk"
include: "workflow/rules/train.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/analysis.smk"
