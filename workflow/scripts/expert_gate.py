# rule expert_gate: the direction-following check that gates an expert's use (cgcivl.data.sac.gate).
from pathlib import Path

from cgcivl.data import sac

sac.gate(Path(snakemake.output[0]).parent, dict(snakemake.params.gate), snakemake.params.seed,  # noqa: F821
         snakemake.output[0])  # noqa: F821
