# rule dataset: OGBench's official files if configured and present, else generated with one process per
# thread of the rule (logic in cgcivl.data.generate).
from cgcivl.data.generate import prepare

# The guard matters: collection workers are spawned processes, which re-import this script as their main
# module; without it each would start collecting (and spawning) again.
if __name__ == "__main__":
    prepare(snakemake.params.protocol, snakemake.output.train, snakemake.params.official_dir,  # noqa: F821
            show_progress=snakemake.params.progress, workers=snakemake.threads)  # noqa: F821
