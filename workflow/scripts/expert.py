# rule expert: train one low-level SAC expert (logic in cgcivl.data.sac).
from pathlib import Path

from cgcivl.data import sac

hp = dict(snakemake.params.hp)  # noqa: F821
sac.train(snakemake.wildcards.kind, hp, hp["seed"], Path(snakemake.output.params).parent)  # noqa: F821
