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
