"""Measurements that need a process of their own, run by benchmarks/bench.py as subprocesses.

    python benchmarks/probe.py train --tree DIR --method cgcivl --hp '{...}' --steps 100
One agent's training throughput and op count, measured with the `cgcivl` package of checkout DIR: bench.py
runs it once against this tree and once against an earlier commit's (`--only compare`), with the same
hyperparameters (`--hp JSON`, resolved by this tree), so both versions are timed by the same code on the
same data. It uses only the API every version has: make_agent, batch_spec, train_chunk,
sampling.from_ogbench. Prints one JSON line: steps_per_s (per seed, best of `--reps` timed chunks),
entry_ops (instructions of one compiled update, sampling included), flops (XLA's count for one update).
`--seeds N` trains N seeds in one vmapped chunk; `--barrier DIR --parties K` makes K probes started together
wait for each other after compiling, so that they time the same window (`--only arrangement`); `--cores`
pins it.

    python benchmarks/probe.py memory --kind load|train --rows N --ob-dim D --act-dim A
Peak resident memory (MiB) of a fresh process that holds a synthetic dataset of that shape (observations and
next observations separately, as OGBench's non-compact loader does), and with `--kind train` also compiles
and runs a paper-size CGCIVL training chunk on it.
"""
from __future__ import annotations

import argparse
import functools
import json
import os
import sys
import time


def synthetic_data(num_traj: int = 1000, length: int = 1000, ob_dim: int = 2, act_dim: int = 2):
    """Pointmaze's shapes: 1000 trajectories of 1000 steps, obs dim 2, action dim 2 (random values), each
    next observation its successor's. (Not the observations themselves: with `next_observations` the same
    array, XLA finds a network's forward on (s', g) equal to the one on (s, g) and computes it once, so a
    version that evaluates the two sets separately would be timed with less work than real data needs.)"""
    import numpy as np

    from cgcivl import sampling

    rng = np.random.default_rng(0)
    walk = rng.normal(size=(num_traj, length + 1, ob_dim)).astype(np.float32)
    terminals = np.zeros(num_traj * length, np.float32)
    terminals[length - 1::length] = 1.0
    return sampling.from_ogbench({"observations": walk[:, :-1].reshape(-1, ob_dim),
                                  "next_observations": walk[:, 1:].reshape(-1, ob_dim),
                                  "actions": rng.uniform(-1, 1, (num_traj * length, act_dim)).astype(np.float32),
                                  "terminals": terminals})


def entry_ops(compiled_text: str) -> int:
    """Instructions of the entry computation of a compiled HLO module (its fusions count once each)."""
    entry = compiled_text[compiled_text.index("ENTRY"):]
    entry = entry[:entry.index("\n}\n")]
    return sum(1 for line in entry.splitlines()[1:] if " = " in line)


def barrier(directory: str | None, parties: int):
    """Wait until `parties` probes have reached this point (a file each in `directory`), so that probes
    started together time the same window, each after its own compilation."""
    if directory is None:
        return
    open(os.path.join(directory, f"ready-{os.getpid()}"), "w").close()
    while len([n for n in os.listdir(directory) if n.startswith("ready-")]) < parties:
        time.sleep(0.05)


def probe(method: str, hp: dict, steps: int, reps: int = 3, min_time: float = 2.0, seeds: int = 1,
          barrier_dir: str | None = None, parties: int = 1) -> dict:
    """Steps/s per seed of `seeds` seeds trained in one vmapped chunk (the best of `reps` timings of at
    least `min_time` s each, after compilation and the barrier), and the op count of one update."""
    import jax

    from cgcivl import sampling
    from cgcivl.agents import batch_spec, make_agent
    from cgcivl.train import train_chunk

    data = synthetic_data()
    agent = make_agent(method, hp, data.actions.shape[1])
    spec = batch_spec(agent)
    example = data.observations[:1]
    state = agent.init(jax.random.PRNGKey(0), example, example)
    one = jax.jit(lambda st, key: agent.update(st, sampling.sample_batch(key, data, spec))).lower(
        state, jax.random.PRNGKey(0)).compile()
    cost = one.cost_analysis()
    cost = cost[0] if isinstance(cost, (list, tuple)) else cost
    chunk = functools.partial(train_chunk, agent, spec, steps)
    key = jax.random.PRNGKey(1)
    if seeds > 1:
        keys = jax.random.split(key, seeds)
        state, key = jax.vmap(lambda k: agent.init(k, example, example))(keys), keys
        chunk = jax.vmap(chunk, in_axes=(0, 0, None))
    chunk = jax.jit(chunk)
    jax.block_until_ready(chunk(state, key, data)[2])  # compile
    barrier(barrier_dir, parties)
    best = 0.0
    for _ in range(reps):
        n, start = 0, time.perf_counter()
        while n == 0 or time.perf_counter() - start < min_time:
            jax.block_until_ready(chunk(state, key, data)[2])
            n += 1
        best = max(best, n * steps / (time.perf_counter() - start))
    return {"steps_per_s": best, "entry_ops": entry_ops(one.as_text()), "flops": float(cost.get("flops", 0.0)),
            "seeds": seeds}


def peak_memory(kind: str, rows: int, ob_dim: int, act_dim: int, size_hp: dict) -> float:
    """Peak RSS (MiB) of this process after holding a synthetic dataset of `rows` transitions (and, for
    `kind` 'train', a compiled and run 5-step CGCIVL chunk with hyperparameters `size_hp`)."""
    import resource

    import jax
    import numpy as np

    from cgcivl import sampling

    rng = np.random.default_rng(0)
    raw = {"observations": rng.standard_normal((rows, ob_dim), dtype=np.float32),
           "actions": rng.uniform(-1, 1, (rows, act_dim)).astype(np.float32), "terminals": np.zeros(rows, np.float32)}
    raw["terminals"][1000::1001] = 1.0
    raw["terminals"][-1] = 1.0
    raw["next_observations"] = np.roll(raw["observations"], -1, axis=0)  # a buffer of its own, as OGBench loads it
    data = sampling.from_ogbench(raw)
    del raw
    if kind == "train":
        from cgcivl.agents import batch_spec, make_agent
        from cgcivl.train import train_chunk

        agent = make_agent("cgcivl", size_hp, act_dim)
        state = agent.init(jax.random.PRNGKey(0), data.observations[:1], data.observations[:1])
        chunk = jax.jit(functools.partial(train_chunk, agent, batch_spec(agent), 5))
        jax.block_until_ready(chunk(state, jax.random.PRNGKey(0), data))
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=" ".join(__doc__.strip().split("\n\n")[0].split()))
    commands = parser.add_subparsers(dest="command", required=True)
    train = commands.add_parser("train", help="one agent's training throughput and op count")
    train.add_argument("--tree", required=True, help="the checkout whose cgcivl package is measured")
    train.add_argument("--method", required=True)
    train.add_argument("--hp", required=True, help="the resolved hyperparameters, JSON")
    train.add_argument("--steps", type=int, required=True, help="updates per timed chunk")
    train.add_argument("--reps", type=int, default=3)
    train.add_argument("--min-time", type=float, default=2.0, help="seconds per timing")
    train.add_argument("--seeds", type=int, default=1, help="seeds vmapped in one chunk")
    train.add_argument("--barrier", default=None, help="a directory shared by probes that time together")
    train.add_argument("--parties", type=int, default=1, help="how many probes share the barrier")
    train.add_argument("--cores", type=int, nargs="+", default=None,
                       help="pin the probe to these cores (before JAX starts; default: free to use every core)")
    memory = commands.add_parser("memory", help="peak resident memory of a dataset (and a training chunk)")
    memory.add_argument("--kind", choices=("load", "train"), required=True)
    memory.add_argument("--rows", type=int, required=True)
    memory.add_argument("--ob-dim", type=int, required=True)
    memory.add_argument("--act-dim", type=int, required=True)
    memory.add_argument("--hp", default="{}", help="the training chunk's CGCIVL hyperparameters, JSON")
    args = parser.parse_args(argv)
    if args.command == "memory":
        print(peak_memory(args.kind, args.rows, args.ob_dim, args.act_dim, json.loads(args.hp)), flush=True)
        return 0
    if args.cores is not None:
        os.sched_setaffinity(0, args.cores)
    tree = os.path.abspath(args.tree)
    sys.path.insert(0, tree)
    import cgcivl

    if not os.path.abspath(cgcivl.__file__).startswith(tree + os.sep):
        raise SystemExit(f"probe: cgcivl imported from {cgcivl.__file__}, not from --tree {tree}")
    print(json.dumps(probe(args.method, json.loads(args.hp), args.steps, args.reps, args.min_time, args.seeds,
                           args.barrier, args.parties)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
