# rule screen: a declared screen's cells and its rule's outcome (logic in cgcivl.report.screen).
from pathlib import Path

from cgcivl.report.ablation import ablation_rows
from cgcivl.report.screen import run_costs, write_screen

i, p, out = snakemake.input, snakemake.params, snakemake.output  # noqa: F821
if p.rule is None:
    raise SystemExit("rule screen: the config has no `screen` block (the rule to read the screen by)")
runs = ablation_rows(i.analyses, i.runs, p.final_evals, p.policy_values)
write_screen(runs, run_costs(i.run_jsons), p.rule, [tuple(x) for x in p.expected], Path(out.csv).with_suffix(""),
             p.title, p.about, p.descriptions, p.final_evals)
