"""The E-FSM biped's pre-impact reaction (ours, issue 20): the capture point moved toward
the ball by a CoM shift of the OS-WBC's CoM task, before a seen ball hits.

Which knob, and why (docs/controllers/biped_efsm.md, "Vision-triggered variant"): the
protocol's ball comes from ahead, along the sagittal axis. Paper 001's capture-point
machinery (eq. 2-4, Table I) acts along x of O_w, toward the other foot: lateral for a
robot standing or stepping in place. Sagittally the robot is held by the OS-WBC's task 2,
which regulates the CoM along y of O_w to 0, over the support sole (eq. 11). So the
reaction shifts that reference toward the ball; the E-FSM's own law is left as it is.

How far: paper 003's eq. 14 (x_CoM = x_CoP + z a / g) saturates at the polygon's edge for
any realistic stiffness; its capture-point form (docs/balance.md, the humanoid's reading)
asks for the lean that keeps the post-impact capture point x_CoM + (v - dv) / omega inside
the back edge by `LEAN_MARGIN_M`, with dv = 2 m_b v / (m_b + M) the elastic CoM velocity
of eq. 12-14 (`optobal.control.impact.com_velocity_after_impact`), clamped so that the
static CoP under the leaned CoM stays `LEAN_MARGIN_M` inside the front edge.

How: the CoM reference follows the time-optimal shape of the linear inverted pendulum
with a bounded CoP (`lean_profile`, the shape of the humanoid's lean): the CoP
`LEAN_MARGIN_M` inside the back edge until the capture point reaches the target, then
under the target. The capture point is where it should be at the end of phase 1, before
the CoM: that is the knob's effect the trigger's t_res is measured for (`calibration`).
After the predicted impact the reference is held `HOLD_AFTER_IMPACT_S`, then returns to
nominal along a quintic of `RETURN_S` (`return_profile`).

All positions here are along the approach axis u (unit, world, from the robot toward the
ball), relative to the CoM where the lean starts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from optobal.control.impact import com_velocity_after_impact
from optobal.controllers.biped_efsm.state import Array
from optobal.robots.biped_efsm import FOOT_LENGTH_M, FOOT_WIDTH_M

#: How far the planned CoP stays inside the support polygon's edges [m]: the static CoP of
#: the leaned posture, and the CoP of the lean's phase 1. Twice the OS-WBC's own balancing
#: margin (`WbcParams.polygon_margin_m`, 0.02 m, Fig. 16), so that the planned CoP never
#: engages eq. 23-29 by itself and the tracking error has 0.02 m before it does.
LEAN_MARGIN_M = 0.04
#: How long the lean is held after the predicted impact before the reference returns [s]:
#: about 1.5 LIPM time constants (1 / omega = 0.31 s at z = 0.95 m), the time in which the
#: post-impact CoM motion is stopped or lost.
HOLD_AFTER_IMPACT_S = 0.5
#: Duration of the return to nominal [s]. A robot leaned to its front margin has no room
#: ahead of the CoM for the CoP that would pull it back fast: the quintic's peak
#: acceleration 5.77 D / T^2 for the full 0.11 m lean asks a CoP 0.015 m ahead of the CoM
#: (z a / g), inside the margin.
RETURN_S = 2.0


def lean_profile(
    t_s: float, distance_m: float, omega: float, push_m: float
) -> tuple[float, float, float]:
    """The CoM reference (position [m], velocity [m/s], acceleration [m/s^2]) `t_s` after
    the start of a lean of `distance_m` from rest: the linear inverted pendulum x'' =
    omega^2 (x - p) with phase 1's CoP `push_m` behind the start, x = push (cosh(omega t)
    - 1), until the capture point x + x' / omega reaches the target (t1 = ln(1 + D / push)
    / omega), then phase 2's CoP under the target, x = D + (x1 - D) e^(-omega (t - t1)):
    the capture point stays on the target and the CoM converges to it without overshoot."""
    if t_s <= 0.0 or distance_m <= 0.0:
        return 0.0, 0.0, 0.0
    if not (push_m > 0.0 and omega > 0.0):
        raise ValueError(f"push_m={push_m!r}, omega={omega!r}: both must be > 0")
    t1 = math.log(1.0 + distance_m / push_m) / omega
    if t_s <= t1:
        w = omega * t_s
        return (push_m * (math.cosh(w) - 1.0), push_m * omega * math.sinh(w),
                push_m * omega**2 * math.cosh(w))  # fmt: skip
    x1 = push_m * (math.cosh(omega * t1) - 1.0)
    e = (x1 - distance_m) * math.exp(-omega * (t_s - t1))
    return distance_m + e, -omega * e, omega**2 * e


def return_profile(t_s: float, distance_m: float, duration_s: float) -> tuple[float, float, float]:
    """From `distance_m` back to 0 along a quintic (minimum jerk) of `duration_s`, at rest
    at both ends: (position [m], velocity [m/s], acceleration [m/s^2])."""
    u = min(max(t_s / duration_s, 0.0), 1.0)
    s = u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
    ds = 30.0 * u**2 * (1.0 - u) ** 2 / duration_s
    dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / duration_s**2
    return distance_m * (1.0 - s), -distance_m * ds, -distance_m * dds


def support_extent(soles: list[tuple[Array, Array]], u: Array) -> tuple[float, float]:
    """(back, front) of the loaded soles along the horizontal unit vector u [m] (world
    positions projected on u): the extreme corners of the soles (`FOOT_LENGTH_M` x
    `FOOT_WIDTH_M`, each given as (centre (3,), rotation (3, 3)))."""
    along = [
        float(u @ (pos + rot @ np.array([sx * FOOT_LENGTH_M, sy * FOOT_WIDTH_M, 0.0])))
        for pos, rot in soles
        for sx in (-0.5, 0.5)
        for sy in (-0.5, 0.5)
    ]
    return min(along), max(along)


def lean_distance(com_m: float, extent: tuple[float, float], dv_m_s: float, omega: float) -> float:
    """How far to lean toward the ball [m] (module docstring): the CoM target
    back + margin + dv / omega (the post-impact capture point at the back margin), at
    least where the CoM is, at most front - margin; minus where the CoM is."""
    back, front = extent
    target = min(max(back + LEAN_MARGIN_M + dv_m_s / omega, com_m), front - LEAN_MARGIN_M)
    return max(target - com_m, 0.0)


@dataclass(frozen=True)
class LeanPlan:
    """One lean toward the ball and its return (module docstring).

    start_s: when the lean starts [s]; distance_m: how far (>= 0) [m]; push_m: phase 1's
    CoP behind the start [m]; return_s: when the return starts [s]; direction: u (3,).
    """

    start_s: float
    distance_m: float
    push_m: float
    return_s: float
    omega: float
    direction: Array

    def along(self, t_s: float) -> tuple[float, float, float]:
        """The reference's (position, velocity, acceleration) along u at `t_s`."""
        if t_s < self.return_s:
            return lean_profile(t_s - self.start_s, self.distance_m, self.omega, self.push_m)
        x, v, a = lean_profile(self.return_s - self.start_s, self.distance_m, self.omega,
                               self.push_m)  # fmt: skip
        # the return starts where the lean is (at rest once converged; e^(-omega t) close)
        return return_profile(t_s - self.return_s, x, RETURN_S)

    def shift(self, t_s: float) -> tuple[Array, Array, Array]:
        """The CoM task's shift at `t_s` (`EfsmWalkingController.com_shift`), world."""
        x, v, a = self.along(t_s)
        u = self.direction
        return x * u, v * u, a * u


def plan_lean(
    start_s: float,
    impact_s: float,
    com_m: float,
    extent: tuple[float, float],
    ball_mass_kg: float,
    ball_speed_m_s: float,
    robot_mass_kg: float,
    omega: float,
    direction: Array,
) -> LeanPlan:
    """The lean for a ball of `ball_mass_kg` predicted to hit at `impact_s` at
    `ball_speed_m_s`, for a CoM at `com_m` along u with the support `extent` (module
    docstring); phase 1's CoP at the back margin."""
    dv = com_velocity_after_impact(ball_mass_kg, ball_speed_m_s, robot_mass_kg)
    distance = lean_distance(com_m, extent, dv, omega)
    push = com_m - (extent[0] + LEAN_MARGIN_M)
    if not push > 0.0:
        raise ValueError(f"the CoM ({com_m:.3f} m) is not inside the back margin "
                         f"({extent[0] + LEAN_MARGIN_M:.3f} m) along the approach")  # fmt: skip
    return LeanPlan(start_s, distance, push, impact_s + HOLD_AFTER_IMPACT_S, omega,
                    np.asarray(direction, dtype=float))  # fmt: skip
