# rule pair_truth: a dataset's Section 3 pairs with their ground truth (cgcivl.analysis.pairs).
from cgcivl.analysis.pairs import write_ground_truth

p = snakemake.params  # noqa: F821
write_ground_truth(snakemake.input.dataset, snakemake.output[0], discount=0.99,  # noqa: F821
                   num_sources=p.sources, goals_per_source=p.goals_per_source, seed=p.seed,
                   subgoal_steps=p.subgoal_steps)
