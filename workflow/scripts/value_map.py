# rule value_map: a trained agent's values and actions over a point maze for one goal (cgcivl.analysis.value_map).
from pathlib import Path

from cgcivl.analysis.value_map import write_value_map

run_dir = Path(snakemake.input.run).parent  # noqa: F821
write_value_map(run_dir, int(snakemake.wildcards.task), snakemake.output[0],  # noqa: F821
                snakemake.params.points_per_cell)  # noqa: F821
