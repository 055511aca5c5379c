"""CGCIVL: conservative offline goal-conditioned implicit V-learning (the paper, Section 4.3, Algorithm 1).

Two value networks (Section 4.3.1, quasimetric distillation):
  theta_v  unconstrained twin V_v(s, g) on [s; phi([s; g])] (HIQL's value, with its subgoal representation
           phi), trained by Eq. (13): expectile TD (Eq. 11) on goals from p_m^alpha, plus
           rho * E_{g' ~ p_rand}[(V_v(s, g') - V_d(s, g'))^2] aligning it to the conservative V_d.
  theta_d  quasimetric V_d(s, g) = -d_theta(s, g), an IQE head on an MLP encoder, trained by Eq. (12):
           distillation E_{g ~ p_m^alpha_d}[(V_v(s, g) - V_d(s, g))^2], masked where the error
           V_v - V_d lies inside [distill_mask_low, distill_mask_high] (Appendix C.2), plus the penalty
           eta * E_{g' ~ p_rand}[phi(V_d(s, g'))] with phi monotone increasing and convex (Appendix C.2),
           which pushes the values of random (mostly unconnected) pairs down.
Policy (Section 4.3.2): HIQL's hierarchy. High level pi^h(z | s, g) by Eq. (14) with advantage
V(s_{t+k}, g) - V(s, g); low level pi^l(a | s, z) by Eq. (15) with advantage V(s', s_{t+k}) - V(s, s_{t+k});
V is V_v (`policy_value: theta_v`, the paper) or V_d.

Ablations (Section 5.3), selected by hyperparameters that variants set:
  hierarchical: false          (`nohf`) a flat pi(a | s, g) by AWR on V's one-step advantage.
  quasimetric_distillation: false (`noqd`) no theta_d: the penalty acts on V_v directly (Eq. 10 without
                               the quasimetric constraint), no distillation and no alignment term.

Goal distributions (Eq. 4): with c = value_p_curgoal, TD goals are the current state with prob c, a future
state of the same trajectory with prob (1 - c) * goal_alpha, a random dataset state with (1 - c) * (1 -
goal_alpha); distillation goals the same with alpha_d (config.py resolves these into value_p_* and
distill_p_*).
"""
from __future__ import annotations

import functools

import jax
import jax.numpy as jnp
import optax

from cgcivl import nets
from cgcivl.agents.common import State, apply_gradients, init_state
from cgcivl.agents.gcivl import expectile_td_loss
from cgcivl.agents.policies import FlatAWR, Hierarchical
from cgcivl.sampling import GoalSpec


def penalty_phi(v, kind: str, scale: float, offset: float):
    """phi of the penalty E[phi(V(s, g'))], minimised: monotone increasing and convex in V.
    'softplus': scale * softplus(offset + v / scale) (QRL's shaping of the same push, written on V = -d:
    slope ~1 near 0, vanishing as V -> -inf, so values of unconnected pairs fall but settle);
    'linear': v (Eq. 10 and 12 literally)."""
    if kind == "softplus":
        return scale * jax.nn.softplus(offset + v / scale)
    if kind == "linear":
        return v
    raise ValueError(f"penalty_phi {kind!r}: allowed 'softplus', 'linear'")


def distillation_loss(v_target, v_d, mask_low: float, mask_high: float):
    """Eq. (12)'s first term: mean of (V_v - V_d)^2, leaving out pairs whose error V_v - V_d lies in
    [mask_low, mask_high] (Appendix C.2's mask). Returns (loss, fraction masked)."""
    err = v_target - v_d
    masked = (err >= mask_low) & (err <= mask_high)
    return jnp.mean(jnp.where(masked, 0.0, err**2)), masked.mean()


class CGCIVL:
    def __init__(self, hp: dict, action_dim: int):
        if hp["policy_value"] not in ("theta_v", "theta_d"):
            raise ValueError(f"cgcivl policy_value {hp['policy_value']!r}: allowed 'theta_v', 'theta_d'")
        if hp["policy_value"] == "theta_d" and not hp["quasimetric_distillation"]:
            raise ValueError("cgcivl policy_value 'theta_d' needs quasimetric_distillation: true")
        self.hp = hp
        self.qd = hp["quasimetric_distillation"]
        self.hierarchical = hp["hierarchical"]
        dims, actor_dims = tuple(hp["value_hidden_dims"]), tuple(hp["actor_hidden_dims"])
        self.value_net = nets.RepGCValue(dims, hp["rep_dim"], hp["layer_norm"], num_ensemble=2)
        self.dist_net = nets.GCIQEValue(dims, hp["latent_dim"], hp["iqe_dim_per_component"], hp["layer_norm"])
        if self.hierarchical:
            self.policy = Hierarchical(actor_dims, hp["rep_dim"], action_dim, hp["const_std"], hp["high_alpha"],
                                       hp["low_alpha"])
        else:
            self.policy = FlatAWR(actor_dims, action_dim, hp["const_std"], hp["flat_alpha"])
        self.optimizer = optax.adam(hp["lr"])
        random = GoalSpec(0.0, 0.0, 1.0, False, hp["discount"])
        self.extra_goals = (("random", random),) + ((("distill", GoalSpec.from_hp(hp, "distill")),) if self.qd else ())

    def init(self, key, observations, goals) -> State:
        k_v, k_d, k_pi, k_state = jax.random.split(key, 4)
        params = {"value": self.value_net.init(k_v, observations, goals)["params"],
                  **self.policy.init(k_pi, observations, goals)}
        if self.qd:
            params["dist"] = self.dist_net.init(k_d, observations, goals)["params"]
        return init_state(k_state, params, ("value",), self.optimizer)

    # --- the two value functions -------------------------------------------------------------------
    def v_theta_v(self, value_params, observations, goals):
        """Twin V_v(s, g), shape [2, B]."""
        return self.value_net.apply({"params": value_params}, observations, goals)

    def v_theta_d(self, dist_params, observations, goals):
        """V_d(s, g) = -d_theta_d(s, g), shape [B]."""
        return -self.dist_net.apply({"params": dist_params}, observations, goals)

    def goal_rep(self, value_params, observations, goals):
        return self.value_net.apply({"params": value_params}, observations, goals, method=nets.RepGCValue.rep)

    def goal_values(self, params, observations, goals) -> dict:
        """V_theta_v (and V_theta_d unless `noqd`), each [B]."""
        out = {"V_theta_v": self.v_theta_v(params["value"], observations, goals).mean(0)}
        if self.qd:
            out["V_theta_d"] = self.v_theta_d(params["dist"], observations, goals)
        return out

    def phi(self, v):
        hp = self.hp
        return penalty_phi(v, hp["penalty_phi"], hp["penalty_phi_scale"], hp["penalty_phi_offset"])

    def policy_v(self, params, observations, goals):
        """The value whose advantages extract the policy (no gradient)."""
        if self.hp["policy_value"] == "theta_d":
            return self.v_theta_d(params["dist"], observations, goals)
        return self.v_theta_v(params["value"], observations, goals).mean(0)

    # --- losses ---------------------------------------------------------------------------------------
    def value_loss(self, value_params, target_value_params, dist_params, batch, v_d_rand=None):
        """Eq. (13) for theta_v; with `noqd`, Eq. (11) plus eta * E[phi(V_v(s, g'))] (Eq. 10 unconstrained).
        `v_d_rand`: V_theta_d(s, g') if the caller already has it (the theta_d loss computes it too)."""
        hp, obs = self.hp, batch["observations"]
        next_v_t = self.v_theta_v(target_value_params, batch["next_observations"], batch["value_goals"])
        v_t = self.v_theta_v(target_value_params, obs, batch["value_goals"])
        v = self.v_theta_v(value_params, obs, batch["value_goals"])
        td = expectile_td_loss(v, v_t, next_v_t, batch["rewards"], batch["masks"], hp["discount"], hp["expectile"])
        v_rand = self.v_theta_v(value_params, obs, batch["random_goals"])  # [2, B]
        if self.qd:
            if v_d_rand is None:
                v_d_rand = self.v_theta_d(dist_params, obs, batch["random_goals"])
            v_d_rand = jax.lax.stop_gradient(v_d_rand)
            extra = hp["rho"] * ((v_rand - v_d_rand) ** 2).mean(1).sum()
            name = "align_loss"
        else:
            extra = hp["eta"] * self.phi(v_rand).mean(1).sum()
            name = "penalty_loss"
        info = {"td_loss": td, name: extra, "v_mean": v.mean(), "v_random_goal": v_rand.mean()}
        return td + extra, info

    def dist_loss(self, dist_params, value_params, batch):
        """Eq. (12) for theta_d: masked distillation of V_v on p_m^alpha_d pairs + eta * E[phi(V_d(s, g'))]."""
        hp, obs = self.hp, batch["observations"]
        v_target = self.v_theta_v(value_params, obs, batch["distill_goals"]).mean(0)
        v_d = self.v_theta_d(dist_params, obs, batch["distill_goals"])
        distill, masked = distillation_loss(v_target, v_d, hp["distill_mask_low"], hp["distill_mask_high"])
        v_d_rand = self.v_theta_d(dist_params, obs, batch["random_goals"])
        penalty = hp["eta"] * self.phi(v_d_rand).mean()
        return distill + penalty, {"distill_loss": distill, "penalty_loss": penalty, "distill_masked": masked,
                                   "vd_mean": v_d.mean(), "vd_random_goal": v_d_rand.mean(), "vd_random": v_d_rand}

    def actor_loss(self, params, frozen, batch):
        """Eq. (14) + (15), or the flat AWR of `nohf`, with advantages from the frozen `policy_value`."""
        v_fn = functools.partial(self.policy_v, frozen)
        if not self.hierarchical:
            return self.policy.loss(params, v_fn, batch)
        return self.policy.loss(params, v_fn, functools.partial(self.goal_rep, frozen["value"]), batch)

    def total_loss(self, params, target_params, batch, rng):
        frozen = jax.lax.stop_gradient(params)
        loss, info, v_d_rand = 0.0, {}, None
        if self.qd:  # theta_d first: its V_theta_d(s, g') also serves Eq. 13's alignment (no second forward)
            loss, info = self.dist_loss(params["dist"], frozen["value"], batch)
            v_d_rand = info.pop("vd_random")
        v_loss, v_info = self.value_loss(params["value"], target_params["value"], frozen.get("dist"), batch, v_d_rand)
        loss, info = loss + v_loss, {**info, **v_info}
        a_loss, a_info = self.actor_loss(params, frozen, batch)
        return loss + a_loss, {**info, **a_info}

    def update(self, state: State, batch) -> tuple[State, dict]:
        return apply_gradients(state, self.total_loss, batch, self.optimizer, self.hp["tau"])

    def act(self, params, observations, goals, key, temperature=0.0):
        return self.policy.act(params, observations, goals, key, temperature)
