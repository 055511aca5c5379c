# rules fig1, fig3, fig4, fig5, fig6, curves, performance_profile: render one figure from Parquet (logic in cgcivl.report.figures).
from pathlib import Path

from cgcivl.report import figures

fig, p = snakemake.params.fig, snakemake.params  # noqa: F821
out_prefix = Path(snakemake.output[0]).with_suffix("")  # noqa: F821
if fig == "fig3":
    figures.fig3(snakemake.input.maps, out_prefix, p.scale)  # noqa: F821
elif fig == "fig1":
    figures.fig1(snakemake.input.evals, p.spec, p.final_evals, out_prefix, p.scale, p.points)  # noqa: F821
elif fig == "performance_profile":
    figures.performance_profile(snakemake.input.evals, p.final_evals, out_prefix, p.scale)  # noqa: F821
elif fig == "curves":
    figures.curves(snakemake.input.evals, p.spec, out_prefix, p.scale)  # noqa: F821
else:  # fig4, fig5, fig6: each run under the sweep point it stands for
    getattr(figures, fig)(snakemake.input.evals, p.spec, out_prefix, p.scale, p.points)  # noqa: F821
