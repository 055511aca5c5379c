"""CGCIVL: Eq. 11-15 on hand-computed batches, the quasimetric after training, the ablation variants and
the Section 3 value analysis on a handmade dataset with known answers."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cgcivl import config as C
from cgcivl import sampling
from cgcivl.agents import batch_spec, make_agent
from cgcivl.agents.cgcivl import distance_to_value, distillation_loss, penalty_phi, value_diagnostics
from cgcivl.agents.hiql import SubgoalRepValue
from cgcivl.agents.policies import awr_regression
from cgcivl.analysis.pairs import analyse
from conftest import REPO, chain_dataset, segments_dataset, small_hp, train


# --- Eq. 12, 13 and the open choices, hand-computed ------------------------------------------------------

def test_penalty_phi_is_increasing_convex_and_matches_formula():
    v = jnp.linspace(-800.0, 50.0, 200)
    phi = np.asarray(penalty_phi(v, "softplus", 100.0, 5.0))
    np.testing.assert_allclose(phi[-1], 100 * np.log1p(np.exp(5 + 0.5)), rtol=1e-5)
    assert (np.diff(phi) > 0).all() and (np.diff(phi, 2) > -1e-4).all()
    np.testing.assert_array_equal(penalty_phi(v, "linear", 100.0, 5.0), v)
    with pytest.raises(ValueError, match="allowed \\['softplus', 'linear', 'convex_distance'\\]"):
        penalty_phi(v, "cubic", 1.0, 0.0)


def test_convex_distance_phi_pushes_far_pairs_harder_up_to_its_cap():
    """'convex_distance' on V = -d: minus (d + d^2 / (2 cap)) up to the cap, constant beyond: the push on d
    (minus the gradient in V) is 1 + d / cap, rising with d, and 0 past the cap."""
    cap = 10.0
    d = jnp.array([0.0, 2.0, 5.0, 10.0, 30.0])
    phi = np.asarray(penalty_phi(-d, "convex_distance", cap, 0.0))
    np.testing.assert_allclose(phi, [0.0, -(2 + 0.2), -(5 + 1.25), -(10 + 5), -(10 + 5)], rtol=1e-6)
    push = np.asarray(jax.vmap(jax.grad(lambda x: penalty_phi(-x, "convex_distance", cap, 0.0)))(d.at[0].set(1e-3)))
    np.testing.assert_allclose(-push[:3], [1.0001, 1.2, 1.5], rtol=1e-6)  # d/dd of -phi: the penalty's push on d
    assert push[-1] == 0.0
    v = jnp.linspace(-9.0, 0.0, 50)  # increasing in V, concave in V (convex in d) below the cap
    phi_v = np.asarray(penalty_phi(v, "convex_distance", cap, 0.0))
    assert (np.diff(phi_v) > 0).all() and (np.diff(phi_v, 2) < 1e-5).all()


def test_distillation_loss_masks_the_band():
    v_target = jnp.array([-1.0, -2.0, -3.0, -4.0])
    v_d = jnp.array([-1.5, -1.0, -3.0, -6.0])  # errors 0.5 (in band), -1.0, 0.0 (in band), 2.0
    loss, masked = distillation_loss(v_target, v_d, 0.0, 1.0)
    assert float(loss) == pytest.approx((1.0 + 4.0) / 4)
    assert float(masked) == pytest.approx(0.5)
    loss, _ = distillation_loss(v_target, v_d, 1.0, 0.0)  # empty band: plain squared error
    assert float(loss) == pytest.approx((0.25 + 1.0 + 0.0 + 4.0) / 4)


class StubRepValue(SubgoalRepValue):
    """phi(s, g) = (|g - s|, goal_rep) and the twin MLP(s, z) = -z_0 (1, 2) - z_1 - mlp: V_v(s, g) =
    -|g - s| (1, 2) minus phi's offset and the MLP's, so the test sees which parameters each value reads
    (the real SubgoalRepValue.forward runs on top)."""
    def __init__(self):
        pass

    def rep(self, rep_params, o, g):
        return jnp.concatenate([jnp.abs(g - o), jnp.broadcast_to(rep_params, o.shape)], axis=-1)

    def mlp_apply(self, mlp_params, o, z):
        return -z[:, 0] * jnp.array([[1.0], [2.0]]) - z[:, 1] - mlp_params


class NoPolicy:
    """A flat policy that reads no values and costs nothing, so total_loss is the value losses only."""
    value_sets = rep_sets = {}

    def loss(self, params, values, batch):
        return 0.0, {}


def stubbed_agent(**hp):
    """CGCIVL (flat, so the stub policy applies) with both value heads replaced by known functions of (s, g)
    (1-d): V_v as StubRepValue and V_d = -2 |g - s| - dist, so every term of Eq. 12 and 13 is computable by
    hand through the agent's own total_loss."""
    agent = make_agent("cgcivl", small_hp("cgcivl", hierarchical=False, **hp), action_dim=1)
    agent.value_net, agent.policy = StubRepValue(), NoPolicy()
    agent.v_theta_d_sets = lambda p, batch, sets, frozen=(): {
        k: -2.0 * jnp.abs(batch[g] - batch[s])[:, 0] - p for k, (s, g) in sets.items()}
    return agent


def losses(agent, batch, goal_rep=0.0, mlp=0.0, target_mlp=0.0):
    """(total loss, info) of the stubbed agent with the given offsets."""
    params = {"goal_rep": goal_rep, "value": mlp, "dist": 0.0}
    loss, info = agent.total_loss(params, {"value": target_mlp}, batch, jax.random.PRNGKey(0))
    return float(loss), {k: float(v) for k, v in info.items()}


def hand_batch(**columns):
    batch = {k: jnp.array(v)[:, None] for k, v in columns.items() if k not in ("rewards", "masks")}
    batch["rewards"], batch["masks"] = jnp.array(columns["rewards"]), jnp.array(columns["masks"])
    return batch


TWO_ROWS = dict(observations=[0.0, 1.0], next_observations=[1.0, 2.0], value_goals=[1.0, 1.0],
                random_goals=[3.0, 0.0], distill_goals=[2.0, 1.0], rewards=[-1.0, 0.0], masks=[1.0, 0.0])


def test_eq12_and_eq13_on_a_hand_computed_batch():
    agent = stubbed_agent(rho=0.5, eta=0.1, penalty_phi="linear", distill_mask_low=0.0, distill_mask_high=0.0,
                          discount=0.5, expectile=0.5)
    loss, info = losses(agent, hand_batch(**TWO_ROWS))
    # theta_v (Eq. 13), offsets 0 online and target: V_v(s, g) = -|g - s| * (1, 2) per member.
    # TD: member i: q = r + 0.5 m V_i(s', g) = (-1 + 0, 0) for both members (s' = g on row 0), v_i(s, g) =
    # (-1, 0) * (1, 2) -> diffs (0, 0) and (1, 0); expectile 0.5 weighs all by 0.5: 0 + 0.5 * 0.5 = 0.25.
    # Align: V_v(s, g') = (-3, -1) * (1, 2), V_d(s, g') = (-6, -2): (9 + 1) / 2 + (0 + 0) / 2 = 5, times rho.
    assert info["td_loss"] == pytest.approx(0.25)
    assert info["align_loss"] == pytest.approx(0.5 * 5.0)
    assert info["v_random_goal"] == pytest.approx((-3 - 1 - 6 - 2) / 4)
    # theta_d (Eq. 12): target mean_i V_v(s, g_d) = (-2, 0) * 1.5 = (-3, 0), V_d = (-4, 0): errors (1, 0);
    # an empty-width band [0, 0] masks the exact pair: distill = (1 + 0) / 2 with half masked. Penalty,
    # phi linear: eta * mean V_d(s, g') = 0.1 * (-6 - 2) / 2 = -0.4.
    assert info["distill_loss"] == pytest.approx(0.5)
    assert info["distill_masked"] == pytest.approx(0.5)
    assert info["penalty_loss"] == pytest.approx(-0.4)
    assert info["vd_random_goal"] == pytest.approx(-4.0)
    assert loss == pytest.approx(0.25 + 2.5 + 0.5 - 0.4)


def test_constrained_distillation_on_a_hand_computed_batch():
    """`distill_form: constrained`: Eq. 12's distillation as the constraint E[relu(V_v - V_d)^2] <= eps, held
    by lambda = exp(log_lambda); the penalty and Eq. 13 as before."""
    agent = stubbed_agent(rho=0.5, eta=0.1, penalty_phi="linear", distill_form="constrained", distill_eps=0.1,
                          discount=0.5, expectile=0.5)
    params = {"goal_rep": 0.0, "value": 0.0, "dist": 0.0, "log_lambda": {"value": jnp.log(2.0)}}
    batch = hand_batch(**TWO_ROWS)
    loss, info = agent.total_loss(params, {"value": 0.0}, batch, jax.random.PRNGKey(0))
    # distillation pairs: V_v = (-3, 0), V_d = (-4, 0): relu(V_v - V_d)^2 = (1, 0), violation 0.5. With
    # lambda 2: primal 2 * 0.5 = 1, dual 2 * (0.1 - 0.5) = -0.8; penalty and Eq. 13 as in the test above.
    assert float(info["distill_loss"]) == pytest.approx(0.5) and float(info["lambda"]) == pytest.approx(2.0)
    assert float(loss) == pytest.approx(0.25 + 2.5 + 1.0 - 0.8 - 0.4, rel=1e-6)
    # lambda rises while the constraint is violated (d loss / d log_lambda = lambda (eps - violation) < 0),
    # and V_d above V_v is not pulled down: only the penalty moves it then
    grads = jax.grad(lambda p: agent.total_loss(p, {"value": 0.0}, batch, jax.random.PRNGKey(0))[0])(params)
    assert float(grads["log_lambda"]["value"]) == pytest.approx(2.0 * (0.1 - 0.5), rel=1e-6)
    below = {**params, "dist": -2.0}  # V_d = 2 - 2 |g - s| >= V_v on both pairs: no violation
    _, info = agent.total_loss(below, {"value": 0.0}, batch, jax.random.PRNGKey(0))
    assert float(info["distill_loss"]) == 0.0


def test_split_by_trajectory_distils_in_trajectory_pairs_and_aligns_cross_ones():
    """`split_by_trajectory`: the distillation on the distillation pairs flagged in-trajectory only, the
    alignment on the random pairs not flagged only."""
    agent = stubbed_agent(rho=0.5, eta=0.1, penalty_phi="linear", distill_mask_low=0.0, distill_mask_high=0.0,
                          discount=0.5, expectile=0.5, split_by_trajectory=True)
    batch = hand_batch(**TWO_ROWS)
    batch["distill_goal_in_trajectory"] = jnp.array([True, False])
    batch["random_goal_in_trajectory"] = jnp.array([True, False])
    _, info = losses(agent, batch)
    # distillation: row 0 only, error 1 -> 1; alignment: row 1 only: members (-1 + 2)^2 = 1 and (-2 + 2)^2 = 0
    assert info["distill_loss"] == pytest.approx(1.0)
    assert info["align_loss"] == pytest.approx(0.5 * 1.0)
    batch["random_goal_in_trajectory"] = jnp.array([True, True])  # no cross pair: no alignment
    assert losses(agent, batch)[1]["align_loss"] == 0.0


def test_regression_is_the_recorded_form_and_keeps_the_recorded_config_hash():
    """The two distillation keys at their recorded values leave a cell's config hash as it was before they
    existed (the committed records of CGCIVL's runs carry it); another value changes it."""
    cfg = C.load(REPO / "config" / "config.yaml")
    hp = C.resolve(cfg, C.Cell("cgcivl", "pointmaze-large-stitch-v0", "default", 0))
    assert {k: hp[k] for k in C.ADDED_KEYS} == {"distill_form": "regression", "distill_eps": 0.1, "split_by_trajectory": False,
                                                "td_bootstrap": "target"}
    before = {k: v for k, v in hp.items() if k not in C.ADDED_KEYS}
    assert C.config_hash(hp) == C.digest(before)
    assert C.config_hash({**hp, "distill_form": "constrained"}) != C.config_hash(hp)
    assert C.config_hash({**hp, "distill_eps": 0.2}) != C.config_hash(hp)
    assert C.config_hash({**hp, "split_by_trajectory": True}) != C.config_hash(hp)
    assert C.config_hash({**hp, "td_bootstrap": "theta_d"}) != C.config_hash(hp)
    with pytest.raises(ValueError, match="distill_form 'hard': allowed"):
        make_agent("cgcivl", {**hp, "distill_form": "hard"}, action_dim=2)
    # a config can choose the readings, and only CGCIVL's records gain the keys
    cfg = C.load(REPO / "config" / "config.yaml")
    cfg["overrides"]["cgcivl"] = {"distill_form": "constrained", "split_by_trajectory": True}
    hp = C.resolve(C.load(cfg), C.Cell("cgcivl", "pointmaze-large-stitch-v0", "default", 0))
    assert (hp["distill_form"], hp["split_by_trajectory"]) == ("constrained", True)
    assert C.with_added_keys({"lr": 1.0}, "hiql") == {"lr": 1.0}
    assert C.with_added_keys({"lr": 1.0}, "cgcivl") == {**C.ADDED_KEYS, "lr": 1.0}


def test_td_targets_read_the_online_phi():
    """Eq. 11's targets: the target MLP on the *online* phi. With the stub, phi's parameter and the MLPs'
    are offsets on every value: phi's offset o moves the online value and the targets alike, the online
    MLP's m only the online value, the target MLP's only the targets."""
    agent = stubbed_agent(discount=0.5, expectile=0.5, rho=0.0)
    batch = hand_batch(observations=[0.0], next_observations=[1.0], value_goals=[3.0], random_goals=[3.0],
                       distill_goals=[3.0], rewards=[-1.0], masks=[1.0])
    # V_i(s'=1, g=3) = -2 c_i - o - t, V_i(s=0, g=3) = -3 c_i - o - m, c = (1, 2): q - v = -1 + 0.5 (-2 c - o - t)
    # + 3 c + o + m = -1 + 2 c + o / 2 - t / 2 + m; expectile 0.5 weighs each by 0.5.
    for o, m, t in [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]:
        expected = sum(0.5 * (-1 + 2 * c + o / 2 - t / 2 + m) ** 2 for c in (1.0, 2.0))
        assert losses(agent, batch, goal_rep=o, mlp=m, target_mlp=t)[1]["td_loss"] == pytest.approx(expected)


def test_td_bootstrapped_from_theta_d_regresses_onto_v_d():
    """`td_bootstrap: theta_d`: both twins regress onto r + gamma m V_d(s', g) (no gradient into theta_d), so
    theta_d's offset moves the TD loss and the target MLP's does not."""
    agent = stubbed_agent(discount=0.5, expectile=0.5, rho=0.0, eta=0.0, td_bootstrap="theta_d")
    batch = hand_batch(**TWO_ROWS)
    # V_d(s', g) = -2 |g - s'| - p: row 0 s' = 1 = g -> -p, q = -1 - p / 2; row 1 mask 0 -> q = 0.
    # V_v(s, g) = -|g - s| (1, 2): row 0 (-1, -2), row 1 (0, 0); expectile 0.5 weighs each by 0.5.
    for p, t in [(0.0, 0.0), (1.0, 0.0), (1.0, 5.0)]:
        params = {"goal_rep": 0.0, "value": 0.0, "dist": p}
        _, info = agent.total_loss(params, {"value": t}, batch, jax.random.PRNGKey(0))
        expected = sum(0.5 * (-1 - p / 2 + c) ** 2 / 2 for c in (1.0, 2.0))
        assert float(info["td_loss"]) == pytest.approx(expected)
    td_grad = jax.grad(lambda q: agent.total_loss(q, {"value": 0.0}, batch, jax.random.PRNGKey(0))[1]["td_loss"])(
        {"goal_rep": 0.0, "value": 0.0, "dist": 0.0})
    assert float(td_grad["dist"]) == 0.0 and float(td_grad["value"]) != 0.0
    with pytest.raises(ValueError, match="td_bootstrap 'theta_d' needs quasimetric_distillation"):
        make_agent("cgcivl", small_hp("cgcivl", td_bootstrap="theta_d", quasimetric_distillation=False), action_dim=1)


def test_value_diagnostics_by_goal_set():
    v_v = {"td": jnp.array([-10.0, -101.0]), "random": jnp.array([-50.0, -120.0])}
    v_d = {"td": jnp.array([-10.5, -99.0]), "random": jnp.array([-40.0, -130.0])}
    out = {k: float(v) for k, v in value_diagnostics(v_v, v_d, -100.0, 0.0, 1.0).items()}
    assert out == pytest.approx({"vv_below_floor_td": 0.5, "vv_below_floor_random": 0.5, "gap_td": (0.5 - 2) / 2,
                                 "gap_random": 0.0, "in_band_td": 0.5, "in_band_random": 0.0,
                                 "vd_below_floor_td": 0.0, "vd_below_floor_random": 0.5})


def test_discounted_dist_value_is_bounded_and_a_quasimetric_value():
    d = jnp.array([0.0, 1.0, 10.0, 1e4])
    v = np.asarray(distance_to_value(d, "discounted", 0.99))
    np.testing.assert_allclose(v[:3], [0.0, -1.0, -(1 - 0.99**10) / 0.01], rtol=1e-5)
    assert v[-1] >= -100.0 and v[-1] == pytest.approx(-100.0)
    # -V(d) is subadditive, so the triangle inequality of d carries over to -V
    a, b = np.meshgrid(np.linspace(0, 500, 51), np.linspace(0, 500, 51))
    f = lambda x: -np.asarray(distance_to_value(jnp.asarray(x), "discounted", 0.99))  # noqa: E731
    assert (f(a + b) <= f(a) + f(b) + 1e-4).all()
    np.testing.assert_array_equal(distance_to_value(d, "neg_distance", 0.99), -d)
    with pytest.raises(ValueError, match="allowed"):
        distance_to_value(d, "log", 0.99)


def test_noqd_penalises_v_theta_v_directly():
    agent = stubbed_agent(eta=0.1, penalty_phi="linear", quasimetric_distillation=False, discount=0.5,
                          expectile=0.5)
    loss, info = losses(agent, hand_batch(**{k: v for k, v in TWO_ROWS.items() if k != "distill_goals"}))
    # Penalty: eta * sum_i mean_b V_i(s, g') = 0.1 * ((-3 - 1) / 2 + (-6 - 2) / 2) = -0.6
    assert info["penalty_loss"] == pytest.approx(-0.6)
    assert "align_loss" not in info and "distill_loss" not in info
    assert loss == pytest.approx(0.25 - 0.6)
    assert [name for name, _ in agent.extra_goals] == ["random"]


class FixedActor:
    """An actor net whose output is known: mean 0, log_std 0."""
    @staticmethod
    def apply(params, obs, inputs):
        return jnp.zeros((obs.shape[0], 1)), jnp.zeros((obs.shape[0], 1))


def test_eq14_15_awr_regression_hand_computed():
    v_fn = lambda o, g: -(g - o)[:, 0]  # noqa: E731
    obs, nxt, goals = jnp.array([[0.0], [0.0]]), jnp.array([[0.5], [0.1]]), jnp.array([[1.0], [1.0]])
    targets = jnp.array([[1.0], [0.0]])
    loss, adv, log_prob = awr_regression(FixedActor, None, v_fn(nxt, goals), v_fn(obs, goals), obs, goals,
                                         targets, 3.0)
    np.testing.assert_allclose(adv, [0.5, 0.1], rtol=1e-6)
    lp = np.array([-0.5, 0.0]) - 0.5 * np.log(2 * np.pi)
    expected = -np.mean(np.exp(3.0 * np.array([0.5, 0.1])) * lp)
    assert float(loss) == pytest.approx(expected, rel=1e-6)


# --- the trained agent --------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def chain():
    return sampling.from_ogbench(chain_dataset(num_trajectories=20, length=11))


def test_quasimetric_head_satisfies_triangle_inequality_after_training(chain):
    agent, state, metrics = train("cgcivl", 1500, chain, goal_alpha=0.5, subgoal_steps=2)
    assert float(metrics["distill_loss"]) < 5.0
    x = jax.random.uniform(jax.random.PRNGKey(0), (2000, 1))
    y = jax.random.uniform(jax.random.PRNGKey(1), (2000, 1))
    z = jax.random.uniform(jax.random.PRNGKey(2), (2000, 1))
    d = lambda a, b: -np.asarray(agent.v_theta_d(state.params["dist"], a, b))  # noqa: E731
    assert (d(x, z) <= d(x, y) + d(y, z) + 1e-4).all()
    assert (d(x, y) >= 0).all() and np.allclose(d(x, x), 0.0, atol=1e-5)


@pytest.mark.parametrize("variant, params", [("default", {"goal_rep", "value", "dist", "high_actor", "low_actor"}),
                                             ("nohf", {"goal_rep", "value", "dist", "actor"}),
                                             ("noqd", {"goal_rep", "value", "high_actor", "low_actor"})])
def test_variants_build_the_ablated_agent(chain, variant, params):
    cfg = C.load(REPO / "config" / "smoke.yaml")
    cfg["variants"] = [variant]
    hp = C.resolve(cfg, C.Cell("cgcivl", "pointmaze-medium-stitch-v0", variant, 0))
    agent = make_agent("cgcivl", hp, action_dim=1)
    state = agent.init(jax.random.PRNGKey(0), chain.observations[:1], chain.observations[:1])
    assert set(state.params) == params
    state, _ = jax.jit(agent.update)(state, sampling.sample_batch(jax.random.PRNGKey(1), chain, batch_spec(agent)))
    a = agent.act(state.params, chain.observations[:4], chain.observations[4:8], jax.random.PRNGKey(2))
    assert a.shape == (4, 1) and float(jnp.abs(a).max()) <= 1.0


def test_alpha_and_eta_variants_resolve():
    cfg = C.load(REPO / "config" / "smoke.yaml")
    cfg["variants"] = ["default", "alpha0.3_eta0.1", "nohf"]
    cfg = C.load(cfg)
    hp = C.resolve(cfg, C.Cell("cgcivl", "pointmaze-medium-stitch-v0", "alpha0.3_eta0.1", 0))
    assert hp["goal_alpha"] == 0.3 and hp["eta"] == 0.1
    assert hp["value_p_trajgoal"] == pytest.approx(0.8 * 0.3) and hp["value_p_randomgoal"] == pytest.approx(0.8 * 0.7)
    stitch = C.resolve(cfg, C.Cell("cgcivl", "pointmaze-medium-stitch-v0", "default", 0))
    navigate = C.resolve(cfg, C.Cell("cgcivl", "pointmaze-medium-navigate-v0", "default", 0))
    assert stitch["goal_alpha"] == 0.5 and navigate["goal_alpha"] == 0.9  # Appendix C.3
    assert navigate["distill_p_trajgoal"] == pytest.approx(0.8 * 0.8)
    cells = C.cells(cfg)
    assert {c.variant for c in cells if c.method == "gcivl"} == {"default"}  # eta and nohf are CGCIVL's
    assert {c.variant for c in cells if c.method == "cgcivl"} == {"default", "alpha0.3_eta0.1", "nohf"}


@pytest.mark.parametrize("variant, message", [("alpha1.5", "alpha=1.5 outside [0, 1]"),
                                              ("nohq", "unknown part 'nohq'")])
def test_bad_variants_are_refused(variant, message):
    cfg = C.load(REPO / "config" / "smoke.yaml")
    cfg["variants"] = [variant]
    with pytest.raises(C.ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        C.load(cfg)


def test_paper_step_counts():
    paper = C.load(REPO / "config" / "paper.yaml")
    hp = C.resolve(paper, C.Cell("cgcivl", "pointmaze-giant-stitch-v0", "default", 0))
    assert hp["train_steps"] == 1_000_000 and hp["batch_size"] == 1024
    assert hp["actor_hidden_dims"] == [256, 256] and hp["value_hidden_dims"] == [512, 512, 512]
    assert hp["eta"] == 0.01 and hp["distill_alpha"] == 0.8 and hp["discount"] == 0.995


# --- Section 3 on a tabular problem with a known answer --------------------------------------------------------

GAMMA = 0.9               # floor -1 / (1 - gamma) = -10: the value of a goal never reached
FLOOR = -1.0 / (1.0 - GAMMA)
# Chain A walks 0 -> 7, chain B 7 -> 14 (joined at state 7, so 0 -> 13 is connected only by stitching) and
# chain C walks 20 -> 27, which nothing on A or B reaches (and which reaches nothing on them).
CHAINS = [(0, 7), (7, 14), (20, 27)]
# Tolerances, in value units (the floor is -10; one step costs 1): mean |error| over connected pairs and over
# the stitched ones among them, the worst connected pair, how far below the floor a value may go, and the
# most that unconnected pairs may be over-estimated on average.
TOLERANCE = {"connected_mean": 1.0, "stitched_mean": 2.0, "connected_max": 3.0, "below_floor": 0.5,
             "unconnected_mean": 0.5}


def tabular_truth():
    """Every (s, g) over the observed states with its true optimal value: -(1 - gamma^k) / (1 - gamma) for a
    goal k >= 0 steps ahead on the joined chains or on C, the floor for a goal nothing leads to."""
    states = np.r_[np.arange(0, 14), np.arange(20, 27)]
    s, g = (a.ravel() for a in np.meshgrid(states, states, indexing="ij"))
    region = lambda x: x >= 20  # noqa: E731
    connected = (g >= s) & (region(g) == region(s))
    truth = np.where(connected, -(1 - GAMMA ** (g - s)) / (1 - GAMMA), FLOOR)
    encode = lambda x: jnp.asarray(((x + 0.5) / 30.0)[:, None], jnp.float32)  # noqa: E731  (segments_dataset's)
    return encode(s), encode(g), truth, connected, (s < 7) & (g > 7) & connected


@pytest.fixture(scope="module")
def two_chains_and_an_island():
    """GCIVL (4000 steps) and CGCIVL at its configured open choices with eta = 0.1 (8000 steps), trained on
    the three chains, 10 copies each."""
    d = segments_dataset(CHAINS, copies=10)
    data = sampling.from_ogbench(d)
    gcivl = train("gcivl", 4000, data, discount=GAMMA)[:2]
    cgcivl = train("cgcivl", 8000, data, discount=GAMMA, eta=0.1, goal_alpha=0.5, subgoal_steps=2)[:2]
    return d, gcivl, cgcivl


def value_errors(agent, state):
    s, g, truth, connected, stitched = tabular_truth()
    return {name: (np.asarray(v), np.asarray(v) - truth)
            for name, v in agent.goal_values(state.params, s, g).items()}, connected, stitched


def test_cgcivl_values_match_the_true_discounted_values(two_chains_and_an_island):
    """Both of CGCIVL's values: connected pairs (stitched ones included) within the tolerance of their true
    values, nothing below the floor by more than the tolerance, unconnected pairs at or below the floor."""
    _, _, (agent, state) = two_chains_and_an_island
    values, connected, stitched = value_errors(agent, state)
    assert set(values) == {"V_theta_v", "V_theta_d"}
    for name, (v, err) in values.items():
        assert np.abs(err[connected]).mean() <= TOLERANCE["connected_mean"], name
        assert np.abs(err[connected]).max() <= TOLERANCE["connected_max"], name
        assert np.abs(err[stitched]).mean() <= TOLERANCE["stitched_mean"], name
        assert v.min() >= FLOOR - TOLERANCE["below_floor"], name
        assert err[~connected].mean() <= TOLERANCE["unconnected_mean"], name


def test_gcivl_overestimates_unconnected_pairs_and_cgcivl_does_not(two_chains_and_an_island):
    """The paper's Section 3: without the penalty, the values of goals nothing leads to sit above the floor."""
    _, (gcivl, g_state), (agent, state) = two_chains_and_an_island
    g_values, connected, _ = value_errors(gcivl, g_state)
    g_err = g_values["V"][1]
    c_err = value_errors(agent, state)[0]["V_theta_v"][1]
    assert g_err[~connected].mean() > 1.0
    assert (g_err[~connected] > 0).mean() > 0.5
    assert c_err[~connected].mean() < g_err[~connected].mean() - 0.5


def test_section3_value_analysis_classifies_and_ranks_pairs(two_chains_and_an_island):
    """cgcivl.analysis.pairs on the same agents: its ground truth finds the three kinds of pair (stitched
    ones among the connected), GCIVL over-estimates the unconnected ones and CGCIVL ranks them below."""
    d, (gcivl, g_state), (agent, state) = two_chains_and_an_island
    kw = dict(num_sources=100, goals_per_source=32)
    pairs, summary = analyse(gcivl, g_state.params, d, GAMMA, **kw)
    assert set(pairs.pair_class) == {"in_trajectory", "connected", "unconnected"}
    cross = pairs[pairs.pair_class == "connected"]
    assert ((d["observations"][cross.goal, 0] * 30 - 0.5).round() > 7).any()  # stitched pairs exist
    g_unc = summary[(summary.value == "V") & (summary.pair_class == "unconnected")].iloc[0]
    assert g_unc.overestimate_fraction > 0.5
    _, summary = analyse(agent, state.params, d, GAMMA, **kw)
    c_unc = summary[(summary.value == "V_theta_v") & (summary.pair_class == "unconnected")].iloc[0]
    c_rank = summary[(summary.value == "V_theta_v") & (summary.pair_class == "ranking")].iloc[0]
    assert c_rank.all_unconnected_below_connected == 1.0  # every unconnected goal below every connected one
    assert c_unc.error_mean < g_unc.error_mean
