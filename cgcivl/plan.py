"""Print, as CSV, every training cell a config would run with its resolved hyperparameters.

    python -m cgcivl.plan --configfile config/smoke.yaml
"""
from __future__ import annotations

import argparse
import csv
import json
import sys

from cgcivl import config as C
from cgcivl.io import cli_description

LEADING = ["method", "dataset", "variant", "seed", "train_steps"]


def plan_rows(cfg: dict) -> list[dict]:
    rows = []
    for cell in C.cells(cfg):
        hp = C.resolve(cfg, cell)
        row = {"method": cell.method, "dataset": cell.dataset, "variant": cell.variant, "seed": cell.seed}
        row.update(hp)
        rows.append(row)
    return rows


def _cell_text(value) -> str:
    # Lists (network sizes, task ids) print as JSON so a CSV cell holds one unambiguous value.
    return json.dumps(value) if isinstance(value, (list, dict)) else str(value)


def write_plan(rows: list[dict], out) -> None:
    others = sorted({k for r in rows for k in r} - set(LEADING))
    writer = csv.DictWriter(out, fieldnames=LEADING + others, restval="")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: _cell_text(v) for k, v in row.items()})


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=cli_description(__doc__))
    parser.add_argument("--configfile", default="config/config.yaml")
    args = parser.parse_args(argv)
    try:
        cfg = C.load(args.configfile)
    except C.ConfigError as err:
        print(f"error: {args.configfile}: {err}", file=sys.stderr)
        return 2
    write_plan(plan_rows(cfg), sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
