# rule reproduction: the tables REPRODUCTION.md cites, in one file (logic in cgcivl.report.reproduction).
from cgcivl.report.reproduction import write_reproduction_tables

i, p = snakemake.input, snakemake.params  # noqa: F821
write_reproduction_tables(
    snakemake.output[0], title=p.title, about=p.about, table1_csv=i.table1, iqm_csv=i.iqm,  # noqa: F821
    curves_csv=i.curves[0] if i.curves else None, section3_csv=i.section3[0] if i.section3 else None,
    sweeps=p.sweeps, sweep_points=p.sweep_points, final_evals=p.final_evals, previous=p.previous, runs_csv=i.runs,
    sidecars=list(i.sidecars), experts=list(i.experts))
