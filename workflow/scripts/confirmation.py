# rule confirmation: the screen's large readings on held-out rows, read by the rule (cgcivl.report.screen).
from pathlib import Path

from cgcivl.report.ablation import ablation_rows
from cgcivl.report.screen import run_costs, write_confirmation

i, p, out = snakemake.input, snakemake.params, snakemake.output  # noqa: F821
if p.rule is None:
    raise SystemExit("rule confirmation: the config has no `confirmation` block (the readings and rule to confirm)")
runs = ablation_rows(i.analyses, i.runs, p.final_evals, p.policy_values)
write_confirmation(runs, run_costs(i.run_jsons), p.rule, list(p.datasets), i.screen, Path(out.csv).with_suffix(""),
                   p.title, p.about, p.descriptions)
