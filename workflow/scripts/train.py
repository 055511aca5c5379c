# rule train: one cell, or all seeds of one cell with run.vmap_seeds (logic in cgcivl.train). XLA's CPU
# threads follow the rule's `threads`.
import os

os.environ.setdefault("XLA_FLAGS", f"--xla_cpu_multi_thread_eigen={str(snakemake.threads > 1).lower()} "
                                   f"intra_op_parallelism_threads={snakemake.threads}")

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
