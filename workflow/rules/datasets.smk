# Datasets in OGBench's format, collected by OGBench's protocol at this config's scale.


def dataset_expert(w):
    """The gated expert an ant or humanoid maze is collected with; nothing for the others."""
    kind = C.expert_kind(w.dataset)
    return [] if kind is None else [f"{RESULTS}/experts/{kind}/gate.json"]


rule dataset:
    input:
        expert=dataset_expert,
    output:
        train=f"{RESULTS}/datasets/{{dataset}}.npz",
        val=f"{RESULTS}/datasets/{{dataset}}-val.npz",
        sidecar=f"{RESULTS}/datasets/{{dataset}}.npz.json",
    params:
        protocol=lambda w: C.dataset_protocol(config, w.dataset, RESULTS),
        progress=config["run"]["progress"],
        official_dir=config["data"]["official_dir"],
    threads: config["run"]["dataset_threads"]
    resources:
        mem_mb=4000,
        runtime=120,
    script:
        "../scripts/dataset.py"
