# Reports read only what runs wrote: their Parquet, or the records committed from it (`RECORDS`).


rule table1:
    input:
        evals=rows_of(CELLS),
    output:
        md=report_item(f"{FIGS}/table1.md", "table1", "Table 1", "Table 1", format="markdown"),
        csv=report_item(f"{FIGS}/table1.csv", "table1", "Table 1", "Table 1", format="tidy CSV"),
        tex=report_item(f"{FIGS}/table1.tex", "table1", "Table 1", "Table 1", format="LaTeX"),
        iqm=report_item(f"{FIGS}/table1_iqm.csv", "table1_iqm", "Table 1", "IQM per method", format="CSV"),
        claims_md=report_item(f"{FIGS}/table1_claims.md", "claims", "Table 1", "P(CGCIVL > baseline)",
                              format="markdown"),
        claims_csv=report_item(f"{FIGS}/table1_claims.csv", "claims", "Table 1", "P(CGCIVL > baseline)",
                               format="tidy CSV"),
    params:
        final_evals=config["eval"]["final_evals"],
        title=f"Table 1 ({NAME} scale)",
        scale=NAME,
        about=C.describe(config, TABLE1_CELLS),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/table1.py"


REPORTED_CELLS = C.all_cells(config)  # Table 1's and the figures' cells


rule provenance:
    # Every run the tables and figures read (Table 1's cells and the figures'), one row each, and what
    # those runs recorded of themselves: config, commits, package versions, machines, compute time.
    input:
        evals=rows_of(REPORTED_CELLS),
        runs=run_json_of(REPORTED_CELLS),
    output:
        runs=report_item(f"{FIGS}/runs.csv", "provenance", "Provenance", "every run", format="CSV"),
        provenance=report_item(f"{FIGS}/provenance.json", "provenance", "Provenance", "what runs recorded",
                               format="JSON"),
    params:
        final_evals=config["eval"]["final_evals"],
        about=C.describe(config, REPORTED_CELLS),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/provenance.py"


SWEEP_FIGURES = [fig for fig in ("fig1", "fig4", "fig5", "fig6") if fig in FIGURE_RULES]
SWEEP_EVALS = {fig: rows_of(C.figure_runs(config, fig)) for fig in SWEEP_FIGURES}  # each sweep's runs
SWEEP_POINTS = {fig: figure_points(fig) for fig in SWEEP_FIGURES}  # the variant each run stands for
PREVIOUS = config["report"].get("previous")  # an earlier Table 1 to set beside this one (before/after)
REPORTED_DATASETS = sorted({cell.dataset for cell in REPORTED_CELLS})
REPORTED_EXPERTS = sorted({C.expert_kind(d) for d in REPORTED_DATASETS} - {None})


rule reproduction:
    # The numbers REPRODUCTION.md and README cite, in one file rendered from the other rules' tables, the
    # figure sweeps' Parquet and the timings jobs recorded (logic in cgcivl.report.reproduction).
    input:
        table1=f"{FIGS}/table1.csv",
        iqm=f"{FIGS}/table1_iqm.csv",
        curves=[f"{FIGS}/curves.csv"] if "curves" in FIGURE_RULES else [],
        section3=[f"{FIGS}/section3.csv"] if C.report_cells(config) else [],
        sweeps=sorted({path for paths in SWEEP_EVALS.values() for path in paths}),
        previous=[PREVIOUS["table1"]] if PREVIOUS else [],
        runs=f"{FIGS}/runs.csv",  # the runs' timings (wall time per phase)
        sidecars=[str(RECORDS.sidecar(dataset)) for dataset in REPORTED_DATASETS],
        experts=[str(RECORDS.expert(kind)) for kind in REPORTED_EXPERTS],
    output:
        report_item(f"{FIGS}/reproduction_tables.md", "reproduction", "Reproduction", "the cited tables",
                    format="markdown"),
    params:
        title=f"Reproduction tables ({NAME} scale)",
        about=C.describe(config, REPORTED_CELLS),
        sweeps=SWEEP_EVALS,
        sweep_points=SWEEP_POINTS,
        final_evals=config["eval"]["final_evals"],
        previous=PREVIOUS,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/reproduction.py"
