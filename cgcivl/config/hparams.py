"""One cell's hyperparameters, resolved from the layers (later wins):

    agents.yaml[method] < per_dataset.yaml[dataset][method] < overrides.all < overrides[method] < variant

and the config hash recorded with its results."""
from __future__ import annotations

import hashlib
import json
from typing import TYPE_CHECKING

from cgcivl.config.sources import method_defaults, method_keys
from cgcivl.config.variants import parse_variant

if TYPE_CHECKING:  # annotations only: cells imports this module
    from cgcivl.config.cells import Cell


# Run-level keys merged into every cell so that a cell's dict says everything its job depends on.
RUN_KEYS = ("log_interval", "eval_interval", "evaluate")


def resolve(cfg: dict, cell: Cell) -> dict:
    """The flat hyperparameter dict of one cell (seed excluded: seeds share hyperparameters)."""
    hp = method_defaults(cell.method, cell.dataset)
    overrides = cfg.get("overrides", {})
    hp.update({k: v for k, v in overrides.get("all", {}).items() if k in hp})
    hp.update(overrides.get(cell.method, {}))
    hp.update(parse_variant(cell.variant, cfg).overrides_for(cell.method))  # a sweep point's name is its value
    apply_goal_alphas(hp)
    hp.update({k: cfg["run"][k] for k in RUN_KEYS})
    hp["final_evals"] = cfg["eval"]["final_evals"]
    hp["eval_tasks"] = list(cfg["eval"]["tasks"])
    if cfg["eval"].get("max_episode_steps") is not None:  # absent at the task's own limit: the hashes of
        hp["eval_max_episode_steps"] = int(cfg["eval"]["max_episode_steps"])  # runs made before it stand
    return dict(sorted(hp.items()))


def apply_goal_alphas(hp: dict) -> None:
    """Eq. 4's mixture weight alpha as goal probabilities: with c the current-state share,
    p_traj = (1 - c) * alpha and p_random = (1 - c) * (1 - alpha). `goal_alpha` sets the TD goals,
    `distill_alpha` CGCIVL's distillation goals (which share c and the offset distribution's kind)."""
    c = hp.get("value_p_curgoal", 0.0)
    for alpha_key, prefix in (("goal_alpha", "value"), ("distill_alpha", "distill")):
        if alpha_key in hp:
            alpha = hp[alpha_key]
            hp[f"{prefix}_p_curgoal"] = c
            hp[f"{prefix}_p_trajgoal"] = round((1.0 - c) * alpha, 12)
            hp[f"{prefix}_p_randomgoal"] = round((1.0 - c) * (1.0 - alpha), 12)


# Hyperparameters added after results were recorded, each with the value that reproduces those results (the
# value the records were made at, not necessarily today's default in config/agents.yaml). At
# that value a key is left out of the config hash and of the train rule's params (`as_recorded`), so the
# records and runs made before it existed still stand for their cells; at any other value it enters both
# like every other key.
ADDED_KEYS = {"distill_form": "regression", "distill_eps": 0.1, "split_by_trajectory": False,
              "td_bootstrap": "target"}


def as_recorded(hp: dict) -> dict:
    """`hp` without the ADDED_KEYS that are at their recorded values."""
    return {k: v for k, v in hp.items() if k not in ADDED_KEYS or ADDED_KEYS[k] != v}


def with_added_keys(hp: dict, method: str) -> dict:
    """`hp` of `method` (a run record's, or `as_recorded`'s) with each of the method's ADDED_KEYS it lacks at
    its recorded value."""
    return {**{k: v for k, v in ADDED_KEYS.items() if k in method_keys(method)}, **hp}


def config_hash(hp: dict) -> str:
    """The config hash recorded with a run's results: `digest` of its hyperparameters `as_recorded`."""
    return digest(as_recorded(hp))


def recorded_hyperparameters(run: dict) -> dict:
    """A run record's hyperparameters (run.json), `with_added_keys`."""
    return with_added_keys(run["hyperparameters"], run["cell"]["method"])


def digest(obj) -> str:
    """A short stable hash of a JSON-serialisable object (the config hash recorded with results)."""
    blob = json.dumps(obj, sort_keys=True, separators=(",", ":")).encode()
    return hashlib.sha256(blob).hexdigest()[:16]
