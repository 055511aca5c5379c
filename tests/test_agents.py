"""The six baselines: loss pieces on hand-computed batches, short learning tests, actions."""
import functools

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from cgcivl import nets, sampling
from cgcivl.agents import AGENTS, batch_spec, make_agent
from cgcivl.agents.crl import binary_nce_loss
from cgcivl.agents.gciql import iql_critic_loss
from cgcivl.agents.qrl import qrl_value_losses
from cgcivl.train import train_chunk
from conftest import chain_dataset, small_hp, train

LENGTH = 11


@pytest.fixture(scope="module")
def chain():
    return sampling.from_ogbench(chain_dataset(num_trajectories=20, length=LENGTH))


def pairs():
    i, j = np.triu_indices(LENGTH - 1, 1)
    return i, j, jnp.asarray(i[:, None] / LENGTH, jnp.float32), jnp.asarray(j[:, None] / LENGTH, jnp.float32)


# --- loss pieces on hand-computed batches -------------------------------------------------------------

def test_ddpgbc_actor_loss():
    loss, q_loss, bc_loss = nets.ddpgbc_actor_loss(jnp.array([-1.0, -3.0]), jnp.array([-1.0, -2.0]), 0.5)
    assert float(q_loss) == pytest.approx(1.0)      # -mean(q) / mean|q| = 2 / 2
    assert float(bc_loss) == pytest.approx(0.75)    # -0.5 * mean(-1, -2)
    assert float(loss) == pytest.approx(1.75)


def test_binary_nce_loss():
    eye = jnp.eye(2)[None]
    loss, logits, diag = binary_nce_loss(eye, eye)
    s = 1 / np.sqrt(2)
    expected = (2 * np.log1p(np.exp(-s)) + 2 * np.log(2.0)) / 4  # positives at logit 1/sqrt(2), negatives at 0
    assert float(loss) == pytest.approx(expected, rel=1e-6)
    np.testing.assert_allclose(diag, [[s, s]], rtol=1e-6)


def test_qrl_value_losses():
    value, dual, penalty = qrl_value_losses(jnp.array([100.0, 600.0]), jnp.array([0.5, 2.0]), 2.0, 0.05)
    d_neg_loss = (100 * np.log1p(np.exp(4.0)) + 100 * np.log1p(np.exp(-1.0))) / 2
    assert float(penalty) == pytest.approx(0.5)      # mean(relu(-0.5)^2, relu(1)^2)
    assert float(value) == pytest.approx(d_neg_loss + 2.0 * 0.5, rel=1e-6)
    assert float(dual) == pytest.approx(2.0 * (0.05 - 0.5))
    g = jax.grad(lambda lam: qrl_value_losses(jnp.array([1.0]), jnp.array([2.0]), lam, 0.05)[1])(1.0)
    assert float(g) < 0  # violated constraint: gradient descent raises lambda


def test_iql_critic_loss():
    q = jnp.array([[-1.0, -2.0], [-1.5, -2.0]])
    loss = iql_critic_loss(q, jnp.array([-1.0, 0.0]), jnp.array([1.0, 0.0]), jnp.array([-1.0, -5.0]), 0.9)
    # targets (-1.9, 0): member 0 errors (0.9, -2), member 1 errors (0.4, -2)
    assert float(loss) == pytest.approx((0.81 + 4) / 2 + (0.16 + 4) / 2)


def test_hierarchical_goals(chain):
    spec = sampling.GoalSpec(0.0, 0.5, 0.5, False, 0.99)
    idxs = jax.random.randint(jax.random.PRNGKey(0), (4096,), 0, chain.size)
    h = {k: np.asarray(v) for k, v in sampling.hierarchical_goal_idxs(jax.random.PRNGKey(1), chain, idxs, spec, 3).items()}
    idxs, end = np.asarray(idxs), np.asarray(chain.traj_end)[np.asarray(idxs)]
    np.testing.assert_array_equal(h["low_actor_goal_idxs"], np.minimum(idxs + 3, end))
    goal, target = h["high_actor_goal_idxs"], h["high_actor_target_idxs"]
    in_traj = (goal >= idxs) & (goal <= end)
    low = np.minimum(idxs + 3, end)
    np.testing.assert_array_equal(target[~in_traj], low[~in_traj])  # random goal: `subgoal_steps` ahead
    towards_goal = target == np.minimum(idxs + 3, goal)
    assert (towards_goal | (target == low)).all()
    assert towards_goal[in_traj].mean() > 0.95  # trajectory goals (and random ones that hit the trajectory)
    assert 0.45 < 1 - in_traj.mean() < 0.55  # random goals, minus the few that land in the same trajectory


# --- learning on a tiny chain -------------------------------------------------------------------------

def test_gcbc_clones_actions(chain):
    agent, state, _ = train("gcbc", 1500, chain)
    _, _, obs, goals = pairs()
    np.testing.assert_allclose(agent.act(state.params, obs, goals, jax.random.PRNGKey(0)), 1.0, atol=0.05)


@pytest.mark.parametrize("method", ["gciql", "hiql"])
def test_values_approach_minus_discounted_distance(chain, method):
    """After 3000 steps, at five checkpoints 250 steps apart: the worst pair's error is below 0.6 at the
    median checkpoint. (At lr 1e-3 a single checkpoint can catch a transient spike, and HIQL, whose TD
    targets read the online phi as in OGBench, has more of them than a lagged copy would.)"""
    discount = 0.95
    agent, state, _ = train(method, 3000, chain, discount=discount, value_p_curgoal=0.2, value_p_trajgoal=0.8,
                            value_p_randomgoal=0.0, value_geom_sample=False, tau=0.05)
    chunk = jax.jit(functools.partial(train_chunk, agent, batch_spec(agent), 250))
    i, j, obs, goals = pairs()
    truth = -(1 - discount ** (j - i)) / (1 - discount)
    values = lambda st: agent.v(st.params["value"], obs, goals) if method == "gciql" else agent.goal_values(  # noqa: E731
        st.params, obs, goals)["V"]
    key, worst, worst_action = jax.random.PRNGKey(2), [], []
    for _ in range(5):
        worst.append(float(np.abs(np.asarray(values(state)) - truth).max()))
        worst_action.append(float(np.abs(np.asarray(agent.act(state.params, obs, goals, key)) - 1.0).max()))
        state, key, _ = chunk(state, key, chain)
    assert np.median(worst) < 0.6, worst
    if method == "hiql":  # every dataset action is +1; the hierarchy must reproduce it
        assert np.median(worst_action) < 0.1, worst_action


def test_hiql_target_is_the_value_mlp_on_the_online_phi(chain):
    """OGBench's HIQL: one phi (goal_rep), shared by the value, its target and the low actor; the target is a
    Polyak copy of the value MLP only, so TD targets move with the online phi and not with the online MLP."""
    from cgcivl.agents.gcivl import expectile_td_loss

    agent = make_agent("hiql", small_hp("hiql", tau=0.0), action_dim=1)
    state = agent.init(jax.random.PRNGKey(0), chain.observations[:1], chain.observations[:1])
    assert set(state.params) == {"goal_rep", "value", "high_actor", "low_actor"}
    assert set(state.target_params) == {"value"}
    same_tree = jax.tree_util.tree_structure
    assert same_tree(state.target_params["value"]) == same_tree(state.params["value"])  # the MLP, no phi
    batch = sampling.sample_batch(jax.random.PRNGKey(1), chain, batch_spec(agent))
    after, _ = jax.jit(agent.update)(state, batch)
    jax.tree_util.tree_map(np.testing.assert_array_equal, after.target_params, state.target_params)  # tau = 0

    _, _, obs, goals = pairs()
    nudge = lambda tree: jax.tree_util.tree_map(lambda x: x + 0.05, tree)  # noqa: E731
    target = lambda params: np.asarray(agent.target_value(params, after.target_params, obs, goals))  # noqa: E731
    base = target(after.params)
    assert np.abs(target({**after.params, "goal_rep": nudge(after.params["goal_rep"])}) - base).max() > 1e-3
    np.testing.assert_array_equal(target({**after.params, "value": nudge(after.params["value"])}), base)
    # and the TD loss is built from exactly these targets
    hp = agent.hp
    loss = agent.total_loss(after.params, after.target_params, batch, jax.random.PRNGKey(2))[1]["value_loss"]
    expected = expectile_td_loss(
        agent.value(after.params, batch["observations"], batch["value_goals"]),
        agent.target_value(after.params, after.target_params, batch["observations"], batch["value_goals"]),
        agent.target_value(after.params, after.target_params, batch["next_observations"], batch["value_goals"]),
        batch["rewards"], batch["masks"], hp["discount"], hp["expectile"])
    assert float(loss) == pytest.approx(float(expected), rel=1e-6)


def test_qrl_learns_step_distances(chain):
    agent, state, metrics = train("qrl", 3000, chain)
    i, j, obs, goals = pairs()
    d = np.asarray(agent.value_net.apply({"params": state.params["value"]}, obs, goals))
    back = np.asarray(agent.value_net.apply({"params": state.params["value"]}, goals, obs))
    # Forward distances ~ steps (the one-step constraint is soft: within half of the step count) and
    # growing along the chain from every source state (i, j ordered by i, then j).
    np.testing.assert_allclose(d, j - i, rtol=0.5)
    same_source = i[1:] == i[:-1]
    assert (np.diff(d)[same_source] > 0).all()
    assert back.min() > 5 * d.max()                    # going back along the chain is impossible
    assert float(metrics["lambda"]) > 1.0              # the dual rose while the constraint was active


def test_crl_ranks_reachable_goals_above_unreachable():
    data = sampling.from_ogbench(chain_dataset(num_trajectories=20, length=LENGTH))
    agent, state, metrics = train("crl", 2000, data, discount=0.7)
    i, j, obs, goals = pairs()
    act = jnp.ones((len(i), 1))
    forward = np.asarray(agent.critic(state.params["critic"], obs, goals, act)[0]).mean(0)
    backward = np.asarray(agent.critic(state.params["critic"], goals, obs, act)[0]).mean(0)
    assert (forward > backward).mean() > 0.95
    assert float(metrics["critic_pos_logit"]) > float(metrics["critic_neg_logit"]) + 1.0


# --- every agent ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("method", sorted(AGENTS))
def test_actions_shape_bounds_and_determinism(method):
    hp = small_hp(method)
    agent = make_agent(method, hp, action_dim=3)
    obs = jax.random.normal(jax.random.PRNGKey(0), (7, 5)) * 100
    state = agent.init(jax.random.PRNGKey(0), obs[:1], obs[:1])
    for temperature in (0.0, 1.0, 50.0):
        a = agent.act(state.params, obs, obs[::-1], jax.random.PRNGKey(1), temperature)
        assert a.shape == (7, 3) and float(jnp.abs(a).max()) <= 1.0
    a0 = agent.act(state.params, obs, obs, jax.random.PRNGKey(1), 0.0)
    np.testing.assert_array_equal(a0, agent.act(state.params, obs, obs, jax.random.PRNGKey(2), 0.0))
    # evaluation (temperature 0) draws no noise at all; a temperature above 0 does
    program = lambda t: jax.jit(lambda p, o, g: agent.act(p, o, g, jax.random.PRNGKey(1), t)).lower(  # noqa: E731
        state.params, obs, obs).as_text()
    assert "threefry" not in program(0.0) and "threefry" in program(1.0)


@pytest.mark.parametrize("method,actor_loss", [("gciql", "awr"), ("qrl", "awr"), ("crl", "awr")])
def test_awr_option_trains(chain, method, actor_loss):
    _, _, metrics = train(method, 50, chain, actor_loss=actor_loss)
    assert np.isfinite(float(metrics["actor_loss"]))
