# rule value_analysis: a finished run's values on its dataset's Section 3 pairs (cgcivl.analysis.pairs).
from pathlib import Path

from cgcivl.analysis.pairs import analyse_run

analyse_run(Path(snakemake.input.run).parent, snakemake.input.truth, snakemake.output[0],  # noqa: F821
            floor_margin=snakemake.params.floor_margin, tie_steps=snakemake.params.tie_steps)  # noqa: F821
