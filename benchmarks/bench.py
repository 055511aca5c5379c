"""Benchmarks (a command, not tests); results and how to read them in BENCHMARKS.md.

    python benchmarks/bench.py                  # a table
    python benchmarks/bench.py --json           # one JSON record per measurement
    python benchmarks/bench.py --only agents    # one group: matmul, iqe, agents (steps/s, GFLOP/s, fraction of
                                            # the matmul peak), host (host fraction, NumPy-loop baseline,
                                            # vmapped seeds), cgcivl (where its step goes), eval, generation,
                                            # expert (a locomotion expert's SAC update)
    python benchmarks/bench.py --sizes paper    # sizes: smoke, default (config.yaml's), paper
    python benchmarks/bench.py --only compare --sizes default --baseline COMMIT   # every agent's steps/s and
                                            # op count, this tree against the commit's, side by side
    python benchmarks/bench.py --only arrangement --sizes default   # seed-steps/s of the machine: jobs side by
                                            # side x seeds vmapped per job x pinned to a core each or not
    python benchmarks/bench.py --only cells --configfile F   # each cell of a config: steps/s as its jobs run
                                            # (two side by side, a core each) and its training hours
    python benchmarks/bench.py --only profile --sizes default --baseline COMMIT   # the 2-core default
                                            # profile's seed-steps/s, the commit's code as the default run
                                            # trained it against this tree's as it trains now

Every number is measured in this run on this machine. Agent throughput is gradient steps per second of
the compiled training chunk (sampling on device included), after compilation, on a synthetic dataset with
pointmaze's shapes (obs dim 2, action dim 2, 1000 trajectories of 1000 steps). FLOPs are XLA's cost
analysis of one update.
"""
from __future__ import annotations

import argparse
import contextlib
import functools
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from probe import synthetic_data  # benchmarks/probe.py, beside this file

from cgcivl import config as C
from cgcivl import io, nets, sampling

SIZE_KEYS = ("batch_size", "value_hidden_dims", "actor_hidden_dims", "latent_dim")
# A size: the config whose `overrides.all` sets it on OGBench's defaults (paper: none, OGBench's published
# sizes and batch 1024; CGCIVL's from the paper).
SIZE_CONFIGS = {"smoke": "smoke.yaml", "default": "config.yaml", "paper": None}
REPO_ROOT = Path(__file__).resolve().parent.parent


@functools.cache
def size_overrides(size: str) -> dict:
    """The network and batch sizes a scale's config file sets for every method."""
    if SIZE_CONFIGS[size] is None:
        return {}
    overrides = C.load(C.CONFIG_DIR / SIZE_CONFIGS[size])["overrides"].get("all", {})
    return {k: overrides[k] for k in SIZE_KEYS if k in overrides}


CHUNK_STEPS = {"smoke": 200, "default": 100, "paper": 10}  # updates per timed chunk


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


def agent_hp(method: str, size: str) -> dict:
    hp = dict(C.agent_defaults()[method])
    hp.update({k: v for k, v in size_overrides(size).items() if k in hp})
    C.apply_goal_alphas(hp)
    return hp


def setup_agent(method: str, size: str, data):
    from cgcivl.agents import batch_spec, make_agent

    hp = agent_hp(method, size)
    agent = make_agent(method, hp, data.actions.shape[1])
    state = agent.init(jax.random.PRNGKey(0), data.observations[:1], data.observations[:1])
    return hp, agent, batch_spec(agent), state


def size_label(size: str, hp: dict) -> str:
    return f"{size} (batch {hp['batch_size']}, value {hp.get('value_hidden_dims', '-')}, actor {hp['actor_hidden_dims']})"


def xla_flops(fn, *args) -> float:
    """XLA's count of floating-point operations of one call of `fn` on `args`."""
    cost = jax.jit(fn).lower(*args).compile().cost_analysis()
    cost = cost[0] if isinstance(cost, (list, tuple)) else cost
    return float(cost.get("flops", float("nan")))


def update_flops(agent, spec, state, data) -> float:
    """XLA's count of floating-point operations of one update (sampling included)."""
    def one(state, key):
        return agent.update(state, sampling.sample_batch(key, data, spec))
    return xla_flops(one, state, jax.random.PRNGKey(0))


def bench_agent(method: str, size: str, data, steps: int, peak_gflops: float | None = None) -> list[dict]:
    """Steps/s of the compiled chunk, and its achieved GFLOP/s against the machine's matmul peak."""
    from cgcivl.train import train_chunk

    hp, agent, spec, state = setup_agent(method, size, data)
    chunk = jax.jit(functools.partial(train_chunk, agent, spec, steps))
    key = jax.random.PRNGKey(1)
    sec = timeit(lambda s: chunk(s, key, data)[2], state, min_time=2.0, min_reps=2)
    label = size_label(size, hp)
    out = [{"name": "train_steps_per_s", "method": method, "size": label, "value": steps / sec, "unit": "steps/s"}]
    gflops = update_flops(agent, spec, state, data) * steps / sec / 1e9
    out.append({"name": "train_gflops", "method": method, "size": label, "value": gflops, "unit": "GFLOP/s"})
    if peak_gflops:
        out.append({"name": "train_fraction_of_peak", "method": method, "size": label,
                    "value": gflops / peak_gflops, "unit": "fraction"})
    return out


def bench_host_fraction(method: str, size: str, data, steps: int, chunks: int = 5) -> dict:
    """Share of a training loop's time spent outside the compiled chunk: the loop of cgcivl.train (chunk,
    metrics to the host, finiteness check) against the same chunks with nothing else."""
    from cgcivl.train import check_finite, train_chunk

    hp, agent, spec, state = setup_agent(method, size, data)
    chunk = jax.jit(functools.partial(train_chunk, agent, spec, steps), donate_argnums=(0,))
    key = jax.random.PRNGKey(1)
    state, key, m = chunk(state, key, data)
    jax.block_until_ready(m)
    start = time.perf_counter()
    for _ in range(chunks):
        state, key, m = chunk(state, key, data)
    jax.block_until_ready((state, m))
    device_only = time.perf_counter() - start
    start = time.perf_counter()
    for _ in range(chunks):
        state, key, m = chunk(state, key, data)
        check_finite({k: float(v) for k, v in jax.device_get(m).items()}, 0)
    loop = time.perf_counter() - start
    return {"name": "host_fraction", "method": method, "size": size_label(size, hp),
            "value": max(0.0, 1.0 - device_only / loop), "unit": "fraction"}


def host_batch(rng, arrays: dict, template: dict) -> dict:
    """A batch with the shapes of `template`, gathered in NumPy: the cost of host-side sampling."""
    n = len(arrays["observations"])
    out = {}
    for name, leaf in template.items():
        idx = rng.integers(0, n, leaf.shape[0])
        if leaf.ndim == 2 and leaf.shape[1] == arrays["observations"].shape[1]:
            out[name] = arrays["observations"][idx]
        elif leaf.ndim == 2:
            out[name] = arrays["actions"][idx]
        else:
            out[name] = (rng.random(leaf.shape[0]) < 0.1).astype(leaf.dtype) - 1
    return out


def bench_numpy_loop(method: str, size: str, data, steps: int) -> list[dict]:
    """The usual reference design: a batch sampled on the host in NumPy each step, one jitted update per
    step; against the compiled scan (sampling on device) of the same agent."""
    from cgcivl.train import train_chunk

    hp, agent, spec, state = setup_agent(method, size, data)
    template = jax.jit(sampling.sample_batch, static_argnums=2)(jax.random.PRNGKey(0), data, spec)
    arrays = {"observations": np.asarray(data.observations), "actions": np.asarray(data.actions)}
    update = jax.jit(agent.update, donate_argnums=(0,))
    rng = np.random.default_rng(0)
    state, _ = update(state, host_batch(rng, arrays, template))
    jax.block_until_ready(state)
    start = time.perf_counter()
    for _ in range(steps):
        state, info = update(state, host_batch(rng, arrays, template))
        float(info[next(iter(info))])  # the per-step metric read such loops do for logging
    baseline = steps / (time.perf_counter() - start)
    _, _, _, state = setup_agent(method, size, data)
    chunk = jax.jit(functools.partial(train_chunk, agent, spec, steps))
    key = jax.random.PRNGKey(1)
    ours = steps / timeit(lambda s: chunk(s, key, data)[2], state, min_time=2.0, min_reps=2)
    label = size_label(size, hp)
    return [{"name": "numpy_loop_steps_per_s", "method": method, "size": label, "value": baseline, "unit": "steps/s"},
            {"name": "scan_over_numpy_loop", "method": method, "size": label, "value": ours / baseline, "unit": "x"}]


def bench_vmap_seeds(method: str, size: str, data, steps: int, seeds: int = 3) -> list[dict]:
    """Steps/s per seed: `seeds` seeds in one vmapped chunk vs one seed per chunk."""
    from cgcivl.train import train_chunk

    hp, agent, spec, _ = setup_agent(method, size, data)
    keys = jax.random.split(jax.random.PRNGKey(0), seeds)
    example = data.observations[:1]
    states = jax.vmap(lambda k: agent.init(k, example, example))(keys)
    one = jax.jit(functools.partial(train_chunk, agent, spec, steps))
    many = jax.jit(jax.vmap(functools.partial(train_chunk, agent, spec, steps), in_axes=(0, 0, None)))
    single_state = jax.tree_util.tree_map(lambda x: x[0], states)
    t_one = timeit(lambda s: one(s, keys[0], data)[2], single_state, min_time=2.0, min_reps=2)
    t_many = timeit(lambda s: many(s, keys, data)[2], states, min_time=2.0, min_reps=2)
    label = size_label(size, hp)
    return [{"name": "steps_per_s_per_seed_alone", "method": method, "size": label, "value": steps / t_one, "unit": "steps/s"},
            {"name": f"steps_per_s_per_seed_vmap{seeds}", "method": method, "size": label,
             "value": steps * seeds / t_many, "unit": "steps/s"}]


def bench_cgcivl_breakdown(size: str = "paper") -> list[dict]:
    """Where a CGCIVL update spends its time: each loss's forward+backward alone, against the whole step."""
    from cgcivl.agents import batch_spec, make_agent

    data = synthetic_data()
    hp = agent_hp("cgcivl", size)
    agent = make_agent("cgcivl", hp, data.actions.shape[1])
    state = agent.init(jax.random.PRNGKey(0), data.observations[:1], data.observations[:1])
    batch = jax.jit(sampling.sample_batch, static_argnums=2)(jax.random.PRNGKey(1), data, batch_spec(agent))
    sg = jax.lax.stop_gradient

    def gradient_of(names):
        """The gradient of Algorithm 1's summed loss for the networks `names` only: XLA keeps just the part
        of the step they need (each network's gradient comes from its own loss)."""
        def part(st, b, k):
            loss = lambda sub: agent.total_loss({**sg(st.params), **sub}, st.target_params, b, k)[0]  # noqa: E731
            return jax.grad(loss)({n: st.params[n] for n in names})
        return part

    # Everything is an argument (not a closed-over constant), so XLA cannot fold any part away.
    parts = {
        "sample_batch": lambda st, b, k: sampling.sample_batch(k, data, batch_spec(agent)),
        "theta_v (Eq. 11+13)": gradient_of(("goal_rep", "value")),
        "theta_d (Eq. 12)": gradient_of(("dist",)),
        "policy (Eq. 14+15)": gradient_of(("high_actor", "low_actor")),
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


def bench_expert_update(kinds=("ant", "humanoid")) -> list[dict]:
    """A locomotion expert's SAC update (OGBench's sizes, `C.expert_hp`): ms per update of the compiled
    chunk, XLA's GFLOP per update, and the env steps/s the updates alone allow (`update_every` env steps
    per update): a bound on the expert's training rate, MuJoCo stepping not included."""
    from cgcivl.data import sac

    out = []
    for kind in kinds:
        hp = C.expert_hp({}, kind)
        env = sac.make_xy_env(kind)
        ob_dim, act_dim = env.observation_space.shape[0], env.action_space.shape[0]
        env.close()
        agent = sac.SAC(hp, ob_dim, act_dim)
        n = hp["env_steps_per_chunk"] // hp["update_every"]

        def transitions(rows: int) -> dict:  # zeros: an update costs the same on any values
            return sac.empty_buffer(rows, ob_dim, act_dim).data
        buffer = sac.buffer_insert(sac.empty_buffer(4 * hp["batch_size"], ob_dim, act_dim),
                                   transitions(hp["batch_size"]))
        chunk = transitions(hp["env_steps_per_chunk"])  # one chunk of env steps, as training inserts
        batch = transitions(hp["batch_size"])
        state = agent.init(jax.random.PRNGKey(0))
        gflop = xla_flops(agent.update, state, batch) / 1e9
        train_chunk = sac.make_train_chunk(agent, n)
        carry = {"state": state, "buffer": buffer}

        def run(_):  # the chunk donates its state and buffer: carry them from call to call
            carry["state"], carry["buffer"], info = train_chunk(carry["state"], carry["buffer"], chunk)
            return info
        ms = timeit(run, None) / n * 1e3
        size = f"{kind}: batch {hp['batch_size']}, critic {hp['critic_hidden_dims']}, actor {hp['actor_hidden_dims']}"
        out += [{"name": "expert_update_ms", "method": "sac", "size": size, "value": ms, "unit": "ms"},
                {"name": "expert_update_gflop", "method": "sac", "size": size, "value": gflop, "unit": "GFLOP"},
                {"name": "expert_env_steps_per_s", "method": "sac", "size": f"{size}, updates only",
                 "value": hp["update_every"] * 1e3 / ms, "unit": "steps/s"}]
    return out


def untrained_expert(kind: str, out_dir: str) -> str:
    """An expert checkpoint with OGBench's network sizes and no learning (seed steps only)."""
    from cgcivl.data import sac

    hp = C.expert_hp({}, kind)
    n = hp["env_steps_per_chunk"]
    hp.update(train_steps=n, seed_steps=n, log_interval=n)
    sac.train(kind, hp, 0, out_dir, log=lambda _: None)
    return out_dir


def bench_agents(sizes, peak_gflops=None) -> list[dict]:
    from cgcivl.agents import AGENTS

    data = synthetic_data()
    return [r for size in sizes for m in AGENTS for r in bench_agent(m, size, data, CHUNK_STEPS[size], peak_gflops)]


def bench_host(sizes) -> list[dict]:
    """Host fraction, the NumPy-loop baseline and vmapped seeds, for every agent."""
    from cgcivl.agents import AGENTS

    data = synthetic_data()
    out = []
    for size in sizes:
        for m in AGENTS:
            out.append(bench_host_fraction(m, size, data, CHUNK_STEPS[size]))
            out += bench_numpy_loop(m, size, data, CHUNK_STEPS[size])
            out += bench_vmap_seeds(m, size, data, CHUNK_STEPS[size])
    return out


@contextlib.contextmanager
def checkout_of(commit: str):
    """A temporary copy of `commit`'s cgcivl/ and config/ (git archive), removed afterwards."""
    with tempfile.TemporaryDirectory(prefix=f"cgcivl-{commit}-") as tree:
        archive = subprocess.run(["git", "-C", str(REPO_ROOT), "archive", commit, "cgcivl", "config"],
                                 capture_output=True)
        if archive.returncode != 0:
            raise SystemExit(f"bench compare: cannot read commit {commit!r} of {REPO_ROOT}: "
                             f"{archive.stderr.decode().strip()}")
        subprocess.run(["tar", "-x", "-C", tree], input=archive.stdout, check=True)
        yield tree


def probe_cmd(tree, method: str, hp: dict, steps: int, seeds: int = 1, *extra) -> list[str]:
    return [sys.executable, str(REPO_ROOT / "benchmarks" / "probe.py"), "train", "--tree", str(tree), "--method", method,
            "--hp", json.dumps(hp), "--steps", str(steps), "--seeds", str(seeds), *extra]


def probe_env() -> dict:
    return {**os.environ, "XLA_FLAGS": "--xla_cpu_multi_thread_eigen=false",
            "JAX_PLATFORMS": os.environ.get("JAX_PLATFORMS", "cpu")}


def start_probe(cmd, cores: list[int] | None = None, cwd=REPO_ROOT):
    """A probe process, pinned to `cores` (None: free to use every core, as XLA then does: it runs
    independent ops of one program concurrently over all of them)."""
    pin = [] if cores is None else ["--cores", *map(str, cores)]
    return subprocess.Popen([*cmd, *pin], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=probe_env(), cwd=cwd)


def probe_result(proc, what: str) -> dict:
    """The JSON line a started probe prints, once it ends."""
    out, err = proc.communicate()
    if proc.returncode != 0:
        raise RuntimeError(f"probe {what} failed:\n{err[-3000:]}")
    return json.loads(out.strip().splitlines()[-1])


def probe(tree, method: str, hp: dict, steps: int) -> dict:
    """benchmarks/probe.py in a fresh process on `tree`'s cgcivl, pinned to one core."""
    one_core = [min(os.sched_getaffinity(0))]
    return probe_result(start_probe(probe_cmd(tree, method, hp, steps), one_core, cwd=tree), f"{method} on {tree}")


def bench_compare(sizes, baseline: str, rounds: int = 2, methods=None) -> list[dict]:
    """Steps/s and op count of every agent, this tree against `baseline`, each pinned to one core, measured
    alternately (baseline, this, baseline, this: drifts of a shared machine hit both) and the best kept."""
    from cgcivl.agents import AGENTS

    out = []
    with checkout_of(baseline) as old:
        for size in sizes:
            for method in methods or AGENTS:
                hp = agent_hp(method, size)
                runs = {"baseline": [], "this": []}
                for _ in range(rounds):
                    for version, tree in (("baseline", old), ("this", REPO_ROOT)):
                        runs[version].append(probe(tree, method, hp, CHUNK_STEPS[size]))
                best = {v: max(r["steps_per_s"] for r in rs) for v, rs in runs.items()}
                label = f"{size_label(size, hp)}, vs {baseline}"
                out += [{"name": "compare_steps_per_s_baseline", "method": method, "size": label,
                         "value": best["baseline"], "unit": "steps/s"},
                        {"name": "compare_steps_per_s_this", "method": method, "size": label,
                         "value": best["this"], "unit": "steps/s"},
                        {"name": "compare_speedup", "method": method, "size": label,
                         "value": best["this"] / best["baseline"], "unit": "x"},
                        {"name": "compare_ops_baseline", "method": method, "size": label,
                         "value": runs["baseline"][0]["entry_ops"], "unit": "instructions"},
                        {"name": "compare_ops_this", "method": method, "size": label,
                         "value": runs["this"][0]["entry_ops"], "unit": "instructions"}]
    return out


# How a 2-core machine can train a cell's seeds: (jobs side by side, seeds vmapped per job, each job pinned to
# a core of its own or free to use every core).
ARRANGEMENTS = [(1, 1, False), (1, 3, False), (2, 1, False), (2, 3, False), (2, 1, True), (2, 3, True)]


def run_together(tree, method: str, hp: dict, steps: int, seeds: int, pins: list) -> float:
    """Seed-steps/s of len(pins) probes of `tree` started together, one per entry of `pins` (a core list, or
    None: free to use every core), each timing one 10 s window after all have compiled."""
    with tempfile.TemporaryDirectory(prefix="cgcivl-barrier-") as gate:
        cmd = probe_cmd(tree, method, hp, steps, seeds, "--reps", "1", "--min-time", "10", "--barrier", gate,
                        "--parties", str(len(pins)))
        procs = [start_probe(cmd, pin, cwd=tree) for pin in pins]
        return sum(probe_result(p, f"{method} x{len(pins)} jobs")["steps_per_s"] * seeds for p in procs)


def bench_arrangements(sizes, methods=None) -> list[dict]:
    """Seed-steps/s of the whole machine for each arrangement of ARRANGEMENTS (sum over jobs of steps/s
    per seed x seeds)."""
    cores = sorted(os.sched_getaffinity(0))
    out = []
    for size in sizes:
        for method in methods or ("cgcivl", "hiql", "qrl", "gcivl"):
            hp = agent_hp(method, size)
            for jobs, seeds, pinned in ARRANGEMENTS:
                if pinned and jobs > len(cores):
                    continue
                pins = [[cores[j]] if pinned else None for j in range(jobs)]
                total = run_together(REPO_ROOT, method, hp, CHUNK_STEPS[size], seeds, pins)
                where = "each pinned to a core of its own" if pinned else "each free to use every core"
                out.append({"name": "arrangement_seed_steps_per_s", "method": method,
                            "size": f"{size_label(size, hp)}: {jobs} job(s) x {seeds} seed(s) vmapped, {where}",
                            "value": total, "unit": "seed-steps/s"})
    return out


def cell_chunk_steps(hp: dict) -> int:
    """Updates per timed chunk for a cell: the paper's chunk where the batch or a network is larger than the
    default size's, the default's otherwise."""
    widest = max(max(hp.get(k) or [0]) for k in ("value_hidden_dims", "actor_hidden_dims"))
    return CHUNK_STEPS["paper"] if hp["batch_size"] > 128 or widest > 128 else CHUNK_STEPS["default"]


def bench_cells(configfile: str, methods=None) -> list[dict]:
    """Training steps/s of each (method, variant) a config runs (its first dataset and seed), measured as the
    config's jobs run: two probes of the cell side by side, each pinned to a core of its own, each timing one
    10 s window after both have compiled; and the hours its train_steps take at that rate (evaluation
    excluded). The estimate a long screen's cells are planned by (BENCHMARKS.md, "Cells of a config")."""
    cfg = C.load(configfile)
    cores = sorted(os.sched_getaffinity(0))
    pins = [[cores[j % len(cores)]] for j in range(2)]
    out, seen = [], set()
    for cell in C.cells(cfg):
        if (cell.method, cell.variant) in seen or (methods and cell.method not in methods):
            continue
        seen.add((cell.method, cell.variant))
        hp = C.resolve(cfg, cell)
        rate = run_together(REPO_ROOT, cell.method, hp, cell_chunk_steps(hp), 1, pins) / len(pins)
        size = f"{size_label(cfg['name'] + ' ' + cell.variant, hp)}, two jobs side by side, one core each"
        out += [{"name": "cell_steps_per_s", "method": cell.method, "size": size, "value": rate, "unit": "steps/s"},
                {"name": "cell_train_hours", "method": cell.method, "size": f"{size}, {hp['train_steps']:,} steps",
                 "value": hp["train_steps"] / rate / 3600, "unit": "h"}]
    return out


def bench_profile(sizes, baseline: str, methods=None) -> list[dict]:
    """The 2-core default profile's throughput, before and now, per agent: `baseline`'s code as the
    default run trained it (two jobs side by side, each free to use every core) against this tree's as
    config.yaml trains it now (two jobs, each pinned to a core of its own: run.pin_cores). Seed-steps/s of
    the machine and the ratio; the default scale's step count was chosen from these ratios."""
    from cgcivl.agents import AGENTS

    cores = sorted(os.sched_getaffinity(0))
    if len(cores) < 2:
        raise SystemExit("bench profile: needs 2 cores (the default profile's two jobs side by side)")
    out = []
    with checkout_of(baseline) as old:
        for size in sizes:
            for method in methods or AGENTS:
                hp = agent_hp(method, size)
                before = run_together(old, method, hp, CHUNK_STEPS[size], 1, [None, None])
                now = run_together(REPO_ROOT, method, hp, CHUNK_STEPS[size], 1, [[cores[0]], [cores[1]]])
                label = f"{size_label(size, hp)}, two jobs side by side, vs {baseline}"
                out += [{"name": "profile_seed_steps_per_s_before", "method": method, "size": label,
                         "value": before, "unit": "seed-steps/s"},
                        {"name": "profile_seed_steps_per_s_now", "method": method, "size": label,
                         "value": now, "unit": "seed-steps/s"},
                        {"name": "profile_speedup", "method": method, "size": label, "value": now / before,
                         "unit": "x"}]
    return out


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


def eval_batch(size: str) -> int:
    """Episodes side by side in one evaluation of a scale (`eval_episodes`): the policy call's batch."""
    if SIZE_CONFIGS[size] is None:
        return C.method_defaults("gcivl", "pointmaze-medium-navigate-v0")["eval_episodes"]
    return C.load(C.CONFIG_DIR / SIZE_CONFIGS[size])["overrides"]["all"]["eval_episodes"]


def bench_policy_call(size: str, methods=("gcbc", "gcivl", "hiql", "cgcivl")) -> list[dict]:
    """Milliseconds per policy call as evaluation makes it (jitted `act` at temperature 0 on a batch of
    `eval_episodes` pointmaze observations, untrained weights): one call per env step of every episode."""
    from cgcivl.agents import make_agent

    batch = eval_batch(size)
    obs = np.zeros((batch, 2), np.float32)
    out = []
    for method in methods:
        hp = agent_hp(method, size)
        agent = make_agent(method, hp, 2)
        params = agent.init(jax.random.PRNGKey(0), obs[:1], obs[:1]).params
        act = jax.jit(lambda p, o, g, agent=agent: agent.act(p, o, g, jax.random.PRNGKey(0), 0.0))
        sec = timeit(act, params, obs, obs, min_time=1.0, min_reps=100)
        out.append({"name": "policy_call_ms", "method": method, "size": f"{size_label(size, hp)}, {batch} episodes",
                    "value": sec * 1e3, "unit": "ms"})
    return out


def bench_memory() -> list[dict]:
    """Peak resident memory (MiB) of loading the largest dataset (puzzle-4x6-play: 5,005,000 transitions of
    115 floats, synthetic values), alone and with a paper-size CGCIVL training chunk on it, each in a fresh
    process. Observations and next observations are held separately, as OGBench's non-compact loader does."""
    hp = json.dumps(agent_hp("cgcivl", "paper"))
    out = []
    for kind, method in (("load", "-"), ("train", "cgcivl")):
        proc = subprocess.run([sys.executable, str(REPO_ROOT / "benchmarks" / "probe.py"), "memory", "--kind", kind,
                               "--rows", "5005000", "--ob-dim", "115", "--act-dim", "5", "--hp", hp],
                              capture_output=True, text=True, check=True)
        out.append({"name": f"peak_rss_{kind}", "method": method, "size": "puzzle-4x6-play shape, paper size",
                    "value": float(proc.stdout.split()[-1]), "unit": "MiB"})
    return out


GROUPS = ("matmul", "iqe", "agents", "compare", "arrangement", "profile", "host", "cgcivl", "eval", "generation", "expert",
          "memory", "cells")
NEED_BASELINE = ("compare", "profile")  # without --baseline, `python benchmarks/bench.py` leaves them out
NEED_CONFIG = ("cells",)  # and without --configfile, these


def render_markdown(records: list[dict]) -> str:
    """One markdown table per measurement name, rows in the order measured."""
    by_name: dict[str, list[dict]] = {}
    for rec in records:
        by_name.setdefault(rec["name"], []).append(rec)
    out = []
    for name, recs in by_name.items():
        out += [f"**{name}** ({recs[0]['unit']})", "", "| method | size | value |", "|---|---|---|"]
        out += [f"| {r['method']} | {r['size']} | {r['value']:.4g} |" for r in recs]
        out.append("")
    return "\n".join(out)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=io.cli_description(__doc__))
    parser.add_argument("--json", action="store_true", help="one JSON record per measurement")
    parser.add_argument("--only", choices=GROUPS, action="append")
    parser.add_argument("--sizes", nargs="+", default=list(SIZE_CONFIGS), choices=list(SIZE_CONFIGS))
    parser.add_argument("--baseline", help="the commit `compare` and `profile` measure this tree against")
    parser.add_argument("--methods", nargs="+", default=None,
                        help="agents for compare, profile (default: all) and arrangement (default: 4)")
    parser.add_argument("--configfile", help="the config whose cells `cells` measures")
    parser.add_argument("--render", metavar="JSONL", help="print the records of a --json run as markdown tables")
    args = parser.parse_args(argv)
    if args.render:
        with open(args.render) as f:
            print(render_markdown([json.loads(line) for line in f if line.strip()]))
        return 0
    groups = args.only or [g for g in GROUPS if (g not in NEED_BASELINE or args.baseline)
                           and (g not in NEED_CONFIG or args.configfile)]
    if args.configfile is None and "cells" in groups:
        parser.error("--only cells measures a config's cells: give --configfile F")
    if args.baseline is None and (missing := [g for g in groups if g in NEED_BASELINE]):
        parser.error(f"--only {' '.join(missing)} measures this tree against a commit: give --baseline COMMIT "
                     "(BENCHMARKS.md names the commits it compared)")
    machine = {"backend": jax.default_backend(), "devices": [str(d) for d in jax.devices()],
               **io.provenance()["machine"], "versions": io.package_versions()}
    if not args.json:
        print(f"# {machine['backend']} {machine['devices']} {machine['platform']}, {machine['cpus']} CPUs")
    peak = {}  # the matmul peak of this run, for the agents' fraction of it

    def matmul():
        records = bench_matmul()
        peak["gflops"] = records[0]["value"]
        return records

    runners = {"matmul": matmul, "iqe": bench_iqe,
               "agents": lambda: bench_agents(args.sizes, peak.get("gflops") or bench_matmul()[0]["value"]),
               "compare": lambda: bench_compare(args.sizes, args.baseline, methods=args.methods),
               "arrangement": lambda: bench_arrangements(args.sizes, args.methods),
               "profile": lambda: bench_profile(args.sizes, args.baseline, args.methods),
               "host": lambda: bench_host(args.sizes),
               "cgcivl": lambda: [r for size in args.sizes for r in bench_cgcivl_breakdown(size)],
               "eval": lambda: [r for size in args.sizes for r in bench_eval(size=size) + bench_policy_call(size)],
               "generation": bench_generation, "expert": bench_expert_update, "memory": bench_memory,
               "cells": lambda: bench_cells(args.configfile, args.methods)}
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
