# rule exact_problem_report: the exact problem's table rendered with its claims (cgcivl.analysis.exact).
from cgcivl.analysis.exact import write_report

write_report(snakemake.input[0], snakemake.output[0], snakemake.params.steps)  # noqa: F821
