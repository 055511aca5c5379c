# Low-level SAC experts for the ant and humanoid mazes (logic in cgcivl.data.sac). `expert` trains one in
# OGBench's directional env and keeps its checkpoint and training curve; `expert_gate` checks that it walks
# in the commanded direction, and only a passed gate lets a maze be collected with it.

rule expert:
    output:
        params=f"{RESULTS}/experts/{{kind}}/params.msgpack",
        curve=f"{RESULTS}/experts/{{kind}}/curve.parquet",
        record=f"{RESULTS}/experts/{{kind}}/expert.json",
    params:
        hp=lambda w: expert_train_hp(w.kind),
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


rule expert_record:
    # An expert's record with its gate and training curve, one JSON where the config commits run rows: what
    # rule reproduction and the datasets' readers have of it once results/ is gone (`expert_record_input`).
    localrule: True  # a copy: on the host, not a cluster job
    priority: RECORD_PRIORITY
    input:
        expert_record_input,
    output:
        update(committed_expert("{kind}")),
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
        gpu=0,
    params:
        expert_dir=expert_source,
        python=sys.executable,
    shell:
        "{params.python:q} -m cgcivl.report.provenance keep-expert {output:q} --expert-dir={params.expert_dir:q}"
