# rule exact_problem: CGCIVL's readings on the exact small problem (cgcivl.analysis.exact).
from cgcivl.analysis.exact import write_tables

write_tables(snakemake.output.csv, snakemake.output.md, snakemake.params.steps, snakemake.params.seeds)  # noqa: F821
