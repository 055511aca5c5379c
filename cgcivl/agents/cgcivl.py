"""CGCIVL: conservative offline goal-conditioned implicit V-learning (the paper, Section 4.3, Algorithm 1).

Two value networks (Section 4.3.1, quasimetric distillation):
  theta_v  unconstrained twin V_v(s, g) on [s; phi([s; g])] (HIQL's value, with its subgoal representation
           phi; the target network copies the value MLP only and reads the online phi, as OGBench's HIQL),
           trained by Eq. (13): expectile TD (Eq. 11) on goals from p_m^alpha, plus
           rho * E_{g' ~ p_rand}[(V_v(s, g') - V_d(s, g'))^2] aligning it to the conservative V_d.
  theta_d  quasimetric V_d(s, g) = f(d_theta(s, g)), d an IQE head on an MLP encoder, trained by Eq. (12):
           distillation E_{g ~ p_m^alpha_d}[(V_v(s, g) - V_d(s, g))^2], masked where the error
           V_v - V_d lies inside [distill_mask_low, distill_mask_high] (Appendix C.2), plus the penalty
           eta * E_{g' ~ p_rand}[phi(V_d(s, g'))] with phi monotone increasing and convex in V (Appendix
           C.2), which pushes the values of random (mostly unconnected) pairs down.
           `distill_form` reads Eq. (12)'s first term one of two ways:
             'regression'   the squared error above, weighted 1 against the penalty (Eq. 12 as written);
             'constrained'  a constraint, not a regression: minimise the penalty subject to
                            E_{g ~ p_m^alpha_d}[relu(V_v(s, g) - V_d(s, g))^2] <= distill_eps, held by a
                            Lagrange multiplier lambda = exp(log_lambda) that ascends while the constraint
                            is violated (QRL's dual, `common.dual_loss`). What it aims at: the most
                            conservative quasimetric value at or above V_v on those pairs, the penalty
                            setting its level on unconnected pairs (Prop. 4.3), the triangle inequality
                            its floor on connected ones (Prop. 4.4); V_d is never pulled down by V_v.
           `split_by_trajectory` (a reading of which pairs each term is for): the distillation (or its
           constraint) on the in-trajectory distillation pairs only, the pairs Prop. 4.2 says TD estimates
           well, and Eq. (13)'s alignment on the cross-trajectory random pairs only, the pairs the
           quasimetric and the penalty are there to correct. V_v's in-trajectory pairs get no alignment
           term, so V_d's anchor moves with V_d only through the shared weights and TD's bootstrapping.
           f is `dist_value`: 'neg_distance' f(d) = -d (the paper's V = -d, Eq. 7), or 'discounted'
           f(d) = -(1 - gamma^d) / (1 - gamma), d a distance in steps: bounded below by the discount floor
           -1 / (1 - gamma) like every discounted value, and still a quasimetric value (f is concave,
           increasing, f(0) = 0, so -f(d) keeps the triangle inequality).
TD's bootstrap (`td_bootstrap`): V_k of Eq. (11) and (13), which the paper leaves unnamed, is 'target' (a
Polyak copy of theta_v's MLP, as HIQL's; the default) or 'theta_d' (V_theta_d without gradient: Eq. 10's V in
Q-minus, so that TD propagates the quasimetric's values and the penalty's conservatism along trajectories);
with 'theta_d' both twins regress onto r + gamma * m * V_d(s', g), the expectile weighted by the advantage
r + gamma * m * V_d(s', g) - V_d(s, g).
Policy (Section 4.3.2): HIQL's hierarchy. High level pi^h(z | s, g) by Eq. (14) with advantage
V(s_{t+k}, g) - V(s, g); low level pi^l(a | s, z) by Eq. (15) with advantage V(s', s_{t+k}) - V(s, s_{t+k});
V is V_v (`policy_value: theta_v`, the paper) or V_d.

Ablations (Section 5.3), selected by hyperparameters that variants set:
  hierarchical: false          (`nohf`) a flat pi(a | s, g) by AWR on V's one-step advantage.
  quasimetric_distillation: false (`noqd`) no theta_d: the penalty acts on V_v directly (Eq. 10 without
                               the quasimetric constraint), no distillation and no alignment term.

Goal distributions (Eq. 4): with c = value_p_curgoal, TD goals are the current state with prob c, a future
state of the same trajectory with prob (1 - c) * goal_alpha, a random dataset state with (1 - c) * (1 -
goal_alpha); distillation goals the same with alpha_d (cgcivl.config.hparams resolves these into value_p_*
and distill_p_*).

Diagnostics (train.parquet, per goal set k in td / distill / random): gap_k = mean(V_v - V_d), in_band_k =
share of pairs whose V_v - V_d lies in the mask band, vv_below_floor_k and vd_below_floor_k = share of
values below -1 / (1 - gamma).
"""
from __future__ import annotations

import jax
import jax.numpy as jnp

from cgcivl import nets
from cgcivl.agents.common import State, apply_gradients, dual_loss, init_state, make_optimizer
from cgcivl.agents.gcivl import expectile_td_loss
from cgcivl.agents.hiql import SubgoalRepValue
from cgcivl.agents.policies import FlatAWR, Hierarchical, pairs
from cgcivl.sampling import GoalSpec

DIST_VALUES = ("neg_distance", "discounted")
DISTILL_FORMS = ("regression", "constrained")
TD_BOOTSTRAPS = ("target", "theta_d")


PENALTY_PHIS = ("softplus", "linear", "convex_distance")


def penalty_phi(v, kind: str, scale: float, offset: float):
    """phi of the penalty E[phi(V(s, g'))], minimised: monotone increasing in V.
    'softplus': scale * softplus(offset + v / scale) (QRL's shaping of the same push, written on V = -d:
    slope ~1 near 0, vanishing as V -> -inf, so values of unconnected pairs fall but settle; convex in V);
    'linear': v (Eq. 10 and 12 literally);
    'convex_distance': Appendix C.2's "max phi(d)" read on d = -V (with `dist_value: neg_distance`, d is
    theta_d's distance): minus phi(d) with phi(d) = d + d^2 / (2 scale), increasing and convex in d, for d up
    to the cap `scale`, and constant beyond it. The push on d is 1 + d / scale: as the linear penalty's at
    d = 0, twice it at the cap, so it does not fade for far pairs (the linear phi of the bounded V_d,
    -(1 - gamma^d) / (1 - gamma), pushes d by gamma^d ln(1 / gamma), which does), and it stops at the cap
    (e.g. 1 / (1 - gamma), the discount floor's distance), so that it stays finite."""
    if kind == "softplus":
        return scale * jax.nn.softplus(offset + v / scale)
    if kind == "linear":
        return v
    if kind == "convex_distance":
        d = jnp.clip(-v, 0.0, scale)
        return -(d + d**2 / (2.0 * scale))
    raise ValueError(f"penalty_phi {kind!r}: allowed {list(PENALTY_PHIS)}")


def distance_to_value(d, form: str, discount: float):
    """V_d from the quasimetric distance d >= 0 (see the module docstring for the two forms)."""
    if form == "neg_distance":
        return -d
    if form == "discounted":
        return -(1.0 - jnp.exp(d * jnp.log(discount))) / (1.0 - discount)
    raise ValueError(f"dist_value {form!r}: allowed {list(DIST_VALUES)}")


def in_mask_band(err, mask_low: float | None, mask_high: float | None):
    """Appendix C.2's mask: the pairs whose error V_v - V_d lies in [mask_low, mask_high] (none when
    either bound is None, or mask_low > mask_high)."""
    if mask_low is None or mask_high is None:
        return jnp.zeros(err.shape, bool)
    return (err >= mask_low) & (err <= mask_high)


def weighted_mean(x, weights=None):
    """Mean of `x` over its last axis, or its `weights`-weighted mean (0 where no weight)."""
    if weights is None:
        return jnp.mean(x, axis=-1)
    return jnp.sum(x * weights, axis=-1) / jnp.maximum(jnp.sum(weights), 1.0)


def distillation_loss(v_target, v_d, mask_low: float | None, mask_high: float | None, weights=None):
    """Eq. (12)'s first term: mean of (V_v - V_d)^2, leaving out pairs whose error V_v - V_d lies in
    [mask_low, mask_high] (Appendix C.2's mask), over the pairs of `weights` (all if None). Returns (loss,
    fraction of those pairs masked)."""
    err = v_target - v_d
    masked = in_mask_band(err, mask_low, mask_high)
    return weighted_mean(jnp.where(masked, 0.0, err**2), weights), weighted_mean(masked, weights)


def distillation_violation(v_target, v_d, weights=None):
    """The constrained form's constraint: mean relu(V_v - V_d)^2 (V_d below V_v counted only) over the
    pairs of `weights` (all if None)."""
    return weighted_mean(jax.nn.relu(v_target - v_d) ** 2, weights)


def value_diagnostics(v_v: dict, v_d: dict, floor: float, mask_low: float, mask_high: float) -> dict:
    """Per goal set: mean(V_v - V_d), share in the mask band, shares of V_v and V_d below `floor`.
    `v_v`, `v_d`: {goal set: [B] values}; V_d may be missing (noqd)."""
    out = {}
    for k, vv in v_v.items():
        out[f"vv_below_floor_{k}"] = (vv < floor).mean()
        if k in v_d:
            gap = vv - v_d[k]
            out[f"gap_{k}"] = gap.mean()
            out[f"in_band_{k}"] = in_mask_band(gap, mask_low, mask_high).mean()
            out[f"vd_below_floor_{k}"] = (v_d[k] < floor).mean()
    return jax.lax.stop_gradient(out)


class CGCIVL:
    def __init__(self, hp: dict, action_dim: int):
        if hp["policy_value"] not in ("theta_v", "theta_d"):
            raise ValueError(f"cgcivl policy_value {hp['policy_value']!r}: allowed 'theta_v', 'theta_d'")
        if hp["policy_value"] == "theta_d" and not hp["quasimetric_distillation"]:
            raise ValueError("cgcivl policy_value 'theta_d' needs quasimetric_distillation: true")
        if hp["dist_value"] not in DIST_VALUES:
            raise ValueError(f"cgcivl dist_value {hp['dist_value']!r}: allowed {list(DIST_VALUES)}")
        if hp["distill_form"] not in DISTILL_FORMS:
            raise ValueError(f"cgcivl distill_form {hp['distill_form']!r}: allowed {list(DISTILL_FORMS)}")
        if hp["td_bootstrap"] not in TD_BOOTSTRAPS:
            raise ValueError(f"cgcivl td_bootstrap {hp['td_bootstrap']!r}: allowed {list(TD_BOOTSTRAPS)}")
        if hp["td_bootstrap"] == "theta_d" and not hp["quasimetric_distillation"]:
            raise ValueError("cgcivl td_bootstrap 'theta_d' needs quasimetric_distillation: true")
        if hp["penalty_phi"] not in PENALTY_PHIS:
            raise ValueError(f"cgcivl penalty_phi {hp['penalty_phi']!r}: allowed {list(PENALTY_PHIS)}")
        self.hp = hp
        self.qd = hp["quasimetric_distillation"]
        self.constrained = self.qd and hp["distill_form"] == "constrained"
        self.split = self.qd and hp["split_by_trajectory"]
        self.td_from_d = hp["td_bootstrap"] == "theta_d"
        self.hierarchical = hp["hierarchical"]
        self.floor = -1.0 / (1.0 - hp["discount"])
        dims, actor_dims = tuple(hp["value_hidden_dims"]), tuple(hp["actor_hidden_dims"])
        self.value_net = SubgoalRepValue(dims, hp["rep_dim"], hp["layer_norm"])
        self.dist_net = nets.GCIQEValue(dims, hp["latent_dim"], hp["iqe_dim_per_component"], hp["layer_norm"])
        if self.hierarchical:
            self.policy = Hierarchical(actor_dims, hp["rep_dim"], action_dim, hp["const_std"], hp["high_alpha"],
                                       hp["low_alpha"])
        else:
            self.policy = FlatAWR(actor_dims, action_dim, hp["const_std"], hp["flat_alpha"])
        self.optimizer = make_optimizer(hp["lr"])
        random = GoalSpec(0.0, 0.0, 1.0, False, hp["discount"])
        self.extra_goals = (("random", random),) + ((("distill", GoalSpec.from_hp(hp, "distill")),) if self.qd else ())

    def init(self, key, observations, goals) -> State:
        k_v, k_d, k_pi, k_state = jax.random.split(key, 4)
        params = {**self.value_net.init(k_v, observations, goals), **self.policy.init(k_pi, observations, goals)}
        if self.qd:
            params["dist"] = self.dist_net.init(k_d, observations, goals)["params"]
        if self.constrained:
            params["log_lambda"] = nets.Scalar(0.0).init(k_d)["params"]
        return init_state(k_state, params, ("value",), self.optimizer)

    # --- the two value functions -------------------------------------------------------------------
    def v_theta_v(self, params, observations, goals):
        """Twin V_v(s, g) of the online network (`params` holds `goal_rep` and `value`), shape [2, B]."""
        return self.value_net(params["goal_rep"], params["value"], observations, goals)

    def v_theta_d(self, dist_params, observations, goals):
        """V_d(s, g) = f(d_theta_d(s, g)), shape [B]."""
        d = self.dist_net.apply({"params": dist_params}, observations, goals)
        return distance_to_value(d, self.hp["dist_value"], self.hp["discount"])

    def v_theta_d_sets(self, dist_params, batch, sets: dict, frozen=()) -> dict:
        """V_d on several (state, goal) sets of the batch ({name: (state key, goal key)}): one encoder
        forward on every distinct batch array (the states the sets share are encoded once) and one IQE head
        on all pairs. Sets named in `frozen` carry no gradient: their latents are stop-gradient'ed, and
        arrays only they read are encoded in a second, gradient-free forward (a backward pass over rows no
        loss reads would cost matmul FLOPs). {name: [B]}. With SubgoalRepValue.forward, 1.12x the steps/s
        of plain forwards at the default size (BENCHMARKS.md)."""
        sg = jax.lax.stop_gradient
        live = {key: batch[key] for name, pair in sets.items() if name not in frozen for key in pair}
        dead = {key: batch[key] for name, pair in sets.items() if name in frozen for key in pair if key not in live}
        z = {}
        for arrays, params in ((live, dist_params), (dead, sg(dist_params))):
            encode = lambda x, p=params: self.dist_net.apply({"params": p}, x, method=nets.GCIQEValue.encode)  # noqa: E731
            z.update(zip(arrays, nets.jointly(encode, *((a,) for a in arrays.values()), axis=0)))
        latents = [(z[s], z[g]) if name not in frozen else (sg(z[s]), sg(z[g])) for name, (s, g) in sets.items()]
        distance = lambda zs, zg: self.dist_net.apply({"params": dist_params}, zs, zg,  # noqa: E731
                                                      method=nets.GCIQEValue.distance)
        d = nets.jointly(distance, *latents)
        return {name: distance_to_value(x, self.hp["dist_value"], self.hp["discount"]) for name, x in zip(sets, d)}

    def goal_values(self, params, observations, goals) -> dict:
        """V_theta_v (and V_theta_d unless `noqd`), each [B]."""
        out = {"V_theta_v": self.v_theta_v(params, observations, goals).mean(0)}
        if self.qd:
            out["V_theta_d"] = self.v_theta_d(params["dist"], observations, goals)
        return out

    def phi(self, v):
        hp = self.hp
        return penalty_phi(v, hp["penalty_phi"], hp["penalty_phi_scale"], hp["penalty_phi_offset"])

    # --- losses, on values ------------------------------------------------------------------------------
    def pair_weights(self, batch, goal_set: str, in_trajectory: bool):
        """With `split_by_trajectory`, 1 on the pairs of `goal_set` whose goal is (`in_trajectory`) or is
        not on the state's own trajectory later on, else 0; None (every pair) without it."""
        if not self.split:
            return None
        inside = batch[f"{goal_set}_goal_in_trajectory"]
        return (inside if in_trajectory else ~inside).astype(jnp.float32)

    def theta_v_loss(self, v, v_t, next_v_t, v_rand, v_d_rand, batch):
        """Eq. (13) for theta_v: expectile TD (Eq. 11) of the twin V_v(s, g) `v` onto the target's values, plus
        rho * mean (V_v(s, g') - V_d(s, g'))^2 on random goals (V_d without gradient; cross-trajectory ones
        only with `split_by_trajectory`); with `noqd` (`v_d_rand` None), Eq. (11) plus eta * E[phi(V_v(s,
        g'))] (Eq. 10 unconstrained). Twin values [2, B]."""
        hp = self.hp
        td = expectile_td_loss(v, v_t, next_v_t, batch["rewards"], batch["masks"], hp["discount"], hp["expectile"])
        if v_d_rand is not None:
            align = weighted_mean((v_rand - jax.lax.stop_gradient(v_d_rand)) ** 2, self.pair_weights(batch, "random", False))
            extra, name = hp["rho"] * align.sum(), "align_loss"
        else:
            extra, name = hp["eta"] * self.phi(v_rand).mean(1).sum(), "penalty_loss"
        info = {"td_loss": td, name: extra, "v_mean": v.mean(), "v_random_goal": v_rand.mean()}
        return td + extra, info

    def theta_d_loss(self, v_target, v_d, v_d_rand, log_lambda=None, weights=None):
        """Eq. (12) for theta_d: eta * E[phi(V_d(s, g'))] plus, on p_m^alpha_d pairs (those of `weights`),
        the masked distillation of V_v (`v_target`, no gradient) into V_d ('regression'), or lambda times
        the constraint's violation with lambda's own dual loss ('constrained'; `log_lambda` its
        parameters). Values [B]."""
        hp = self.hp
        v_target = jax.lax.stop_gradient(v_target)
        penalty = hp["eta"] * self.phi(v_d_rand).mean()
        info = {"penalty_loss": penalty, "vd_mean": v_d.mean(), "vd_random_goal": v_d_rand.mean()}
        if self.constrained:
            lam = jnp.exp(nets.Scalar(0.0).apply({"params": log_lambda}))
            violation = distillation_violation(v_target, v_d, weights)
            distill, lam_loss = dual_loss(violation, lam, hp["distill_eps"])
            return distill + lam_loss + penalty, {**info, "distill_loss": violation, "lambda": lam}
        distill, masked = distillation_loss(v_target, v_d, hp["distill_mask_low"], hp["distill_mask_high"], weights)
        return distill + penalty, {**info, "distill_loss": distill, "distill_masked": masked}

    def total_loss(self, params, target_params, batch, rng):
        """Algorithm 1's four losses, summed (each network's gradient comes from its own loss). Each network
        runs one forward per parameter set: theta_v (phi and MLP) with gradient on the TD and random goals,
        without on the distillation goals and the policy's pairs; its target on (s', g), (s, g); theta_d on
        the distillation, random and TD goals (the latter for the diagnostics, and with `td_bootstrap: theta_d` with
        (s', g) as TD's bootstrap)."""
        hp = self.hp
        pol_sets = self.policy.value_sets
        rep_sets = self.policy.rep_sets if self.hierarchical else {}
        distill_set = {"distill": ("observations", "distill_goals")} if self.qd else {}
        policy_from_v = hp["policy_value"] == "theta_v"
        td_sets = {"td": ("observations", "value_goals"), "random": ("observations", "random_goals")}
        grad, reps, frozen_v, (next_v_t, v_t) = self.value_net.forward(
            params, target_params["value"], batch, pairs(batch, td_sets),
            pairs(batch, {**pol_sets, **rep_sets, **distill_set}),
            (list(pol_sets) if policy_from_v else []) + list(distill_set))
        v, v_rand = grad["td"], grad["random"]
        v_v, v_d, loss, info = {"td": v.mean(0), "random": v_rand.mean(0)}, {}, 0.0, {}
        if self.qd:
            next_td = {"next_td": ("next_observations", "value_goals")} if self.td_from_d else {}
            v_d = self.v_theta_d_sets(params["dist"], batch, {**distill_set, "random": td_sets["random"],
                                                              "td": td_sets["td"], **next_td},
                                      frozen=("td", *next_td))
            loss, info = self.theta_d_loss(frozen_v["distill"], v_d["distill"], v_d["random"], params.get("log_lambda"),
                                           self.pair_weights(batch, "distill", True))
            v_v["distill"] = frozen_v["distill"]
        if self.td_from_d:  # V_k of Eq. (11) is V_theta_d (no gradient), for both twins
            next_v_t, v_t = (jnp.broadcast_to(jax.lax.stop_gradient(v_d[k]), v.shape) for k in ("next_td", "td"))
        v_loss, v_info = self.theta_v_loss(v, v_t, next_v_t, v_rand, v_d.get("random"), batch)
        if policy_from_v:
            pol_values = {k: frozen_v[k] for k in pol_sets}
        else:
            pol_values = self.v_theta_d_sets(jax.lax.stop_gradient(params["dist"]), batch, pol_sets)
        if self.hierarchical:  # Eq. (14) + (15); the low level reads phi(s, s_{t+k}) without gradient
            a_loss, a_info = self.policy.loss(params, pol_values, reps["high_target"], reps["low_cur"], batch)
        else:
            a_loss, a_info = self.policy.loss(params, pol_values, batch)
        diagnostics = value_diagnostics(v_v, v_d, self.floor, hp["distill_mask_low"], hp["distill_mask_high"])
        return loss + v_loss + a_loss, {**info, **v_info, **a_info, **diagnostics}

    def update(self, state: State, batch) -> tuple[State, dict]:
        return apply_gradients(state, self.total_loss, batch, self.optimizer, self.hp["tau"])

    def act(self, params, observations, goals, key, temperature=0.0):
        return self.policy.act(params, observations, goals, key, temperature)
