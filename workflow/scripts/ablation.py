# rule ablation: the Section 3 value analysis of every cell, success beside (logic in cgcivl.report.ablation).
from pathlib import Path

from cgcivl.report.ablation import write_ablation

p, out = snakemake.params, snakemake.output  # noqa: F821
write_ablation(snakemake.input.analyses, snakemake.input.runs, p.final_evals,  # noqa: F821
               Path(out.csv).with_suffix(""), p.title, p.about, p.descriptions, p.policy_values)
