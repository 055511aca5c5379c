# rule table1: render Table 1 and the claims beside it from the runs' Parquet (logic in cgcivl.report).
from pathlib import Path

from cgcivl.report.claims import write_claims
from cgcivl.report.table1 import write_table1

out, p = snakemake.output, snakemake.params  # noqa: F821
write_table1(snakemake.input.evals, p.final_evals, Path(out.md).with_suffix(""), p.title)  # noqa: F821
write_claims(snakemake.input.evals, p.final_evals, Path(out.claims_md).with_suffix(""),  # noqa: F821
             f"CGCIVL against each baseline ({p.scale} scale)")
