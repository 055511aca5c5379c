"""The exact small problem of CGCIVL's mechanism (cgcivl.analysis.exact): its truth, expectile TD's exact
fixed point on it, and Section 4's claims checked on today's CGCIVL and its ablations."""
import numpy as np
import pandas as pd
import pytest

from cgcivl.analysis import exact as E


def test_truth_classes_and_distances():
    dist = E.shortest_paths()
    assert dist[0, 13] == 7 and dist[8, 7] == 6  # stitched at the junction 3: 0-1-2-3-10-11-12-13
    assert np.isinf(dist[4, 10]) and np.isinf(dist[14, 0]) and np.isinf(dist[0, 14])
    pairs = E.truth()
    counts = pairs.pair_class.value_counts().to_dict()
    # A: 8 states with 28 later pairs; B: 7 states, 21; island: 5 source states, 10; cross: 3 x 4 + 2 x 4
    assert counts == {"in_trajectory": 59, "cross": 20, "island": 80, "unconnected": 183}
    assert 19 not in set(pairs.goal) and 19 not in set(pairs.source)  # never a row's state
    cross = pairs[pairs.pair_class == "cross"]
    np.testing.assert_allclose(cross.v_true, -(1 - E.GAMMA ** cross.hops) / (1 - E.GAMMA))
    assert (pairs[pairs.pair_class.isin(["island", "unconnected"])].v_true == E.FLOOR).all()


def test_goal_weights_are_the_samplers_mixture():
    hit, miss = E.goal_weights(0.2, 0.4, 0.4, copies=10)
    np.testing.assert_allclose((hit + miss).sum(1), 1.0, atol=1e-9)
    rows = E._rows()
    a0, a_last = rows.index((0, 1, "A", 0)), rows.index((7, 7, "A", 8))
    # from A's first row: itself 0.2 + its share of the random goals (1/22 of the rows' states, 1/220 the row
    # itself); state 1 is one step ahead (geometric offset 1, probability 1 - gamma)
    assert hit[a0, 0] == pytest.approx(0.2 + 0.4 / 220) and miss[a0, 0] == pytest.approx(0.4 / 22 - 0.4 / 220)
    assert miss[a0, 1] == pytest.approx(0.4 * 0.1 + 0.4 / 22) and hit[a0, 1] == 0.0
    assert miss[a0, 10] == pytest.approx(0.4 / 22)  # B's states only as random goals
    # the trajectory's last source row: every future goal is clipped onto the row itself, a hit
    assert hit[a_last, 7] == pytest.approx(0.2 + 0.4 + 0.4 / 220)


@pytest.fixture(scope="module")
def exact_td():
    hp = E.problem_hp("cgcivl")
    return hp, E.td_fixed_point(hp["value_p_curgoal"], hp["value_p_trajgoal"], hp["value_p_randomgoal"], hp["expectile"])


def test_exact_td_underestimates_cross_pairs_and_overestimates_the_island(exact_td):
    """The premise of Section 3, exactly: the junction's expectile under-estimates what lies beyond it (the
    cross pairs most, since only random goals pair them with the junction), and the island bootstraps from
    a state with no data."""
    hp, values = exact_td
    pairs = E.truth()
    pairs["V"] = values[pairs.source, pairs.goal]
    err = E.class_errors(pairs, ["V"]).set_index("pair_class").error_mean
    assert err["cross"] < -0.5 and err["cross"] < err["in_trajectory"] - 0.2
    assert err["island"] > 5.0
    assert abs(err["unconnected"]) < 1e-3  # the sinks teach TD the floor
    # success is the goal *row* (cgcivl.sampling): a same-state goal at another row bootstraps, so V(s, s) is
    # learned a little below 0 and the one-step value follows it
    assert all(-1.0 < values[s, s] < 0.0 for s in (0, 1, 4, 10))
    assert values[0, 1] == pytest.approx(-1.0 + E.GAMMA * values[1, 1], abs=1e-6)


def test_the_junctions_error_is_the_expectiles(exact_td):
    """With tau -> 1 the expectile is the best successor's target: cross pairs exact, the island as before."""
    hp, _ = exact_td
    values = E.td_fixed_point(hp["value_p_curgoal"], hp["value_p_trajgoal"], hp["value_p_randomgoal"], 0.999)
    pairs = E.truth()
    pairs["V"] = values[pairs.source, pairs.goal]
    err = E.class_errors(pairs, ["V"]).set_index("pair_class").error_mean
    assert abs(err["cross"]) < 0.05 and abs(err["in_trajectory"]) < 0.05 and err["island"] > 5.0


ABLATIONS = ("td_alone", "penalty_on_v", "quasimetric_no_penalty", "cgcivl")


@pytest.fixture(scope="module")
def measured():
    """The 2 x 2 of theta_d and the penalty at the paper's eta, trained on the problem (seed 0)."""
    return E.measure({k: E.VARIANTS[k] for k in ABLATIONS}, steps=6000, seeds=(0,))


def errors(measured, variant, value="V_theta_v") -> pd.Series:
    return measured[(measured.variant == variant) & (measured.value == value)].set_index("pair_class").error_mean


def test_trained_td_alone_has_the_exact_problems_errors(measured):
    err = errors(measured, "td_alone")
    assert err["island"] > 1.0 and err["cross"] < -0.3


def test_the_quasimetric_lifts_cross_pairs_without_the_penalty(measured):
    """Prop. 4.4's mechanism in isolation: theta_d (no penalty) values cross pairs above TD alone."""
    assert errors(measured, "quasimetric_no_penalty", "V_theta_d")["cross"] > errors(measured, "td_alone")["cross"] + 0.5


@pytest.mark.parametrize("claim", ["in_trajectory", "alignment", "floor",
                                   pytest.param("island", marks=pytest.mark.xfail(
                                       reason="at the paper's eta (0.01) the penalty leaves V_v's island error above "
                                              "half of TD alone's (exact_problem.md)")),
                                   pytest.param("lift", marks=pytest.mark.xfail(
                                       reason="with the penalty on, theta_d values cross pairs below the same penalty "
                                              "without it (exact_problem.md)"))])
def test_section4_claims_on_todays_cgcivl(measured, claim):
    verdict = E.claims(measured).set_index(["variant", "claim"])
    assert verdict.loc[("cgcivl", claim), "holds"], verdict.loc["cgcivl"].to_string()


def synthetic_table(cross_d: float, cross_d_abs: float) -> pd.DataFrame:
    """A `measure`-shaped table of td_alone, penalty_on_v (cross error -2.0, |error| 2.0) and cgcivl, whose
    V_theta_d has the given cross error and |error| (every other entry 0)."""
    rows = []
    for variant, values in (("td_alone", ["V_theta_v"]), ("penalty_on_v", ["V_theta_v"]),
                            ("cgcivl", ["V_theta_v", "V_theta_d", "|V_v - V_d|"])):
        for value in values:
            for k in (*E.CLASSES, "min_value"):
                err, abs_err = 0.0, 0.0
                if variant == "penalty_on_v" and k == "cross":
                    err, abs_err = -2.0, 2.0
                if variant == "cgcivl" and value == "V_theta_d" and k == "cross":
                    err, abs_err = cross_d, cross_d_abs
                rows.append({"variant": variant, "seed": 0, "value": value, "pair_class": k, "error_mean": err,
                             "abs_error_mean": abs_err})
    return pd.DataFrame(rows)


@pytest.mark.parametrize("cross_d, cross_d_abs, holds", [
    (-1.0, 1.0, True),    # nearer the truth than the same penalty without theta_d, by more than the tolerance
    (3.0, 3.0, False),    # over-estimated: the signed error is "above" the baseline's, but no nearer the truth
    (-1.9, 1.9, False)])  # nearer by less than the tolerance
def test_the_lift_is_judged_on_the_cross_pairs_absolute_error(cross_d, cross_d_abs, holds):
    verdict = E.claims(synthetic_table(cross_d, cross_d_abs)).set_index(["variant", "claim"])
    assert verdict.loc[("cgcivl", "lift"), "holds"] == holds


def test_the_readings_of_a_config_are_checked_by_name():
    E.check_variants(["td_alone", "r3_convex"])
    with pytest.raises(ValueError, match=r"\['r9'\] unknown; allowed"):
        E.check_variants(["td_alone", "r9"])
    with pytest.raises(ValueError, match="lack 'td_alone'"):
        E.check_variants(["cgcivl"])
    assert set(E.SAME_PENALTY_WITHOUT_QD) | set(E.SAME_PENALTY_WITHOUT_QD.values()) <= set(E.VARIANTS)
