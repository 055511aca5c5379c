# rule exact_problem: CGCIVL's readings trained on the exact small problem (cgcivl.analysis.exact).
from cgcivl.analysis.exact import write_table

write_table(snakemake.output[0], snakemake.params.steps, snakemake.params.seeds)  # noqa: F821
