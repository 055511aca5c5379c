# Section 3's value analysis: the pairs of a dataset with their ground truth (once per dataset), a run's
# values on those pairs, and (rule selection) the table that chooses open settings by value accuracy.
ANALYSIS = config.get("analysis", {})
EXACT_VARIANTS = config.get("exact", {}).get("variants") or []  # none: every reading of cgcivl.analysis.exact


rule pair_truth:
    priority: READ_PARAMS_FIRST  # the value analyses wait for it
    input:
        dataset=f"{RESULTS}/datasets/{{dataset}}.npz",
    output:
        f"{RESULTS}/analysis/truth/{{dataset}}.parquet",
    params:
        sources=ANALYSIS.get("sources", 200),
        goals_per_source=ANALYSIS.get("goals_per_source", 32),
        seed=ANALYSIS.get("seed", 0),
        # the high level's subgoal, k steps ahead: HIQL's k on this dataset (the paper's, Section 4.3.2)
        subgoal_steps=lambda w: C.resolve(config, C.Cell("hiql", w.dataset, "default", 0))["subgoal_steps"],
    threads: 1
    resources:
        mem_mb=6000,
        runtime=30,
        gpu=0,
    script:
        "../scripts/pair_truth.py"


rule value_analysis:
    priority: READ_PARAMS_FIRST
    input:
        run=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/run.json",
        params=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/params.msgpack",
        truth=f"{RESULTS}/analysis/truth/{{dataset}}.parquet",
    output:
        f"{RESULTS}/analysis/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/section3.csv",
    params:
        floor_margin=ANALYSIS.get("floor_margin", 5.0),
        tie_steps=ANALYSIS.get("tie_steps", 1.0),
    threads: 1
    resources:
        mem_mb=4000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/value_analysis.py"


rule selection:
    # Every cell of the config, scored by value accuracy (cgcivl.analysis.selection; criterion in the
    # config's `selection` block, declared in REPRODUCTION.md before the grid ran).
    input:
        analyses=[str(RECORDS.analysis_path(cell)) for cell in CELLS],
        trains=[f"{RESULTS}/{cell.run_dir}/train.parquet" for cell in CELLS],
    output:
        md=f"{FIGS}/selection.md",
        csv=f"{FIGS}/selection.csv",
    params:
        criterion=config.get("selection", {}),
        floor_margin=ANALYSIS.get("floor_margin", 5.0),
        named_variants=config.get("named_variants", {}),
        title=f"Selection of CGCIVL's open choices ({NAME})",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/selection.py"


rule section3_report:
    # Section 3's value analysis of the Table 1 runs of analysis.report_seeds, as one table.
    input:
        summaries=analysis_of(C.report_cells(config)),
    output:
        csv=report_item(f"{FIGS}/section3.csv", "section3", "Value analysis", "Section 3", format="tidy CSV"),
        md=report_item(f"{FIGS}/section3.md", "section3", "Value analysis", "Section 3", format="markdown"),
    params:
        title=f"Section 3 value analysis ({NAME} scale)",
        about=C.describe(config, C.report_cells(config)),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/section3.py"


rule exact_problem:
    # CGCIVL's mechanism on the exact small problem (cgcivl.analysis.exact): every reading trained, its value
    # errors per pair class over the config's `exact` seeds. A shell command, not a script: a committed table
    # stands in a fresh clone (a script rule's output without Snakemake's records counts as code changed).
    output:
        f"{FIGS}/exact_problem.csv",
    params:
        steps=config.get("exact", {}).get("steps", 6000),
        seeds=" ".join(str(s) for s in config.get("exact", {}).get("seeds", [0, 1, 2])),
        variants=" ".join(f"--variants {v}" if i == 0 else v for i, v in enumerate(EXACT_VARIANTS)),
        python=sys.executable,
    threads: 1
    resources:
        mem_mb=3000,
        runtime=120,
        gpu=0,
    shell:
        "{params.python:q} -m cgcivl.analysis.exact --out {output:q} --steps {params.steps} --seeds {params.seeds}"
        " {params.variants}"


rule exact_problem_report:
    # The exact problem's table rendered: expectile TD's exact fixed point beside the trained readings, and the
    # claims of Section 4 checked on them.
    input:
        rules.exact_problem.output,
    output:
        f"{FIGS}/exact_problem.md",
    params:
        steps=config.get("exact", {}).get("steps", 6000),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/exact_problem_report.py"


rule ablation:
    # Every cell of the config: Section 3 of the policy's value (errors, advantage signs) with each run's
    # success beside, mean over seeds per variant (cgcivl.report.ablation).
    input:
        analyses=analysis_of(CELLS),
        runs=rows_of(CELLS),
    output:
        csv=f"{FIGS}/ablation.csv",
        md=f"{FIGS}/ablation.md",
    params:
        final_evals=config["eval"]["final_evals"],
        title=f"Ablation: what each part contributes ({NAME})",
        about=lambda wildcards: C.describe(config, CELLS),
        descriptions=lambda wildcards: {v: C.describe_variant(v, config) for v in config["variants"]},
        policy_values=policy_values_of(CELLS),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/ablation.py"


rule mechanism:
    # CGCIVL's mechanism measured: the exact problem and the ablation of the config (config/mechanism.yaml).
    input:
        rules.exact_problem_report.output,
        rules.ablation.output,


rule screen:
    # A declared screen read by its rule (config `screen`; cgcivl.report.screen): every cell's success,
    # Section 3 signs and errors, seeds, steps and cost, its effect against its baseline, and the outcome.
    input:
        analyses=analysis_of(CELLS),
        runs=rows_of(CELLS),
        run_jsons=run_json_of(CELLS),
    output:
        csv=f"{FIGS}/screen.csv",
        md=f"{FIGS}/screen.md",
    params:
        rule=config.get("screen"),
        final_evals=config["eval"]["final_evals"],
        expected=lambda wildcards: planned_runs(config),
        title=f"Scale or reading: the screen ({NAME})",
        about=lambda wildcards: C.describe(config, CELLS),
        descriptions=lambda wildcards: {f"{c.method}/{c.variant}": C.describe_variant(c.variant, config) for c in CELLS},
        policy_values=policy_values_of(CELLS),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/screen.py"


rule confirmation:
    # A declared confirmation (config `confirmation`, an overlay on the screen's config; cgcivl.report.screen):
    # each reading that was large on the screen beside the same baseline on held-out rows, and whether it
    # reproduces by the declared rule.
    input:
        analyses=analysis_of(CELLS),
        runs=rows_of(CELLS),
        run_jsons=run_json_of(CELLS),
        screen_runs=screen_record_paths(config),
    output:
        csv=f"{FIGS}/confirmation.csv",
        md=f"{FIGS}/confirmation.md",
    params:
        rule={**(config.get("screen") or {}), **(config.get("confirmation") or {})},
        datasets=config["datasets"],
        expected=lambda wildcards: planned_runs(config),
        final_evals=config["eval"]["final_evals"],
        title=f"Scale or reading: the confirmation ({NAME})",
        about=lambda wildcards: C.describe(config, CELLS),
        descriptions=lambda wildcards: {c.variant: C.describe_variant(c.variant, config) for c in CELLS},
        policy_values=policy_values_of(CELLS),
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
        gpu=0,
    script:
        "../scripts/confirmation.py"
