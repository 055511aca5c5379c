# One training job per cell: method x dataset x variant x seed. The cell's resolved hyperparameters are
# the rule's params (`C.as_recorded`: a key added later counts from when it leaves its recorded value), so
# changing one hyperparameter re-runs exactly the cells it reaches. With
# `run.vmap_seeds: true`, one job trains all of a cell's seeds in one process (vmapped), writing each
# seed's files where a job of its own would.


if VMAP_SEEDS:

    rule train:
        input:
            dataset=f"{RESULTS}/datasets/{{dataset}}.npz",
        output:
            **run_outputs(SEEDS),
        params:
            hp=lambda w: C.as_recorded(C.resolve(config, C.Cell(w.method, w.dataset, w.variant, SEEDS[0]))),
            seeds=SEEDS,
            progress=config["run"]["progress"],
        threads: config["run"]["train_threads"]
        resources:
            mem_mb=6000 + 1000 * len(SEEDS),
            runtime=train_runtime,
            gpu=0,
        script:
            "../scripts/train.py"

else:

    rule train:
        input:
            dataset=f"{RESULTS}/datasets/{{dataset}}.npz",
        output:
            eval=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/eval.parquet",
            train=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/train.parquet",
            run=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/run.json",
            params=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/params.msgpack",
        params:
            hp=lambda w: C.as_recorded(C.resolve(config, cell_of(w))),
            seeds=lambda w: [int(w.seed)],
            progress=config["run"]["progress"],
        threads: config["run"]["train_threads"]
        resources:
            mem_mb=6000,
            runtime=train_runtime,
            gpu=0,
        script:
            "../scripts/train.py"
