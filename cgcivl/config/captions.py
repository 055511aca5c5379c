"""One-line descriptions of a set of runs, for report captions and figure titles."""
from __future__ import annotations

from typing import TYPE_CHECKING

from cgcivl.config.hparams import resolve
from cgcivl.io import counted, span

if TYPE_CHECKING:  # annotations only
    from cgcivl.config.cells import Cell


def describe(cfg: dict, cells_: list[Cell]) -> str:
    """What a set of runs is, in one line for a report caption: the scale, how many methods, datasets and
    seeds, the gradient steps, batch, evaluation episodes and network widths (their range where cells
    differ), and a run's number."""
    if not cells_:
        return f"{cfg['name']} scale: no runs"
    hps = [resolve(cfg, cell) for cell in cells_]
    def count(attr: str) -> str:
        return counted(len({getattr(c, attr) for c in cells_}), attr)

    def widths() -> str:
        """', value MLP 128x128 and actor MLP 128x128': each network the cells have (GCBC has no value)."""
        nets = [(name, {"x".join(map(str, hp[key])) for hp in hps if key in hp})
                for name, key in (("value", "value_hidden_dims"), ("actor", "actor_hidden_dims"))]
        shown = [f"{name} MLP {span(dims)}" for name, dims in nets if dims]
        return ", " + " and ".join(shown) if shown else ""

    def capped() -> str:
        cap = cfg["eval"].get("max_episode_steps")
        return f" (episodes end at {cap:,} steps, not at OGBench's limit)" if cap else ""

    seeds = sorted({c.seed for c in cells_})
    return (f"{cfg['name']} scale: {count('method')}, {count('dataset')}, {count('variant')}, "
            f"seed{'s' if len(seeds) != 1 else ''} {', '.join(map(str, seeds))} ({counted(len(cells_), 'run')}); "
            f"{span((hp['train_steps'] for hp in hps), '{:,}')} gradient steps, "
            f"batch {span(hp['batch_size'] for hp in hps)}, "
            f"{span(hp['eval_episodes'] for hp in hps)} episodes per task on tasks "
            f"{', '.join(map(str, cfg['eval']['tasks']))}{capped()}{widths()}; {run_number(cfg['eval']['final_evals'])}")


def run_number(final_evals: int) -> str:
    """What a run's number is: 'a run's number is the mean of its last 2 evaluations' (or its last one)."""
    if final_evals == 1:
        return "a run's number is its last evaluation"
    return f"a run's number is the mean of its last {counted(final_evals, 'evaluation')}"


def scale_label(cfg: dict, cells_: list[Cell]) -> str:
    """A figure title's scale: 'default scale, 75,000 gradient steps' (their range where cells differ)."""
    steps = {resolve(cfg, cell)["train_steps"] for cell in cells_}
    return f"{cfg['name']} scale, {span(steps, '{:,}')} gradient steps" if steps else f"{cfg['name']} scale"
