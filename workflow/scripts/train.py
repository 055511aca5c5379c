# rule train: one cell (logic in cgcivl.train). XLA's CPU threads follow the rule's `threads`.
import os

os.environ.setdefault("XLA_FLAGS", f"--xla_cpu_multi_thread_eigen={str(snakemake.threads > 1).lower()} "
                                   f"intra_op_parallelism_threads={snakemake.threads}")

from pathlib import Path  # noqa: E402

from cgcivl import config as C  # noqa: E402
from cgcivl.train import train_cell  # noqa: E402

w = snakemake.wildcards
cell = C.Cell(w.method, w.dataset, w.variant, int(w.seed))
hp = dict(snakemake.params.hp)
# The checkpoint interval is read from the config, not a param: changing it must not re-run finished cells.
train_cell(cell, hp, snakemake.input.dataset, Path(snakemake.output.eval).parent,
           config_hash=C.digest(hp), show_progress=snakemake.params.progress,
           checkpoint_interval=snakemake.config["run"].get("checkpoint_interval"))
