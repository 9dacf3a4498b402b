"""Tumbling moments of a trot plan about its supporting diagonals (paper 002, eq. 37).

Two readings of the same plan:
- ``point_mass_moments``: the planner's model (all mass in the CoG, massless legs);
  zero by construction for the 3D-ZMP method (Fig. 10(d));
- ``multibody_moments``: the 18-DoF robot moving exactly as planned (kinematic replay
  through MuJoCo, no contact, no servo): eq. 37 in full, with every link's mass and
  the angular momentum, from the robot's total momentum: M_ij = e_ij . [(c - P_i) x
  m (g_vec - c'') - H_c'], c the whole-body CoM, H_c the angular momentum about it.
  This is what the paper plots in Fig. 12-13 and tabulates in Table 2;
- ``leg_gravity_moments``: its static leg-gravity part (the legs' weight away from the
  point-mass CoG), which the mean of Table 2 carries.

Also the roll adjustment of Table 2 (method 3): per-step roll amplitudes chosen to
minimise the multibody moment.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np
from scipy.optimize import minimize_scalar

from optobal.robots.quadruped_zmp3d import BASE_BODY, ROOT_JOINT

from .params import DIAGONAL_13
from .scene import actuator_and_qpos_indices, load_model
from .stability import diagonal_axis, point_mass_tumbling_moment
from .trot import TrotPlan, plan_trot

#: Sample time of the kinematic replay [s].
REPLAY_DT_S = 0.005
#: Half-width of the central differences of the plan that give velocities and
#: accelerations [s]: small beside the 0.1 s swing quarters (error ~ h^2 x the fourth
#: derivative), large beside round-off (~1e-16 m / h^2 = 1e-8 m/s^2).
DIFF_H_S = 1e-4
#: Roll amplitudes searched by the roll adjustment [rad] (about +-11 degrees).
ROLL_BOUND_RAD = 0.2


class DiagonalMoments(NamedTuple):
    """t_s: (N,); m13_nm, m24_nm: (N,) moment about diagonal 1-3 / 2-4 while it
    supports, NaN otherwise (paper Fig. 12 plots each only in its stance)."""

    t_s: np.ndarray
    m13_nm: np.ndarray
    m24_nm: np.ndarray

    def stats(self) -> dict[str, float]:
        """Table 2's columns: std, mean and max |.| of M13 and M24 over their stances."""
        out: dict[str, float] = {}
        for name, m in (("m13", self.m13_nm), ("m24", self.m24_nm)):
            v = m[np.isfinite(m)]
            if v.size == 0:
                v = np.zeros(1)
            out[f"{name}_std_nm"] = float(np.std(v))
            out[f"{name}_mean_nm"] = float(np.mean(v))
            out[f"{name}_max_abs_nm"] = float(np.max(np.abs(v)))
            out[f"{name}_rms_nm"] = float(np.sqrt(np.mean(v * v)))
        return out


def _split(plan: TrotPlan, t: np.ndarray, moment: np.ndarray) -> DiagonalMoments:
    m13 = np.full(t.size, np.nan)
    m24 = np.full(t.size, np.nan)
    for i, ti in enumerate(t):
        _, stance = plan.foot_contacts_m(float(ti))
        if stance.sum() != 2 or not np.isfinite(moment[i]):
            continue
        if tuple(np.flatnonzero(stance)) == DIAGONAL_13:
            m13[i] = moment[i]
        else:
            m24[i] = moment[i]
    return DiagonalMoments(t, m13, m24)


def _support(plan: TrotPlan, t: float) -> tuple[np.ndarray, np.ndarray] | None:
    feet, stance = plan.foot_contacts_m(t)
    if stance.sum() != 2:
        return None
    a, b = np.flatnonzero(stance)
    return feet[a], feet[b]


def point_mass_moments(plan: TrotPlan, dt_s: float = REPLAY_DT_S) -> DiagonalMoments:
    """Eq. 37 for the planner's point mass (massless legs) along the plan."""
    t = np.arange(0.0, plan.timeline.duration_s, dt_s)
    m = np.full(t.size, np.nan)
    mass = plan.geometry.total_mass_kg
    for i, ti in enumerate(t):
        sup = _support(plan, float(ti))
        if sup is None:
            continue
        c, _, a = plan.cog.state_at(float(ti))
        m[i] = float(point_mass_tumbling_moment(c, a, mass, *sup, plan.gait.gravity_m_s2))
    return _split(plan, t, m)


def multibody_moments(
    plan: TrotPlan, model: mujoco.MjModel | None = None, dt_s: float = REPLAY_DT_S
) -> DiagonalMoments:
    """Eq. 37 for the whole robot moving exactly as planned (see module docstring)."""
    t = np.arange(0.0, plan.timeline.duration_s, dt_s)
    return _split(plan, t, _multibody(plan, t, model))


def leg_gravity_moments(
    plan: TrotPlan, model: mujoco.MjModel | None = None, dt_s: float = REPLAY_DT_S
) -> DiagonalMoments:
    """The static leg-gravity part of eq. 37 along the plan: e_ij . (c - P_G) x m g_vec,
    the moment of the robot's weight at its whole-body CoM c beyond that of the same
    weight at the planner's point-mass CoG P_G (where the base is put). The legs'
    masses sit away from the hips (knees back: the thigh and shank CoMs lie behind
    the hip), so c is not P_G even at rest; the point-mass plan cannot see this part."""
    t = np.arange(0.0, plan.timeline.duration_s, dt_s)
    return _split(plan, t, _multibody(plan, t, model, static_legs_only=True))


def _qpos(plan: TrotPlan, model: mujoco.MjModel, t: float) -> np.ndarray:
    """The model's qpos of the plan at t (base at the planned CoG and attitude)."""
    _, qadr = actuator_and_qpos_indices(model)
    root = model.joint(ROOT_JOINT).qposadr[0]
    q = np.zeros(model.nq)
    p, rot = plan.base_pose(t)
    q[root : root + 3] = p
    mujoco.mju_mat2Quat(q[root + 3 : root + 7], rot.ravel())
    q[qadr] = plan.joint_targets(t)
    return q


def _momentum(
    model: mujoco.MjModel, data: mujoco.MjData, q: np.ndarray, qvel: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Whole-body CoM (3,) and angular momentum about it (3,) at (q, qvel)."""
    base = model.body(BASE_BODY).id
    data.qpos[:] = q
    data.qvel[:] = qvel
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_comVel(model, data)
    mujoco.mj_subtreeVel(model, data)
    return data.subtree_com[base].copy(), data.subtree_angmom[base].copy()


def _multibody(
    plan: TrotPlan,
    t: np.ndarray,
    model: mujoco.MjModel | None,
    static_legs_only: bool = False,
) -> np.ndarray:
    """Eq. 37 at times t: M = e . [(c - P_a) x m (g_vec - c'') - H_c'] (or, with
    static_legs_only, ``leg_gravity_moments``' part). Clean derivatives: c'' and H_c'
    are central differences over +-DIFF_H_S of the plan evaluated exactly at those
    times (qvel likewise from the plan's qpos), not of the sampled series, so no
    sample spacing smooths or aliases them; samples within 2 DIFF_H_S of a step
    switch (where the swing accelerations jump) take the one-sided side of their step."""
    model = model if model is not None else load_model("flat")
    data = mujoco.MjData(model)
    mass = float(model.body_subtreemass[model.body(BASE_BODY).id])
    g_vec = np.array([0.0, 0.0, -plan.gait.gravity_m_s2])
    h = DIFF_H_S
    out = np.full(t.size, np.nan)
    for i, ti in enumerate(t):
        sup = _support(plan, float(ti))
        if sup is None:
            continue
        ti = float(np.clip(ti, *_step_interior(plan, float(ti))))
        e = diagonal_axis(*sup)
        if static_legs_only:
            c, _ = _momentum(model, data, _qpos(plan, model, ti), np.zeros(model.nv))
            p_g, _, _ = plan.cog.state_at(ti)
            out[i] = float(e @ np.cross(c - p_g, mass * g_vec))
            continue
        qs = [_qpos(plan, model, ti + j * h) for j in (-2, -1, 0, 1, 2)]
        cs, hs = [], []
        for j in (1, 2, 3):
            qvel = np.zeros(model.nv)
            mujoco.mj_differentiatePos(model, qvel, 2.0 * h, qs[j - 1], qs[j + 1])
            c, hc = _momentum(model, data, qs[j], qvel)
            cs.append(c)
            hs.append(hc)
        acc = (cs[2] - 2.0 * cs[1] + cs[0]) / (h * h)
        h_dot = (hs[2] - hs[0]) / (2.0 * h)
        out[i] = float(e @ (np.cross(cs[1] - sup[0], mass * (g_vec - acc)) - h_dot))
    return out


def _step_interior(plan: TrotPlan, t: float) -> tuple[float, float]:
    """The times within the step (or dwell) running at t at least 2 DIFF_H_S from its
    ends, as (lo, hi)."""
    tl = plan.timeline
    k = tl.step_index(t)
    if k == 0:
        end = tl.duration_s
        lo, hi = (0.0, tl.dwell_s) if t < tl.dwell_s else (end - tl.dwell_s, end)
    else:
        lo, hi = tl.step_start_s(k), tl.step_start_s(k) + tl.step_time_s
    return lo + 2.0 * DIFF_H_S, hi - 2.0 * DIFF_H_S


def roll_adjustment(
    plan: TrotPlan, model: mujoco.MjModel | None = None, dt_s: float = REPLAY_DT_S
) -> tuple[float, ...]:
    """Table 2 method 3: per-step roll amplitudes [rad] (``TrotPlan.roll_rad``) that
    minimise the sum of squared multibody moments over each step, one bounded scalar
    search per step (the paper states an optimisation problem without giving it;
    each step's roll vanishes at its switching times, so the steps decouple)."""
    model = model if model is not None else load_model("flat")
    tl = plan.timeline
    rolls: list[float] = []
    for k in range(1, plan.footsteps.n_steps + 1):
        t0 = tl.step_start_s(k)
        grid = np.arange(0.0, tl.duration_s, dt_s)  # the grid of multibody_moments
        ts = grid[(grid >= t0 - 2 * dt_s) & (grid <= t0 + tl.step_time_s + 2 * dt_s)]

        def cost(r: float, k: int = k, ts: np.ndarray = ts) -> float:
            rr = list(rolls) + [r] + [0.0] * (plan.footsteps.n_steps - k)
            trial = plan._replace_roll(tuple(rr))
            m = _multibody(trial, ts, model)
            return float(np.nansum(m * m))

        res = minimize_scalar(
            cost, bounds=(-ROLL_BOUND_RAD, ROLL_BOUND_RAD), method="bounded",
            options={"xatol": 1e-3},
        )  # fmt: skip
        rolls.append(float(res.x) if res.fun < cost(0.0) else 0.0)
    return tuple(rolls)


def plan_with_roll_adjustment(plan: TrotPlan) -> TrotPlan:
    """The plan re-planned with ``roll_adjustment``'s rolls (kinematics re-checked)."""
    rolls = roll_adjustment(plan)
    return plan_trot(
        plan.terrain, plan.geometry, plan.gait, plan.footsteps, method=plan.method,
        roll_rad=rolls,
    )  # fmt: skip
