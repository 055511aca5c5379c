# rule section3_report: Section 3's value analysis of the report seeds as one table (logic in cgcivl.report).
from pathlib import Path

from cgcivl.report.section3 import write_section3_report

out = snakemake.output  # noqa: F821
write_section3_report(snakemake.input.summaries, Path(out.csv).with_suffix(""), snakemake.params.title)  # noqa: F821
