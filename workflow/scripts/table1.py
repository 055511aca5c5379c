# rule table1: render Table 1 from the runs' Parquet (logic in cgcivl.report.table1).
from pathlib import Path

from cgcivl.report.table1 import write_table1

write_table1(snakemake.input.evals, snakemake.params.final_evals,
             Path(snakemake.output.md).with_suffix(""), snakemake.params.title)
