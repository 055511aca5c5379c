# rule dataset: OGBench's official files if configured and present, else generated (logic in cgcivl.data.generate).
from cgcivl.data.generate import prepare

prepare(snakemake.params.protocol, snakemake.output.train, snakemake.params.official_dir,
        show_progress=snakemake.params.progress)
