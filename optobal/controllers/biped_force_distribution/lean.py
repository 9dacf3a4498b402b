"""The lean of the vision-triggered variant (ours, issue 20): how far, in which posture,
along which profile.

- How far (`lean_target`): paper 003's eq. 12-14 (`optobal.control.impact`): the
  elastic-collision CoM velocity over the contact time gives a_CoM, and eq. 14's target
  x_CoM = x_CoP + z_CoM a_CoM / g, clamped so that the static ZMP (under the CoM) stays
  `LEAN_MARGIN_M` inside the support along the approach. For this robot and any
  realistic trunk stiffness the target saturates at that clamp.
- In which posture (`lean_posture`): paper 004's posture control (eq. 38-39) holds the
  CoM at its reference p_C^ref; the variant shifts that reference, and with it the
  reference posture of the joint servo below (our stand-in for the paper's position
  servo, which would otherwise hold the home posture: its 400 N m/rad dominate the
  Table 1 CoM loop). The posture is the home posture with the trunk translated along
  the approach, upright (the attitude reference of eq. 41-43 is kept), both soles
  where they stand: one inverse-kinematics solve, scaled until the CoM moves as asked.
- Along which profile (`LeanPlan`): a quintic ramp from the trigger over
  `LEAN_RAMP_S`, held until `LEAN_RETURN_AFTER_S` after the predicted impact, then
  back to nominal over `LEAN_RETURN_RAMP_S`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from optobal.control.impact import predict_impact
from optobal.robots import biped_force_distribution as facts

from .params import (
    IMPACT_STIFFNESS_N_PER_M,
    LEAN_MARGIN_M,
    LEAN_RAMP_S,
    LEAN_RETURN_AFTER_S,
    LEAN_RETURN_RAMP_S,
)

_IK_ITERATIONS = 20  # Newton steps per solve (converges to 1e-12 m in < 8)
_SCALE_ITERATIONS = 4  # trunk shift rescaled until the CoM shift matches (to < 1e-5 m)


def support_reach_m(direction: np.ndarray) -> float:
    """How far the double-support rectangle (support frame, `facts` soles) reaches from
    its centre along the horizontal unit `direction` [m]."""
    half = (0.5 * facts.SOLE_LENGTH_M, facts.SOLE_Y_M + 0.5 * facts.SOLE_WIDTH_M)
    reach = [h / abs(c) for h, c in zip(half, direction[:2], strict=True) if abs(c) > 1e-12]
    return min(reach)


def lean_target(
    com_along_m: float,
    cop_along_m: float,
    com_height_m: float,
    ball_mass_kg: float,
    ball_speed_m_s: float,
    direction: np.ndarray,
) -> float:
    """The CoM target along the approach, support frame, positive toward the ball [m]:
    eq. 12-14 with `IMPACT_STIFFNESS_N_PER_M`, clamped `LEAN_MARGIN_M` inside the support;
    never behind the CoM (the lean goes toward the ball or nowhere)."""
    reach = support_reach_m(direction)
    prediction = predict_impact(
        ball_mass_kg,
        max(ball_speed_m_s, 0.0),
        0.0,
        facts.TOTAL_MASS_KG,
        IMPACT_STIFFNESS_N_PER_M,
        cop_along_m,
        com_height_m,
        (-reach, reach),
        LEAN_MARGIN_M,
    )
    return max(prediction.target.x_com, com_along_m)


def _axis_angle_small(rot: np.ndarray) -> np.ndarray:
    """The rotation vector of a rotation matrix near identity (its skew part) [rad]."""
    return 0.5 * np.array([rot[2, 1] - rot[1, 2], rot[0, 2] - rot[2, 0], rot[1, 0] - rot[0, 1]])


def _solve_legs(model: mujoco.MjModel, data: mujoco.MjData, soles, poses) -> None:
    """Newton steps on each leg's six joints until its sole is back at its pose."""
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    legs = []
    for side in facts.FEET:
        joints = [model.joint(facts.leg_joint(side, j)) for j in facts.LEG_JOINTS]
        legs.append(([j.qposadr[0] for j in joints], [j.dofadr[0] for j in joints]))
    for _ in range(_IK_ITERATIONS):
        mujoco.mj_kinematics(model, data)
        for site, (pos, rot), (qadr, dadr) in zip(soles, poses, legs, strict=True):
            mujoco.mj_jacSite(model, data, jacp, jacr, site)
            err_rot = rot @ data.site_xmat[site].reshape(3, 3).T  # target * current^-1
            err = np.concatenate([pos - data.site_xpos[site], _axis_angle_small(err_rot)])
            data.qpos[qadr] += np.linalg.solve(np.vstack([jacp[:, dadr], jacr[:, dadr]]), err)
    mujoco.mj_comPos(model, data)


def lean_posture(
    model: mujoco.MjModel, q_home: np.ndarray, com_shift_m: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The home posture `q_home` with the trunk translated horizontally, upright, both
    soles in place, so that the CoM moves by the horizontal `com_shift_m` (3,).

    Returns (qpos of the lean posture, the CoM shift it gives (3,)) [m]."""
    data = mujoco.MjData(model)
    trunk = model.body(facts.TRUNK_BODY).id
    soles = [model.site(facts.sole_site(s)).id for s in facts.FEET]
    data.qpos[:] = q_home
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    poses = [(data.site_xpos[s].copy(), data.site_xmat[s].reshape(3, 3).copy()) for s in soles]
    com0 = data.subtree_com[trunk].copy()
    want = np.array([com_shift_m[0], com_shift_m[1], 0.0])
    shift, moved = want.copy(), np.zeros(3)
    for _ in range(_SCALE_ITERATIONS):
        data.qpos[:] = q_home
        data.qpos[:3] += shift  # the free joint's position: the trunk, translated
        _solve_legs(model, data, soles, poses)
        moved = data.subtree_com[trunk] - com0
        gain = float(moved[:2] @ want[:2]) / max(float(want[:2] @ want[:2]), 1e-18)
        if gain <= 0.0 or not math.isfinite(gain):
            break
        shift = shift / gain if float(np.linalg.norm(want)) > 0.0 else shift
    return data.qpos.copy(), moved


def quintic(tau: float) -> float:
    """The rest-to-rest quintic 10 t^3 - 15 t^4 + 6 t^5 on [0, 1], 0 before, 1 after."""
    t = min(max(tau, 0.0), 1.0)
    return t * t * t * (10.0 + t * (-15.0 + 6.0 * t))


@dataclass(frozen=True)
class LeanPlan:
    """One lean: from `start_s` toward the lean posture (`q_lean`, CoM reference shifted
    by `com_shift_m` in the support frame), back to nominal from `return_s`."""

    start_s: float
    return_s: float
    q_lean: np.ndarray
    com_shift_m: np.ndarray

    def fraction(self, time_s: float) -> float:
        """How far along the lean the references are at `time_s`, in [0, 1]."""
        up = quintic((time_s - self.start_s) / LEAN_RAMP_S)
        down = quintic((time_s - self.return_s) / LEAN_RETURN_RAMP_S)
        return up * (1.0 - down)


def return_time_s(predicted_impact_s: float) -> float:
    """When the references start back to nominal: `LEAN_RETURN_AFTER_S` after the
    predicted impact."""
    return predicted_impact_s + LEAN_RETURN_AFTER_S
