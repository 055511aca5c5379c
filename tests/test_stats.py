"""The aggregate statistics (cgcivl.report.stats): by hand, and against rliable where it can be imported."""
import numpy as np
import pytest

from cgcivl.report.stats import iqm, probability_of_improvement, score_distribution, stratified_bootstrap_ci


def test_iqm_and_stratified_bootstrap_by_hand():
    from cgcivl.report.stats import iqm, stratified_bootstrap_ci

    assert iqm([1, 2, 3, 4, 5, 6, 7, 8]) == pytest.approx(4.5)  # drops 1, 2 and 7, 8
    assert iqm([10, 0, 30, 20]) == pytest.approx(15.0)  # drops 0 and 30
    assert iqm([3, 1, 2]) == pytest.approx(2.0)  # int(0.75) = 0 dropped: the mean
    # Strata constant within: every stratified resample is the same multiset, so the interval is a point.
    lo, hi = stratified_bootstrap_ci([[0.0] * 4, [100.0] * 4], reps=200)
    assert lo == hi == pytest.approx(iqm([0.0] * 4 + [100.0] * 4))
    # A spread stratum gives a proper interval around its IQM, wider for fewer runs.
    rng = np.random.default_rng(1)
    few, many = rng.normal(50, 10, 5), rng.normal(50, 10, 80)
    lo5, hi5 = stratified_bootstrap_ci([few], reps=500)
    lo80, hi80 = stratified_bootstrap_ci([many], reps=500)
    assert lo5 < iqm(few) < hi5 and lo80 < iqm(many) < hi80
    assert hi80 - lo80 < hi5 - lo5


def test_probability_of_improvement_by_hand():
    # One task: X's 3 beats both 2s, its 1 beats neither: 2 of 4 pairs.
    assert probability_of_improvement([[1, 3]], [[2, 2]])[0] == pytest.approx(0.5)
    # Ties count one half; identical samples give exactly 0.5.
    assert probability_of_improvement([[2]], [[2]])[0] == pytest.approx(0.5)
    assert probability_of_improvement([[0, 40, 100]], [[0, 40, 100]])[0] == pytest.approx(0.5)
    # Tasks are averaged, each over its own pairs, so tasks may have different numbers of runs:
    # task 1, 10 and 20 both beat 0 and 0 (1.0); task 2, 0 loses to 5 (0.0); task 3, 7 vs 3, 7, 9 (1/3 + 1/6).
    point, lo, hi = probability_of_improvement([[10, 20], [0], [7]], [[0, 0], [5], [3, 7, 9]])
    assert point == pytest.approx((1.0 + 0.0 + 0.5) / 3)
    assert lo <= point <= hi


def test_probability_of_improvement_interval():
    # Every run of X above every run of Y: every resample says 1.
    assert probability_of_improvement([[50, 60]] * 3, [[0, 10]] * 3, reps=300) == (1.0, 1.0, 1.0)
    # Overlapping samples: a proper interval around the point, narrower with more runs.
    few = probability_of_improvement([[0.5, 1.5, 2.5]], [[0, 1, 2]], reps=1000)  # 6 of 9 pairs
    assert few[0] == pytest.approx(6 / 9)
    rng = np.random.default_rng(0)
    many = probability_of_improvement([rng.normal(0.5, 1, 60)], [rng.normal(0, 1, 60)], reps=1000)
    assert few[1] < few[0] < few[2] and many[1] < many[0] < many[2]
    assert many[2] - many[1] < few[2] - few[1]
    with pytest.raises(ValueError, match="same tasks"):
        probability_of_improvement([[1], [2]], [[1]])
    with pytest.raises(ValueError, match="no empty stratum"):
        probability_of_improvement([[1], []], [[1], [2]])


def test_score_distribution_by_hand():
    profile, lo, hi = score_distribution([[0, 50], [100]], taus=[-1, 0, 49, 50, 100], reps=500)
    np.testing.assert_allclose(profile, [1, 2 / 3, 2 / 3, 1 / 3, 0])  # strictly above tau, pooled runs
    assert (lo <= profile).all() and (profile <= hi).all()
    assert lo[0] == hi[0] == 1 and lo[-1] == hi[-1] == 0
    # Strata constant within: every resample is the same, so the interval is the point.
    profile, lo, hi = score_distribution([[20, 20], [80, 80]], taus=[10, 50, 90], reps=200)
    np.testing.assert_allclose(profile, [1, 0.5, 0])
    np.testing.assert_allclose(lo, profile) and np.testing.assert_allclose(hi, profile)


def test_same_statistics_as_rliable():
    """rliable 1.2.0 does not import under the locked pandas 3.1 (via arch 7.2), so in the locked environment
    this skips; run it where rliable imports (e.g. a venv with pandas < 3) to check the definitions."""
    try:
        from rliable import library, metrics
    except Exception as exc:  # noqa: BLE001 - an ImportError or arch's TypeError under pandas 3
        pytest.skip(f"rliable cannot be imported here ({type(exc).__name__}: {exc})")
    rng = np.random.default_rng(7)
    x = rng.uniform(0, 100, (5, 6)).round()  # (runs, tasks), rounded so that ties occur
    y = rng.uniform(0, 100, (5, 6)).round()
    # Both draw their own resamples, so intervals agree within Monte Carlo error (4000 resamples) plus, for
    # the profile, one step of its grid of attainable values (1/30 with 30 runs).
    reps, tol = 4000, 2.5

    assert iqm(x) == pytest.approx(metrics.aggregate_iqm(x))
    np.random.seed(0)
    _, theirs = library.get_interval_estimates({"x": x}, lambda s: np.array([metrics.aggregate_iqm(s)]), reps=reps)
    ours = stratified_bootstrap_ci(list(x.T), reps=reps)
    np.testing.assert_allclose(ours, np.ravel(theirs["x"]), atol=tol)

    point, lo, hi = probability_of_improvement(list(x.T), list(y.T), reps=reps)
    assert point == pytest.approx(metrics.probability_of_improvement(x, y))
    np.random.seed(0)
    _, theirs = library.get_interval_estimates({"xy": (x, y)}, metrics.probability_of_improvement, reps=reps)
    np.testing.assert_allclose([lo, hi], np.ravel(theirs["xy"]), atol=0.03)

    taus = np.linspace(0, 100, 11)
    profile, lo, hi = score_distribution(list(x.T), taus, reps=reps)
    np.random.seed(0)
    their_profile, their_ci = library.create_performance_profile({"x": x}, taus, reps=reps)
    np.testing.assert_allclose(profile, their_profile["x"])
    np.testing.assert_allclose(np.stack([lo, hi]), their_ci["x"], atol=1 / 30 + 1e-9)
