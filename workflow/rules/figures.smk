# The paper's figures. Each figure rule asks for the training cells of its sweep (config `figures`), so
# `snakemake fig4` trains what Fig. 4 needs and nothing else; rendering reads only their Parquet.


for _fig in ("fig1", "fig4", "fig5", "fig6"):

    rule:
        name:
            _fig
        input:
            evals=figure_evals(_fig),
        output:
            **figure_outputs(_fig),
        params:
            fig=_fig,
            points=lambda w, fig=_fig: figure_points(fig),
            spec=lambda w, fig=_fig: C.figure_spec(config, fig),
            about=lambda w, fig=_fig: C.describe(config, C.figure_cells(config, fig)),
            final_evals=config["eval"]["final_evals"],
            scale=lambda w, fig=_fig: C.scale_label(config, C.figure_cells(config, fig)),
        threads: 1
        resources:
            mem_mb=2000,
            runtime=10,
            gpu=0,
        script:
            "../scripts/figure.py"


rule curves:
    # Every method's success vs gradient steps (config figures.curves), and the plotted numbers as CSV.
    input:
        evals=figure_evals("curves"),
    output:
        png=report_item(f"{FIGS}/curves.png", "curves", "Learning curves", "success vs gradient steps"),
        pdf=f"{FIGS}/curves.pdf",
        csv=report_item(f"{FIGS}/curves.csv", "curves", "Learning curves", "the plotted numbers"),
    params:
        fig="curves",
        spec=lambda w: C.figure_spec(config, "curves"),
        about=lambda w: C.describe(config, C.figure_cells(config, "curves")),
        scale=lambda w: C.scale_label(config, C.figure_cells(config, "curves")),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/figure.py"


rule performance_profile:
    # Run-score distributions of Table 1's methods (Agarwal et al., 2021), and the plotted numbers as CSV.
    input:
        evals=rows_of(CELLS),
    output:
        png=report_item(f"{FIGS}/performance_profile.png", "performance_profile", "Figures", "performance profile"),
        pdf=f"{FIGS}/performance_profile.pdf",
        csv=report_item(f"{FIGS}/performance_profile.csv", "performance_profile", "Figures",
                        "performance profile (numbers)"),
    params:
        fig="performance_profile",
        about=C.describe(config, TABLE1_CELLS),
        final_evals=config["eval"]["final_evals"],
        scale=C.scale_label(config, TABLE1_CELLS),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/figure.py"


rule value_map:
    priority: READ_PARAMS_FIRST
    input:
        run=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/run.json",
        params=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/params.msgpack",
    output:
        f"{RESULTS}/value_maps/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/task{{task}}.parquet",
    params:
        points_per_cell=lambda w: C.figure_spec(config, "fig3").get("points_per_cell", 4),
    threads: 1
    resources:
        mem_mb=3000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/value_map.py"


rule fig3:
    input:
        maps=lambda w: [str(RECORDS.value_map(cell, C.figure_spec(config, "fig3")["task"]))
                        for cell in C.figure_runs(config, "fig3")],
    output:
        **figure_outputs("fig3"),
    params:
        fig="fig3",
        about=lambda w: C.describe(config, C.figure_cells(config, "fig3")),
        scale=lambda w: C.scale_label(config, C.figure_cells(config, "fig3")),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/figure.py"
