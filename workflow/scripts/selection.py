# rule selection: the candidates' value accuracy and the chosen one (cgcivl.analysis.selection).
import pandas as pd

from cgcivl import io
from cgcivl.analysis.selection import render_markdown, run_scores, selection_table, variant_description

sm = snakemake  # noqa: F821
rows = []
for analysis, train in zip(sm.input.analyses, sm.input.trains):
    summary = pd.read_csv(analysis)
    method, dataset, variant, seed = summary.run.iloc[0].split("/")
    last = pd.read_parquet(train).iloc[-1]
    diagnostics = {k: float(v) for k, v in last.items() if k.startswith(("gap_", "vv_below", "vd_below", "in_band"))}
    rows.append({"method": method, "dataset": dataset, "variant": variant, "seed": int(seed),
                 **run_scores(summary), **diagnostics})
runs, verdict, chosen = selection_table(rows, sm.params.criterion)
descriptions = {v: variant_description(v, sm.params.named_variants) for v in verdict.variant}
with io.atomic_path(sm.output.csv) as tmp:
    runs.merge(verdict[["variant", "chosen"]], on="variant").to_csv(tmp, index=False, float_format="%.4f")
with io.atomic_path(sm.output.md) as tmp:
    tmp.write_text(render_markdown(runs, verdict, chosen, sm.params.criterion, sm.params.floor_margin, descriptions,
                                   sm.params.title))
