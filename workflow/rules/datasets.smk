# Datasets in OGBench's format, collected by OGBench's protocol at this config's scale.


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
        # Collection holds every step in Python lists until it writes: budgeted at 2 KB per transition (an
        # estimate; puzzle-4x6's 5.5M transitions get ~13 GB).
        mem_mb=lambda w: 2000 + int(2e-3 * C.dataset_protocol(config, w.dataset)["num_train_episodes"] * 1.1
                                    * C.dataset_protocol(config, w.dataset)["max_episode_steps"]),
        runtime=120,
        gpu=0,
    script:
        "../scripts/dataset.py"
