# rule confirmation: the screen's large readings on held-out rows, read by the rule (cgcivl.report.screen).
from pathlib import Path

from cgcivl.report.ablation import ablation_rows
from cgcivl.report.screen import run_costs, write_confirmation
from cgcivl.results import load_finals

i, p, out = snakemake.input, snakemake.params, snakemake.output  # noqa: F821
if "need" not in p.rule:
    raise SystemExit("rule confirmation: the config has no `confirmation` block (the readings and rows to confirm)")
runs = ablation_rows(i.analyses, i.runs, p.final_evals, p.policy_values)
write_confirmation(runs, run_costs(i.run_jsons), p.rule, list(p.datasets), [tuple(x) for x in p.expected],
                   load_finals(i.screen_runs, p.final_evals),
                   Path(out.csv).with_suffix(""), p.title, p.about, p.descriptions, p.final_evals)
