# rule run_rows: one finished run's tidy rows (logic in cgcivl.report.provenance).
from cgcivl.report.provenance import write_run_rows

write_run_rows(snakemake.input.eval, snakemake.params.final_evals, snakemake.output[0])  # noqa: F821
