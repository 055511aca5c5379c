"""Whether this CRL and the CRL behind OGBench's published numbers can differ at a config's scale.

OGBench's CRL as its benchmark's tables were made (ogbench ba4e99b, impls/agents/crl.py) had the critic
return Q = exp(f) and the DDPG+BC actor maximise log(max(Q, 1e-6)) = max(min_e f, log 1e-6): where the
ensemble's smaller logit is below log 1e-6 = -13.8, no Q-gradient reaches the actor and it only clones
the data. OGBench dropped the floor later (15594e3, "Improve the stability of CRL"); this CRL maximises
min_e f (cgcivl/agents/crl.py). The two are the same update wherever no logit is under the floor.

This trains a config's CRL cell with the update rule `train` runs (cgcivl.train.train_chunk) and reads,
every `every` steps, on fixed samples of the actor's own goals and of random dataset states as goals, the
share of rows under the floor and the logits' spread, at the actor's mean action:

    python -m cgcivl.analysis.crl_floor --configfile config/config.yaml \\
        --dataset pointmaze-medium-navigate-v0 --data results/default/datasets/pointmaze-medium-navigate-v0.npz \\
        --out paper_figs/default/crl_floor.csv

Next to the CSV, `<out>.json` records the config, seeds, the dataset's sha256, versions and commit.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys

import numpy as np
import pandas as pd

from cgcivl.io import cli_description

OGBENCH_FLOOR = float(np.log(1e-6))  # ogbench ba4e99b: log(max(exp f, 1e-6))


def floor_readings(min_logits) -> dict:
    """The share of rows whose smaller logit is under the floor, and the logits' spread."""
    f = np.asarray(min_logits, dtype=np.float64)
    return {"below_floor": float((f < OGBENCH_FLOOR).mean()), "logit_mean": float(f.mean()),
            "logit_p01": float(np.quantile(f, 0.01)), "logit_min": float(f.min())}


def trace(cfg: dict, dataset: str, data_path, seed: int = 0, every: int = 5000, rows: int = 4096) -> pd.DataFrame:
    """Train the CRL cell of `dataset` and seed `seed` in `cfg` for its train_steps; one row per reading
    and goal set (`actor_goals`: the actor's own goal sampling; `random_goals`: dataset states)."""
    import jax

    from cgcivl import config as C
    from cgcivl import sampling
    from cgcivl.agents import batch_spec
    from cgcivl.analysis import in_process_trainer

    cell = C.Cell("crl", dataset, "default", seed)
    hp = C.resolve(cfg, cell)
    if hp["actor_loss"] != "ddpgbc":
        raise ValueError(f"crl_floor: actor_loss {hp['actor_loss']!r}: the floor is DDPG+BC's; allowed 'ddpgbc'")
    if every < 1 or hp["train_steps"] % every:
        raise ValueError(f"crl_floor: every {every}: allowed a positive divisor of train_steps {hp['train_steps']}")
    data = sampling.load(data_path)
    agent, state, chunk = in_process_trainer("crl", hp, data, every, seed)
    probe = sampling.sample_batch(jax.random.PRNGKey(10_000 + seed), data,
                                  dataclasses.replace(batch_spec(agent), batch_size=rows))
    random_goals = data.observations[jax.random.randint(jax.random.PRNGKey(20_000 + seed), (rows,), 0,
                                                        data.observations.shape[0])]

    @jax.jit
    def min_logits(params, goals):
        actions = agent.act(params, probe["observations"], goals, jax.random.PRNGKey(0), 0.0)  # evaluation's action
        return agent.critic(params["critic"], probe["observations"], goals, actions)[0].min(0)

    key, out = jax.random.PRNGKey(seed + 1), []
    for step in range(every, hp["train_steps"] + 1, every):
        state, key, _ = chunk(state, key, data)
        for name, goals in (("actor_goals", probe["actor_goals"]), ("random_goals", random_goals)):
            out.append({"dataset": dataset, "seed": seed, "step": step, "goals": name,
                        **floor_readings(min_logits(state.params, goals))})
    return pd.DataFrame(out)


def main(argv=None) -> int:
    from cgcivl import config as C
    from cgcivl import io

    parser = argparse.ArgumentParser(description=cli_description(__doc__))
    parser.add_argument("--configfile", required=True)
    parser.add_argument("--dataset", required=True)
    parser.add_argument("--data", required=True, help="the dataset's .npz (rule dataset)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--every", type=int, default=5000)
    parser.add_argument("--out", required=True, help="a CSV file")
    args = parser.parse_args(argv)
    cfg = C.load(args.configfile)
    frame = pd.concat([trace(cfg, args.dataset, args.data, seed, args.every) for seed in args.seeds], ignore_index=True)
    with io.atomic_path(args.out) as tmp:
        frame.to_csv(tmp, index=False)
    io.save_json(f"{args.out}.json", {"config": cfg["name"], "dataset": args.dataset, "seeds": args.seeds,
                                      "every": args.every, "data_sha256": io.sha256(args.data),
                                      "created": io.utc_now(), **io.provenance()})
    last = frame[frame.step == frame.step.max()]
    print(f"crl_floor: {args.out}; at step {frame.step.max()}: share under log 1e-6 "
          f"{last.below_floor.max():.4f} at most, smallest logit {last.logit_min.min():.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
