# Datasets in OGBench's format, collected by OGBench's protocol at this config's scale.


rule dataset:
    output:
        train=f"{RESULTS}/datasets/{{dataset}}.npz",
        val=f"{RESULTS}/datasets/{{dataset}}-val.npz",
        sidecar=f"{RESULTS}/datasets/{{dataset}}.npz.json",
    params:
        protocol=lambda w: C.dataset_protocol(config, w.dataset),
        progress=config["run"]["progress"],
        official_dir=config["data"]["official_dir"],
    threads: config["run"]["dataset_threads"]
    resources:
        mem_mb=4000,
        runtime=120,
    script:
        "../scripts/dataset.py"
