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


rule run_rows:
    # One finished run's tidy rows (its curve, final success, timings, commit, config hash): small enough to
    # commit as each run of a long config finishes (config report.run_rows), before the whole table exists.
    input:
        eval=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/eval.parquet",
        run=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/run.json",
    output:
        f"{FIGS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}.csv",
    params:
        final_evals=config["eval"]["final_evals"],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
        gpu=0,
    run:
        from cgcivl.report.provenance import write_run_rows

        write_run_rows(input.eval, params.final_evals, output[0])

