# Reports read only the Parquet that runs wrote.


rule table1:
    input:
        evals=[f"{RESULTS}/{cell.run_dir}/eval.parquet" for cell in CELLS],
    output:
        md=f"{FIGS}/table1.md",
        csv=f"{FIGS}/table1.csv",
        tex=f"{FIGS}/table1.tex",
        iqm=f"{FIGS}/table1_iqm.csv",
    params:
        final_evals=config["eval"]["final_evals"],
        title=f"Table 1 ({NAME} scale)",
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
        evals=[f"{RESULTS}/{cell.run_dir}/eval.parquet" for cell in REPORTED_CELLS],
        runs=[f"{RESULTS}/{cell.run_dir}/run.json" for cell in REPORTED_CELLS],
    output:
        runs=f"{FIGS}/runs.csv",
        provenance=f"{FIGS}/provenance.json",
    params:
        final_evals=config["eval"]["final_evals"],
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/provenance.py"
