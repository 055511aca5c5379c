# Low-level SAC experts for the ant and humanoid mazes (logic in cgcivl.data.sac). `expert` trains one in
# OGBench's directional env and keeps its checkpoint and training curve; `expert_gate` checks that it walks
# in the commanded direction, and only a passed gate lets a maze be collected with it.

rule expert:
    output:
        params=f"{RESULTS}/experts/{{kind}}/params.msgpack",
        curve=f"{RESULTS}/experts/{{kind}}/curve.parquet",
        record=f"{RESULTS}/experts/{{kind}}/expert.json",
    params:
        hp=lambda w: C.expert_train_hp(config, w.kind),
    threads: 1
    resources:
        mem_mb=8000,
        runtime=expert_runtime_min,
        gpu=0,
    script:
        "../scripts/expert.py"


rule expert_gate:
    input:
        rules.expert.output,
    output:
        f"{RESULTS}/experts/{{kind}}/gate.json",
    params:
        gate=lambda w: C.expert_hp(config, w.kind)["gate"],
        seed=lambda w: C.expert_hp(config, w.kind)["seed"] + 10_000,  # held out from training's seeds
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
        gpu=0,
    script:
        "../scripts/expert_gate.py"

