# rule dataset: OGBench's official files if configured and present, else generated with one process per
# thread of the rule (logic in cgcivl.data.generate).
from cgcivl.data.generate import prepare

prepare(snakemake.params.protocol, snakemake.output.train, snakemake.params.official_dir,
        show_progress=snakemake.params.progress, workers=snakemake.threads)
