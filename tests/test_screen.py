"""The scale-or-reading screen read by its declared rule (cgcivl.report.screen), on hand-made runs."""
import pandas as pd
import pytest

from cgcivl.report import screen as S
from cgcivl.report.ablation import COLUMNS

RULE = {"baseline": "default", "readings": ["r1", "eta0"], "scale_baseline": "size-default", "scale": ["size-d", "size-f"],
        "method": "cgcivl", "large": 20.0, "none": 10.0}


@pytest.mark.parametrize("effect, cls", [(20.0, "large"), (35.0, "large"), (19.9, "small"), (10.0, "small"),
                                         (9.9, "none"), (-9.9, "none"), (-10.0, "worse")])
def test_effect_classes_at_the_rules_bounds(effect, cls):
    assert S.effect_class(effect, 20.0, 10.0) == cls


def test_an_effect_on_the_bound_is_large_whatever_its_floats_last_digit():
    assert (49 / 3 + 20) - 49 / 3 < 20.0 and S.effect_class((49 / 3 + 20) - 49 / 3, 20.0, 10.0) == "large"
    assert S.effect_class(10.0 - 1e-12, 20.0, 10.0) == "small" and S.effect_class(19.99, 20.0, 10.0) == "small"


def runs(successes: dict) -> tuple[pd.DataFrame, pd.DataFrame]:
    """ablation-style rows and costs from {(method, variant): [success per seed 6, 7, 8, ...]}."""
    rows, costs = [], []
    for (method, variant), values in successes.items():
        for seed, success in zip((6, 7, 8), values):
            keys = {"method": method, "dataset": "d", "variant": variant, "seed": seed}
            rows.append({**keys, **{c: 0.5 for c in COLUMNS}, "success": success})
            costs.append({**keys, "train_steps": 1000, "train_time_s": 3600.0, "eval_time_s": 60.0,
                          "train_steps_per_s": 100.0})
    return pd.DataFrame(rows), pd.DataFrame(costs)


BASE = {("cgcivl", "default"): [30, 30, 30], ("cgcivl", "size-default"): [20, 30, 40], ("qrl", "default"): [60, 60, 60],
        ("qrl", "size-default"): [40, 40, 40], ("qrl", "size-d"): [90, 90, 90]}


def planned(successes: dict) -> list[tuple[str, str, int]]:
    """The (method, dataset, variant, seed) runs of `runs`' cells, as the config would plan them."""
    return sorted((m, "d", v, s) for (m, v), values in successes.items() for s in (6, 7, 8)[:len(values)])


def read(successes):
    r, c = runs({**BASE, **successes})
    cells = S.cell_table(r, c, RULE)
    return cells, S.outcome(cells, RULE, planned({**BASE, **successes}))


def test_effects_are_read_against_the_cells_baseline_on_the_same_seeds():
    cells, _ = read({("cgcivl", "r1"): [40, 50, 60], ("cgcivl", "eta0"): [30, 30, 30], ("cgcivl", "size-d"): [50, 60, 70],
                     ("cgcivl", "size-f"): [45]})
    effect = cells.set_index(["method", "variant"])
    assert effect.loc[("cgcivl", "r1"), "effect"] == pytest.approx(20.0)  # 50 - A's 30
    assert effect.loc[("cgcivl", "size-d"), "effect"] == pytest.approx(30.0)  # 60 - size-default's 30
    assert effect.loc[("cgcivl", "size-f"), "effect"] == pytest.approx(25.0)  # seed 6 only: 45 - 20
    assert effect.loc[("qrl", "size-d"), "effect"] == pytest.approx(50.0)  # QRL's own 75k cell
    assert pd.isna(effect.loc[("qrl", "default")].get("effect"))  # QRL beside A: no effect of its own
    assert effect.loc[("cgcivl", "r1"), "success std"] == pytest.approx(8.16497, rel=1e-5)  # ddof 0


@pytest.mark.parametrize("reading, scale, verdict", [
    ([55, 55, 55], [30, 30, 30], "reading"), ([30, 30, 30], [60, 60, 60], "scale"),
    ([55, 55, 55], [60, 60, 60], "both"), ([45, 45, 45], [45, 45, 45], "neither")])
def test_the_outcome_follows_the_declared_rule(reading, scale, verdict):
    _, (got, missing) = read({("cgcivl", "r1"): reading, ("cgcivl", "eta0"): [30, 30, 30], ("cgcivl", "size-d"): scale,
                              ("cgcivl", "size-f"): [20]})
    assert (got, missing) == (verdict, [])


def test_the_outcome_waits_for_every_cell_the_rule_reads():
    r, c = runs({**BASE, ("cgcivl", "r1"): [90, 90, 90]})
    cells = S.cell_table(r, c, RULE)
    plan = planned({**BASE, **{("cgcivl", v): [0, 0, 0] for v in ("r1", "eta0", "size-d")}})
    got, missing = S.outcome(cells, RULE, plan)
    assert got == "pending" and missing == ["cgcivl eta0", "cgcivl size-d"]
    r1_on_two = r[~((r.variant == "r1") & (r.seed == 8))], c[~((c.variant == "r1") & (c.seed == 8))]
    got, missing = S.outcome(S.cell_table(*r1_on_two, RULE), RULE, plan)  # a restricted render: seeds 6 and 7 only
    assert got == "pending" and missing == ["cgcivl r1 (seeds 6 7 of 6 7 8)", "cgcivl eta0", "cgcivl size-d"]
    r, c = runs({**BASE, ("cgcivl", "r1"): [90, 90, 90]})
    r, c = r[~((r.variant == "default") & (r.seed == 8))], c[~((c.variant == "default") & (c.seed == 8))]
    cells = S.cell_table(r, c, RULE)  # A lacks seed 8: r1's effect cannot be read yet
    assert cells.set_index(["method", "variant"]).loc[("cgcivl", "r1"), "class"] == "pending"


def test_the_rendered_screen_states_the_rule_and_the_outcome(tmp_path):
    cells_run = {**BASE, ("cgcivl", "r1"): [55, 55, 55], ("cgcivl", "eta0"): [30, 30, 30],
                 ("cgcivl", "size-d"): [30, 30, 30], ("cgcivl", "size-f"): [20]}
    r, c = runs(cells_run)
    cells, verdict = S.write_screen(r, c, RULE, planned(cells_run), tmp_path / "screen", "t", "a", {}, 2)
    text = (tmp_path / "screen.md").read_text()
    assert verdict == "reading" and "**The gap is reading**" in text and "+25.0 vs default" in text and "large" in text
    assert "success (%, the mean of each run's last 2 evaluations)" in text
    S.write_screen(r, c, RULE, planned(cells_run), tmp_path / "one", "t", "a", {}, 1)
    assert "success (%, each run's last evaluation)" in (tmp_path / "one.md").read_text()
    assert pd.read_csv(tmp_path / "screen.csv").outcome.eq("reading").all()


CONFIRM = {"readings": ["r2"], "need": 4}  # with the screen's rule: baseline default, method cgcivl
ROWS_PLANNED = [("cgcivl", f"row{i}", v, s) for i in range(5) for v in ("default", "r2") for s in (6, 7, 8)]


def confirm(per_row: dict) -> tuple[pd.DataFrame, dict]:
    """The confirmation's table and verdicts from {dataset: (reading's successes, A's successes)}."""
    rows, costs = [], []
    for dataset, (reading, base) in per_row.items():
        r, c = runs({("cgcivl", "r2"): reading, ("cgcivl", "default"): base})
        rows.append(r.assign(dataset=dataset)), costs.append(c.assign(dataset=dataset))
    cells = S.cell_table(pd.concat(rows), pd.concat(costs), {"method": "cgcivl", "readings": [], "scale": []})
    table = S.confirmation_table(cells, {**RULE, **CONFIRM}, [f"row{i}" for i in range(5)], ROWS_PLANNED)
    return table, S.confirmation_verdicts(table, CONFIRM["need"])


ABOVE = ([50, 60, 70], [30, 30, 30])  # +30 against the larger std, 8.16: above by more


def test_a_reading_reproduces_on_four_rows_above_by_more_than_the_larger_std():
    # row3: +8 with stds 0 (the reading's) and 8.16 (A's): the larger decides, so it does not pass
    table, verdicts = confirm({"row0": ABOVE, "row1": ABOVE, "row2": ABOVE, "row3": ([38, 38, 38], [20, 30, 40]),
                               "row4": ABOVE})
    assert list(table.above) == [True, True, True, False, True]
    assert table.margin.iloc[3] == pytest.approx(8.16497, rel=1e-5)
    assert verdicts == {"r2": "reproduces"}


def test_a_difference_no_larger_than_the_margin_does_not_pass_and_three_rows_do_not_reproduce():
    table, verdicts = confirm({"row0": ABOVE, "row1": ABOVE, "row2": ABOVE,
                               "row3": ([30, 30, 30], [30, 30, 30]),  # +0 with margin 0: not above
                               "row4": ([30, 30, 30], [40, 40, 40])})  # worse
    assert list(table.above) == [True, True, True, False, False]
    assert verdicts == {"r2": "does not reproduce"}


def test_a_confirmation_is_pending_while_rows_that_could_decide_it_have_no_runs():
    table, verdicts = confirm({"row0": ABOVE, "row1": ABOVE, "row2": ABOVE})
    assert table.above.isna().sum() == 2 and verdicts == {"r2": "pending"}
    _, verdicts = confirm({"row0": ([30] * 3, [30] * 3), "row1": ([30] * 3, [30] * 3)})
    assert verdicts == {"r2": "does not reproduce"}  # two rows fail: four of five can no longer pass
    table, verdicts = confirm({"row0": ABOVE, "row1": ABOVE, "row2": ABOVE, "row3": ([90, 90], [0, 0, 0]),
                               "row4": ABOVE})  # row3's reading on two of the planned seeds (a restricted render)
    assert table.above.isna().tolist() == [False, False, False, True, False] and verdicts == {"r2": "reproduces"}
    assert table.seeds.iloc[3] == "6 7 and 6 7 8 of 6 7 8"
    _, verdicts = confirm({"row0": ABOVE, "row1": ABOVE, "row2": ABOVE, "row3": ([90, 90], [0, 0])})
    assert verdicts == {"r2": "pending"}  # three rows pass; row3 is read only on every planned seed


def screen_rows(successes: dict) -> pd.DataFrame:
    """The screen's final successes per run (as `load_finals` gives them) from {variant: [per seed 6, 7, 8]}."""
    return runs({("cgcivl", v): values for v, values in successes.items()})[0][["method", "dataset", "variant", "seed",
                                                                                "success"]]


def test_a_confirmation_refuses_a_reading_that_was_not_large_on_the_screen():
    rule = {**RULE, **CONFIRM, "readings": ["r2", "r1"]}
    screen = screen_rows({"default": [3, 18, 24], "r2": [60, 34, 20], "r1": [20, 30, 40]})
    with pytest.raises(ValueError, match=r"'r1' is 'small' on the screen \(effect \+15.0 against 'default', "
                                         r"seeds \[6, 7, 8\]\), not 'large'"):
        S.screen_classes(screen, rule)
    assert S.screen_classes(screen, {**rule, "readings": ["r2"]}) == {"r2": "+23.0, large"}  # 38 - 15


def test_a_confirmation_reads_the_screens_records_of_its_baseline_and_readings():
    cfg = {"seeds": [6, 7], "screen": {"method": "cgcivl", "baseline": "default"},
           "confirmation": {"screen_records": "paper_figs/s", "screen_dataset": "d", "readings": ["r2"]}}
    assert S.screen_record_paths(cfg) == [f"paper_figs/s/runs/cgcivl/d/{v}/seed{k}.csv"
                                          for v in ("default", "r2") for k in (6, 7)]
    assert S.screen_record_paths({"seeds": [6]}) == []


def test_the_confirmation_renders_every_row_and_the_verdict(tmp_path):
    r, c = [], []
    for i in range(4):
        rows, costs = runs({("cgcivl", "r2"): ABOVE[0], ("cgcivl", "default"): ABOVE[1]})
        r.append(rows.assign(dataset=f"row{i}")), c.append(costs.assign(dataset=f"row{i}"))
    screen = screen_rows({"default": [30, 30, 30], "r2": [60, 60, 60]})
    verdicts = S.write_confirmation(pd.concat(r), pd.concat(c), {**RULE, **CONFIRM}, [f"row{i}" for i in range(5)],
                                    ROWS_PLANNED, screen, tmp_path / "confirmation", "T", "about", {"r2": "R2"}, 2)
    assert verdicts == {"r2": "reproduces"}
    md = (tmp_path / "confirmation.md").read_text()
    assert "## r2: R2 (on the screen: +30.0, large)" in md and "| row4 | no runs yet |" in md
    assert "| row0 | 6 7 8 | 60.0 ± 8.2 | 30.0 ± 0.0 | +30.0 | 8.2 | yes |" in md
    assert "**r2 reproduces**: above by more than the margin on 4 of 5 rows (the rule needs 4)." in md
    assert set(pd.read_csv(tmp_path / "confirmation.csv").verdict) == {"reproduces"}
