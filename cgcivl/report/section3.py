"""Section 3's value analysis of several runs as one table: `section3.csv` (every row of each run's
summary, `cgcivl.analysis.pairs.analyse`) and `section3.md` (per run, value and pair class: the mean
value against the truth, the mean error and |error|, and the share below the discount floor; how well
each value ranks connected goals above unconnected ones; and the share of advantages with the true sign,
per step the policies read)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from cgcivl import io

CLASS_COLUMNS = {"pairs": "pairs", "v_mean": "V mean", "v_true_mean": "V* mean", "error_mean": "error",
                 "abs_error_mean": "|error|", "below_floor_fraction": "below floor"}
RANK_COLUMNS = {"sources_compared": "sources", "all_unconnected_below_connected": "all unconnected below",
                "pairwise_order_correct": "pairs ordered"}


def _markdown(frame: pd.DataFrame, columns: dict) -> str:
    shown = frame[["run", "value", *columns]].rename(columns=columns)
    fmt = lambda v: f"{v:.3g}" if isinstance(v, float) else str(v)  # noqa: E731
    rows = [[fmt(v) for v in row] for row in shown.itertuples(index=False)]
    return "\n".join(io.markdown_table(shown.columns, rows)) + "\n"


SECTION3_NOTE = ("Values of each run at its last step on the dataset's Section 3 pairs (V*: the truth from the "
                 "pairs' shortest paths; error = V - V*; below floor: the share more than the analysis's margin "
                 "below -1/(1-gamma)).")
ADVANTAGE_NOTE = ("Advantage signs: the share of pairs (s, g) whose advantage V(x, g) - V(s, g) has the sign of "
                  "D(s, g) - D(x, g) (D: the truth's shortest path; near-ties and unreachable goals left out), for "
                  "x the next state (transition) or the subgoal k steps on (subgoal); in-trajectory and "
                  "cross-trajectory connected goals, and all goals nearer or farther than the median distance "
                  "(far from). pairs: those of 'all'.")
SIGN_COLUMNS = {("in_trajectory", "all"): "in-trajectory", ("connected", "all"): "cross-trajectory",
                ("connected", "far"): "cross-trajectory far", ("all", "near"): "near", ("all", "far"): "far",
                ("all", "all"): "all"}
RANKING_NOTE = ("Ranking: per source, are all unconnected goals valued below all connected ones, and the share of "
                "(connected, unconnected) goal pairs ordered correctly.")


def advantage_table(frame: pd.DataFrame) -> pd.DataFrame:
    """The advantage-sign rows of `frame` as one row per run, value and step, a column per SIGN_COLUMNS."""
    signs = frame[frame.pair_class == "advantage_sign"]
    index = ["run", "value", "step"]
    keys = signs.drop_duplicates(index).set_index(index)
    # only the (run, value, step) rows the summaries hold, in their order (a pivot would add every
    # combination of the three, e.g. a V_theta_d row for a run that has no theta_d)
    wide = (signs.set_index([*index, "goal_class", "band"]).sign_accuracy
            .unstack(["goal_class", "band"]).reindex(keys.index))
    out = pd.DataFrame({label: wide[key] for key, label in SIGN_COLUMNS.items() if key in wide})
    out["far from"] = keys.far_from_hops
    out["pairs"] = keys.join(signs.query("goal_class == 'all' and band == 'all'")
                             .set_index(["run", "value", "step"]).pairs.rename("n")).n.astype(int)
    return out.reset_index()


def tables_md(frame: pd.DataFrame) -> str:
    """The per-class table, the ranking table and (where the summaries have them) the advantage signs."""
    classes = frame[~frame.pair_class.isin(["ranking", "advantage_sign"])].rename(columns={"pair_class": "class"})
    ranks = frame[frame.pair_class == "ranking"]
    out = (f"{SECTION3_NOTE}\n\n" + _markdown(classes, {"class": "class", **CLASS_COLUMNS})
           + f"\n\n{RANKING_NOTE}\n\n" + _markdown(ranks, RANK_COLUMNS))
    if (frame.pair_class == "advantage_sign").any():
        signs = advantage_table(frame)
        out += f"\n\n{ADVANTAGE_NOTE}\n\n" + _markdown(signs, {c: c for c in signs.columns[2:]})
    return out


def write_section3_report(summary_paths, out_prefix, title: str) -> pd.DataFrame:
    """`<out_prefix>.csv` and `.md` from the runs' section3.csv files, each written atomically."""
    if not summary_paths:
        raise ValueError("section3 report: no runs to report (analysis.report_seeds selects none)")
    frame = pd.concat([pd.read_csv(p) for p in summary_paths], ignore_index=True)
    out_prefix = Path(out_prefix)
    with io.atomic_path(out_prefix.with_suffix(".csv")) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.5g")
    with io.atomic_path(out_prefix.with_suffix(".md")) as tmp:
        Path(tmp).write_text(f"# {title}\n\n" + tables_md(frame))
    return frame


def main(argv=None) -> int:
    """Section 3's table of any set of value analyses (rule section3_report renders a config's report seeds)."""
    parser = argparse.ArgumentParser(description=main.__doc__)
    parser.add_argument("summaries", nargs="+", help="value analyses (section3.csv, or their committed copies)")
    parser.add_argument("--out", required=True, help="output prefix: writes <out>.csv and <out>.md")
    parser.add_argument("--title", required=True)
    args = parser.parse_args(argv)
    write_section3_report(args.summaries, Path(args.out), args.title)
    return 0


if __name__ == "__main__":
    sys.exit(main())
