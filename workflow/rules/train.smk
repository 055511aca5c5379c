# One training job per cell: method x dataset x variant x seed. The cell's resolved hyperparameters are
# the rule's params, so changing one hyperparameter re-runs exactly the cells it reaches.


def cell_of(w):
    return C.Cell(w.method, w.dataset, w.variant, int(w.seed))


rule train:
    input:
        dataset=f"{RESULTS}/datasets/{{dataset}}.npz",
    output:
        eval=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/eval.parquet",
        train=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/train.parquet",
        run=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/run.json",
        params=f"{RESULTS}/runs/{{method}}/{{dataset}}/{{variant}}/seed{{seed}}/params.msgpack",
    params:
        hp=lambda w: C.resolve(config, cell_of(w)),
        progress=config["run"]["progress"],
    threads: config["run"]["train_threads"]
    resources:
        mem_mb=6000,
        # Minutes: 12 h per million steps (a generous GPU budget; the paper's 1M-step runs take a few hours on
        # one GPU), at least 1 h. On 2 CPU cores no limit applies.
        runtime=lambda w: max(60, int(12 * 60 * C.resolve(config, cell_of(w))["train_steps"] / 1e6)),
        gpu=0,
    script:
        "../scripts/train.py"
