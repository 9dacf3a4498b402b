"""The vision variant's knob (ours, issue 20): a shift of paper 002's ZMP reference
toward a predicted impact, and the CoG path that tracks it.

Paper 002 plans the CoG by optimal tracking (eq. 25-28) of the 3D ZMP reference of eq.
20-24; in a four-support dwell that reference holds still at the diagonals' crossing. The
vision variant adds to it, from the trigger on, a horizontal shift toward the ball, the
lean of paper 003's eq. 14: ``x_CoM = x_CoP + z_CoM a_CoM / g`` (`optobal.control.impact`,
eq. 12-14 with `IMPACT_STIFFNESS_N_PER_M`) clamped so that the static ZMP under the
leaned CoG stays `LEAN_MARGIN_M` inside the support polygon (for every protocol level
the clamp: eq. 14 saturates). ``LEAN_HOLD_AFTER_IMPACT_S`` after the predicted impact the
reference returns to nominal. Eq. 25-28 are solved again from the planned CoG state at
the first sample after the trigger, so the new path joins the old one continuously up
to the acceleration, and with a zero shift it is the old path (Bellman: the tail of the
finite-horizon optimum is the optimum of the tail).

The optimal tracking of a step in the reference first moves the ZMP the other way (the
cart-table's non-minimum phase): by 0.76 of the step for Q = 1, R = 1e-6 (measured), so
a lean up to the front edge less the margin keeps that dip inside the back edge of a
support centred on the reference (`test_quadruped_zmp3d_vision`).

Pure functions of the plan: arrays in, arrays out (SI units, world frame).
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from optobal.control.impact import predict_impact
from optobal.robots.quadruped_zmp3d import (
    IMPACT_STIFFNESS_N_PER_M,
    LEAN_HOLD_AFTER_IMPACT_S,
    LEAN_MARGIN_M,
    TOTAL_MASS_KG,
)

from .cog import CogPlan
from .trot import TrotPlan
from .zmp import cart_table_matrices, optimal_zmp_tracking


class Lean(NamedTuple):
    """One reaction: from ``start_s`` to ``until_s`` the ZMP reference is moved by
    ``shift_m`` (3,) (horizontal, toward the ball); ``target`` is eq. 14's
    (`optobal.control.impact.CoMTarget`, along the approach from the support's origin)."""

    start_s: float
    until_s: float
    shift_m: np.ndarray
    x_com_unclamped_m: float
    clamped: bool

    @property
    def distance_m(self) -> float:
        return float(np.linalg.norm(self.shift_m))


def sample_index(plan: TrotPlan, t: float) -> int:
    """The first CoG sample at or after time t."""
    return int(math.ceil(t / plan.cog.sample_time_s - 1e-9))


def four_support_throughout(plan: TrotPlan, t0: float, t1: float) -> bool:
    """Whether the plan stands on all four feet over [t0, t1] (a dwell)."""
    tl = plan.timeline
    first_end = tl.dwell_s
    last_start = tl.dwell_s + tl.n_steps * tl.step_time_s
    return t1 < first_end or t0 >= last_start


def support_extent_m(plan: TrotPlan, t: float, direction: np.ndarray) -> tuple[float, float]:
    """(back, front) of the stance feet's contact points along ``direction`` at t [m]."""
    feet, stance = plan.foot_contacts_m(t)
    along = feet[stance] @ direction
    return float(along.min()), float(along.max())


def lean_for(
    plan: TrotPlan,
    start_s: float,
    impact_time_s: float,
    direction: np.ndarray,
    ball_mass_kg: float,
    ball_speed_m_s: float,
) -> Lean:
    """Eq. 12-14's lean for a ball of ``ball_mass_kg`` predicted to hit at
    ``impact_time_s`` at ``ball_speed_m_s`` from ``direction`` (unit, horizontal), the
    plan standing on four feet (module docstring)."""
    d = np.asarray(direction, dtype=float)
    k = sample_index(plan, start_s)
    ref = plan.cog.zmp_reference_m[k]
    x_cop = float(ref @ d)
    z_com = float(plan.cog.position_m[k, 2] - ref[2])
    pred = predict_impact(
        ball_mass_kg, ball_speed_m_s, 0.0, TOTAL_MASS_KG, IMPACT_STIFFNESS_N_PER_M,
        x_cop, z_com, support_extent_m(plan, start_s, d), LEAN_MARGIN_M,
    )  # fmt: skip
    target = pred.target
    until = impact_time_s + LEAN_HOLD_AFTER_IMPACT_S
    return Lean(start_s, until, (target.x_com - x_cop) * d, target.x_com_unclamped, target.clamped)


def shifted_cog(plan: TrotPlan, lean: Lean) -> CogPlan:
    """The plan's CoG path re-tracked (eq. 25-28) from the first sample after
    ``lean.start_s`` on the ZMP reference shifted by the lean until ``lean.until_s``."""
    cog, gait = plan.cog, plan.gait
    k0 = sample_index(plan, lean.start_s)
    if k0 >= cog.t_s.size - 1:
        return cog
    on = (cog.t_s >= cog.t_s[k0]) & (cog.t_s < lean.until_s)
    ref = cog.zmp_reference_m.copy()
    ref[on, :2] += lean.shift_m[:2]
    pos, vel, acc = cog.position_m.copy(), cog.velocity_m_s.copy(), cog.acceleration_m_s2.copy()
    jerk, zmp = cog.jerk_m_s3.copy(), cog.zmp_m.copy()
    a_d, b_d, c_d = cart_table_matrices(cog.sample_time_s, cog.omega_s2)
    for axis in (0, 1):
        if lean.shift_m[axis] == 0.0:
            continue  # this axis's path stays the plan's
        x0 = np.array([pos[k0, axis], vel[k0, axis], acc[k0, axis]])
        sol = optimal_zmp_tracking(
            x0, ref[k0:, axis], ref[-1, axis], a_d, b_d, c_d, gait.q_weight, gait.r_weight
        )
        pos[k0:, axis], vel[k0:, axis], acc[k0:, axis] = sol.states.T
        jerk[k0:, axis] = sol.jerk
        zmp[k0:, axis] = sol.output
    return dataclasses.replace(
        cog, position_m=pos, velocity_m_s=vel, acceleration_m_s2=acc, jerk_m_s3=jerk,
        zmp_reference_m=ref, zmp_m=zmp,
    )  # fmt: skip
