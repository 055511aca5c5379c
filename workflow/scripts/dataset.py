# rule dataset: collect one dataset by its protocol (logic in cgcivl.data.generate).
from cgcivl.data.generate import generate

generate(snakemake.params.protocol, snakemake.output.train, show_progress=snakemake.params.progress)
