"""Benchmarks (a command, not tests): IQE head speed and each agent's training throughput.

    python -m cgcivl.bench                  # a table
    python -m cgcivl.bench --json           # one JSON record per measurement
    python -m cgcivl.bench --only iqe       # one group: matmul, iqe, agents, cgcivl (where its step goes), eval, generation

Every number is measured in this run on this machine. Agent throughput is gradient steps per second of
the compiled training chunk (sampling on device included), after compilation, on a synthetic dataset with
pointmaze's shapes (obs dim 2, action dim 2, 1000 trajectories of 1000 steps).
"""
from __future__ import annotations

import argparse
import functools
import json
import sys
import time

import jax
import jax.numpy as jnp
import numpy as np

from cgcivl import config as C
from cgcivl import io, nets, sampling

SIZES = {
    # name: overrides on OGBench's defaults (paper = OGBench's published sizes, batch 1024)
    "smoke": {"batch_size": 256, "value_hidden_dims": [64, 64], "actor_hidden_dims": [64, 64], "latent_dim": 64},
    "paper": {},
}


def timeit(fn, *args, min_time: float = 1.0, min_reps: int = 3) -> float:
    """Seconds per call of a compiled `fn` (first call excluded)."""
    jax.block_until_ready(fn(*args))
    reps, start = 0, time.perf_counter()
    while reps < min_reps or time.perf_counter() - start < min_time:
        jax.block_until_ready(fn(*args))
        reps += 1
    return (time.perf_counter() - start) / reps


def bench_matmul(n: int = 2048) -> list[dict]:
    a = jax.random.normal(jax.random.PRNGKey(0), (n, n))
    b = jax.random.normal(jax.random.PRNGKey(1), (n, n))
    sec = timeit(jax.jit(jnp.matmul), a, b)
    return [{"name": "matmul_peak", "method": "-", "size": f"{n}x{n} f32", "value": 2 * n**3 / sec / 1e9,
             "unit": "GFLOP/s"}]


def bench_iqe(batch: int = 1024, latent: int = 512, per_component: int = 8) -> list[dict]:
    x = jax.random.normal(jax.random.PRNGKey(0), (batch, latent))
    y = jax.random.normal(jax.random.PRNGKey(1), (batch, latent))
    size = f"batch {batch}, latent {latent}, {per_component} per component"
    records, times = [], {}
    for name, fn in [("sorted", nets.iqe_components_sorted), ("sort_free", nets.iqe_components)]:
        loss = lambda a, b, fn=fn: fn(a, b, per_component).sum()  # noqa: E731
        times[name] = timeit(jax.jit(jax.value_and_grad(loss, argnums=(0, 1))), x, y)
        records.append({"name": f"iqe_fwd_bwd_{name}", "method": "-", "size": size, "value": times[name] * 1e3,
                        "unit": "ms"})
    records.append({"name": "iqe_speedup", "method": "-", "size": size,
                    "value": times["sorted"] / times["sort_free"], "unit": "x"})
    return records


def synthetic_data(num_traj: int = 1000, length: int = 1000, ob_dim: int = 2, act_dim: int = 2):
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(num_traj * length, ob_dim)).astype(np.float32)
    terminals = np.zeros(num_traj * length, np.float32)
    terminals[length - 1::length] = 1.0
    return sampling.from_ogbench({"observations": obs, "next_observations": obs,
                                  "actions": rng.uniform(-1, 1, (len(obs), act_dim)).astype(np.float32),
                                  "terminals": terminals})


def agent_hp(method: str, size: str) -> dict:
    hp = dict(C.agent_defaults()[method])
    hp.update({k: v for k, v in SIZES[size].items() if k in hp})
    C.apply_goal_alphas(hp)
    return hp


def bench_agent(method: str, size: str, data, steps: int) -> dict:
    from cgcivl.agents import batch_spec, make_agent
    from cgcivl.train import train_chunk

    hp = agent_hp(method, size)
    agent = make_agent(method, hp, data.actions.shape[1])
    state = agent.init(jax.random.PRNGKey(0), data.observations[:1], data.observations[:1])
    chunk = jax.jit(functools.partial(train_chunk, agent, batch_spec(agent), steps))
    key = jax.random.PRNGKey(1)
    sec = timeit(lambda s: chunk(s, key, data)[2], state, min_time=2.0, min_reps=2)
    dims = f"batch {hp['batch_size']}, value {hp.get('value_hidden_dims', '-')}, actor {hp['actor_hidden_dims']}"
    return {"name": "train_steps_per_s", "method": method, "size": f"{size} ({dims})", "value": steps / sec,
            "unit": "steps/s"}


def bench_cgcivl_breakdown(size: str = "paper") -> list[dict]:
    """Where a CGCIVL update spends its time: each loss's forward+backward alone, against the whole step."""
    from cgcivl.agents import batch_spec, make_agent

    data = synthetic_data()
    hp = agent_hp("cgcivl", size)
    agent = make_agent("cgcivl", hp, data.actions.shape[1])
    state = agent.init(jax.random.PRNGKey(0), data.observations[:1], data.observations[:1])
    batch = jax.jit(sampling.sample_batch, static_argnums=2)(jax.random.PRNGKey(1), data, batch_spec(agent))
    sg = jax.lax.stop_gradient
    # Everything is an argument (not a closed-over constant), so XLA cannot fold any part away.
    parts = {
        "sample_batch": lambda st, b, k: sampling.sample_batch(k, data, batch_spec(agent)),
        "theta_v (Eq. 11+13)": lambda st, b, k: jax.grad(lambda v: agent.value_loss(
            v, st.target_params["value"], sg(st.params["dist"]), b)[0])(st.params["value"]),
        "theta_d (Eq. 12)": lambda st, b, k: jax.grad(lambda d: agent.dist_loss(
            d, sg(st.params["value"]), b)[0])(st.params["dist"]),
        "policy (Eq. 14+15)": lambda st, b, k: jax.grad(lambda p: agent.actor_loss(
            {**sg(st.params), **p}, sg(st.params), b)[0])({n: st.params[n] for n in ("high_actor", "low_actor")}),
        "whole update": lambda st, b, k: agent.update(st, b),
    }
    key = jax.random.PRNGKey(2)
    return [{"name": "cgcivl_part_ms", "method": name, "size": f"{size} (batch {hp['batch_size']})",
             "value": timeit(jax.jit(fn), state, batch, key) * 1e3, "unit": "ms"} for name, fn in parts.items()]


def bench_generation(workers: int = 2) -> list[dict]:
    """Dataset collection steps/s per family: one env at a time in one process, and over `workers`
    processes (independently seeded chunks of one episode here). Ant and humanoid mazes act through an
    expert with the real actor size (untrained weights: the same cost per step)."""
    import tempfile

    from cgcivl.data import generate as G

    cases = {"point": ("pointmaze-medium-navigate-v0", 4, 1001), "ant": ("antmaze-medium-navigate-v0", 4, 500),
             "humanoid": ("humanoidmaze-medium-navigate-v0", 4, 500), "cube": ("cube-double-play-v0", 4, 250),
             "scene": ("scene-play-v0", 4, 250), "puzzle": ("puzzle-3x3-play-v0", 4, 250)}
    old, G.CHUNK_EPISODES = G.CHUNK_EPISODES, 1
    records = []
    try:
        with tempfile.TemporaryDirectory() as experts:
            for family, (dataset, episodes, cap) in cases.items():
                proto = {**C.dataset_protocols()[dataset], "dataset": dataset, "max_episode_steps": cap, "seed": 0}
                kind = C.expert_kind(dataset)
                if kind is not None:
                    proto["expert_dir"] = untrained_expert(kind, f"{experts}/{kind}")
                for w in (1, workers):
                    start = time.perf_counter()
                    eps = G.collect(proto, episodes, workers=w)
                    steps = sum(len(e["observations"]) for e in eps)
                    records.append({"name": f"generation_steps_per_s_{w}proc", "method": family,
                                    "size": f"{dataset}, {episodes} episodes of {cap}",
                                    "value": steps / (time.perf_counter() - start), "unit": "steps/s"})
    finally:
        G.CHUNK_EPISODES = old
    return records


def untrained_expert(kind: str, out_dir: str) -> str:
    """An expert checkpoint with OGBench's network sizes and no learning (seed steps only)."""
    from cgcivl.data import sac

    hp = C.expert_hp({}, kind)
    n = hp["env_steps_per_chunk"]
    hp.update(train_steps=n, seed_steps=n, log_interval=n)
    sac.train(kind, hp, 0, out_dir, log=lambda _: None)
    return out_dir


def bench_agents(sizes) -> list[dict]:
    from cgcivl.agents import AGENTS

    data = synthetic_data()
    steps = {"smoke": 200, "paper": 10}
    return [bench_agent(m, size, data, steps[size]) for size in sizes for m in AGENTS]


def bench_eval(episodes: int = 50, size: str = "paper") -> list[dict]:
    """Evaluation episodes/s on pointmaze-medium-navigate task 1 with GCIVL's actor (untrained weights, the
    given size): all episodes side by side vs one at a time, and whether both give the same outcomes."""
    from cgcivl.agents import make_agent
    from cgcivl.evaluate import Evaluator

    hp = agent_hp("gcivl", size)
    agent = make_agent("gcivl", hp, 2)
    example = np.zeros((1, 2), np.float32)
    params = agent.init(jax.random.PRNGKey(0), example, example).params
    act = jax.jit(lambda obs, goals: agent.act(params, obs, goals, jax.random.PRNGKey(0), 0.0))
    evaluator = Evaluator("pointmaze-medium-navigate-v0", episodes, [1])
    records, outcomes = [], {}
    for side_by_side in (True, False):
        evaluator.run_task(act, 1, 0, 0, side_by_side)  # compile for this batch shape
        start = time.perf_counter()
        rows = evaluator.run_task(act, 1, 0, 0, side_by_side)
        wall = time.perf_counter() - start
        outcomes[side_by_side] = [(r["success"], r["episode_length"]) for r in rows]
        mode = "side_by_side" if side_by_side else "one_at_a_time"
        records.append({"name": f"eval_episodes_per_s_{mode}", "method": "gcivl",
                        "size": f"{size}, {episodes} episodes of pointmaze-medium", "value": episodes / wall,
                        "unit": "episodes/s"})
    evaluator.close()
    records.append({"name": "eval_speedup", "method": "gcivl", "size": f"{size}, {episodes} episodes",
                    "value": records[0]["value"] / records[1]["value"], "unit": "x"})
    records.append({"name": "eval_same_outcomes", "method": "gcivl", "size": f"{size}, {episodes} episodes",
                    "value": float(outcomes[True] == outcomes[False]), "unit": "bool"})
    return records


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--json", action="store_true", help="one JSON record per measurement")
    parser.add_argument("--only", choices=["matmul", "iqe", "agents", "cgcivl", "eval", "generation"],
                        action="append")
    parser.add_argument("--sizes", nargs="+", default=list(SIZES), choices=list(SIZES))
    args = parser.parse_args(argv)
    groups = args.only or ["matmul", "iqe", "agents", "cgcivl", "eval", "generation"]
    machine = {"backend": jax.default_backend(), "devices": [str(d) for d in jax.devices()],
               **io.provenance()["machine"], "versions": io.package_versions()}
    if not args.json:
        print(f"# {machine['backend']} {machine['devices']} {machine['platform']}, {machine['cpus']} CPUs")
    runners = {"matmul": bench_matmul, "iqe": bench_iqe, "agents": lambda: bench_agents(args.sizes),
               "cgcivl": lambda: [r for size in args.sizes for r in bench_cgcivl_breakdown(size)],
               "eval": lambda: [r for size in args.sizes for r in bench_eval(size=size)],
               "generation": bench_generation}
    for group in groups:
        for rec in runners[group]():
            if args.json:
                print(json.dumps({**rec, "backend": machine["backend"]}), flush=True)
            else:
                print(f"{rec['name']:<24} {rec['method']:<6} {rec['value']:>10.2f} {rec['unit']:<8} {rec['size']}",
                      flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
