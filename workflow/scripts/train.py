# rule train: one cell, or all seeds of one cell with run.vmap_seeds (logic in cgcivl.train). With
# run.pin_cores the job first claims `threads` cores of its own (cgcivl.cores), before JAX starts.
import os

from cgcivl.cores import claim_cores

if snakemake.config["run"]["pin_cores"]:
    claim_cores(snakemake.threads)

# Eigen may split one op over threads only where the job has several; independent ops run concurrently on
# every core the process may use either way (BENCHMARKS.md), which is what pinning limits.
os.environ.setdefault("XLA_FLAGS", f"--xla_cpu_multi_thread_eigen={str(snakemake.threads > 1).lower()}")

from pathlib import Path  # noqa: E402

from cgcivl import config as C  # noqa: E402
from cgcivl.train import train_cells, use_compile_cache  # noqa: E402

# The compile cache and the checkpoint interval are read from the config, not params: changing them must
# not re-run finished cells.
if snakemake.config["run"]["compile_cache"]:
    use_compile_cache(Path(snakemake.input.dataset).parents[1] / "jax_cache")  # results/<name>/jax_cache
w = snakemake.wildcards
cells = [C.Cell(w.method, w.dataset, w.variant, int(s)) for s in snakemake.params.seeds]
evals = snakemake.output.eval
out_dirs = [Path(p).parent for p in ([evals] if isinstance(evals, str) else evals)]
hp = dict(snakemake.params.hp)
train_cells(cells, hp, snakemake.input.dataset, out_dirs, config_hash=C.digest(hp),
            show_progress=snakemake.params.progress,
            checkpoint_interval=snakemake.config["run"].get("checkpoint_interval"))
