# rule provenance: runs.csv and provenance.json from the runs' own files (logic in cgcivl.report.provenance).
from pathlib import Path

from cgcivl.report.provenance import write_provenance

write_provenance(snakemake.input.evals, snakemake.params.final_evals, dict(snakemake.config),
                 Path(snakemake.output.runs).parent)
