"""Load, validate and resolve run configurations.

A config file (config/config.yaml, smoke.yaml, paper.yaml) says *what* to run: methods, datasets, seeds,
scale. Hyperparameters are data beside it: OGBench's defaults per method (config/agents.yaml), OGBench's
per-dataset flags (config/per_dataset.yaml) and the collection protocol (config/datasets.yaml). One cell
(method x dataset x variant x seed) resolves to one flat dict, layered in this order, later wins:

    agents.yaml[method] < per_dataset.yaml[dataset][method] < overrides.all < overrides[method] < variant

One module per job, all re-exported here (`from cgcivl import config as C`; `C.resolve`, `C.cells`, ...):

    sources    the YAML files and schema a config is read against; ConfigError
    variants   the variant grammar (default, nohf, noqd, alpha<x>, eta<x>, named variants)
    hparams    one cell's resolved hyperparameters and its config hash
    cells      the plan: Table 1's cells, the figures' cells, the report cells
    protocols  dataset collection protocols and the experts' settings
    captions   one-line descriptions of a set of runs for captions and titles
    validate   load(): the schema with its defaults, then the checks a schema cannot express
"""
# The public names of the modules below, so that callers read C.<name> whichever module holds it.
from cgcivl.config.sources import (
    REPO_ROOT, CONFIG_DIR, SCHEMA_PATH, ConfigError, agent_defaults, per_dataset_overrides, method_names, method_defaults,
    dataset_protocols, expert_defaults, schema)  # noqa: F401
from cgcivl.config.variants import FLAGS, SWEEPS, Variant, describe_variant, parse_variant, sweep_point, figure_variants  # noqa: F401
from cgcivl.config.hparams import (
    RUN_KEYS, resolve, apply_goal_alphas, ADDED_KEYS, as_recorded, with_added_keys, config_hash,
    recorded_hyperparameters, digest)  # noqa: F401
from cgcivl.config.cells import (
    Cell, RESTRICT_KEYS, restriction, cells, FIGURES, figure_spec, figure_cells, run_of, figure_runs,
    VALUE_METHODS, report_cells, job_seeds, all_cells)  # noqa: F401
from cgcivl.config.protocols import dataset_protocol, expert_kind, needed_experts, expert_hp, expert_train_hp, check_expert_hp  # noqa: F401
from cgcivl.config.captions import describe, scale_label  # noqa: F401
from cgcivl.config.validate import validate_schema, check_semantics, load  # noqa: F401
