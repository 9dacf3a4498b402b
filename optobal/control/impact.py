"""Elastic-collision impact model and CoM target (paper 003, sec. III-B, eq. 12-14).

Chain (DESIGN.md): the ball's kinetic energy becomes spring energy of the robot's
effective stiffness at the impact point ``K_s`` (eq. 12) -> compression ``x``; eq. (13)
gives the contact time ``t``; the CoM velocity after an elastic impact,
``2 m_o v / (m_o + M)``, divided by ``t`` gives the CoM acceleration; eq. (14) places
the CoM target ``x_CoM = x_CoP + z_CoM a_CoM / g`` toward the ball, clamped so the
static CoP stays inside the support polygon with a margin.

All positions here are scalars along the approach axis, positive toward the ball;
the caller projects onto that axis (any approach azimuth).

Note: eq. (12) treats the robot as a fixed spring (all of the ball's energy is
stored), while the CoM velocity treats it as a free mass; the paper combines both
and so do we. The fixed-spring compression is the larger one (a free robot stores
only the reduced-mass share), so the contact time is an upper estimate.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from optobal.control.trigger import first_arrival_time
from optobal.runs.units import GRAVITY_M_S2

FloatArray = NDArray[np.float64]


def _positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {value}")


def _non_negative(name: str, value: float) -> None:
    if not (math.isfinite(value) and value >= 0.0):
        raise ValueError(f"{name} must be finite and >= 0, got {value}")


def impact_point_stiffness(
    contact_jacobian: ArrayLike, joint_stiffness: ArrayLike, direction: ArrayLike
) -> float:
    """Effective stiffness ``K_s`` of eq. (12) at the impact point along the approach [N/m].

    Reading: ``K_s`` is the stiffness a force along the unit approach direction ``u``
    feels at the impact point, from the joint stiffness through the point's Jacobian:
    Cartesian compliance ``C = J K_q^-1 J^T`` (m x m) and ``K_s = 1 / (u^T C u)``
    (the ``(J K^-1 J^T)^-1`` form, taken along ``u``). Gravity's destabilising stiffness
    may be included by passing ``K_q - dtau_g/dq`` (it must stay positive definite).

    Reference implementation (not called by the scheme's loop, which takes K_s as a constant
    from the contact duration, ``SchemeConfig.impact_stiffness_n_per_m``, and eq. 14's
    target as telemetry only): no loop arithmetic coincides with it.

    Args:
        contact_jacobian: translational Jacobian of the impact point w.r.t. the
            reduced link coordinates, (m, j) [m/rad] (m = 2 sagittal or 3).
        joint_stiffness: ``K_q``, (j, j) symmetric positive definite [N m/rad], e.g.
            :func:`optobal.balance.lyapunov.link_side_stiffness` (SEA springs in series
            with the motor position loop).
        direction: approach direction, (m,), any non-zero length (normalised here).
    """
    jac = np.atleast_2d(np.asarray(contact_jacobian, dtype=float))
    kq = np.atleast_2d(np.asarray(joint_stiffness, dtype=float))
    u = np.atleast_1d(np.asarray(direction, dtype=float))
    m, j = jac.shape
    if kq.shape != (j, j) or u.shape != (m,):
        raise ValueError(
            f"need contact_jacobian (m, j), joint_stiffness (j, j), direction (m,); "
            f"got {jac.shape}, {kq.shape}, {u.shape}"
        )
    norm_u = float(np.linalg.norm(u))
    if not norm_u > 0.0:
        raise ValueError("direction must be a non-zero vector")
    u = u / norm_u
    sym = 0.5 * (kq + kq.T)
    if np.linalg.eigvalsh(sym)[0] <= 0.0:
        raise ValueError("joint_stiffness must be positive definite")
    compliance = jac @ np.linalg.solve(sym, jac.T)  # (m, m) [m/N]
    c_u = float(u @ compliance @ u)
    if c_u <= 0.0:
        return math.inf  # the point cannot move along u: infinitely stiff
    return 1.0 / c_u


def compression(ball_mass_kg: float, ball_speed_mps: float, stiffness_n_per_m: float) -> float:
    """Compression ``x`` [m] from eq. (12): ``1/2 m_o v^2 = 1/2 K_s x^2``, ``x = v sqrt(m_o/K_s)``.

    Args:
        ball_mass_kg: ``m_o`` > 0 [kg].
        ball_speed_mps: impact speed ``v`` >= 0 [m/s].
        stiffness_n_per_m: ``K_s`` > 0 [N/m].
    """
    _positive("ball_mass_kg", ball_mass_kg)
    _non_negative("ball_speed_mps", ball_speed_mps)
    _positive("stiffness_n_per_m", stiffness_n_per_m)
    return ball_speed_mps * math.sqrt(ball_mass_kg / stiffness_n_per_m)


def contact_time(
    compression_m: float, ball_speed_mps: float, ball_acceleration_mps2: float = 0.0
) -> float:
    """Contact time ``t`` [s] solving eq. (13), ``x = v t + 1/2 a t^2``.

    Reading: ``v`` and ``a`` are the ball's speed and acceleration toward the robot
    (from perception, sec. III-A); the root is the smallest non-negative one
    (``t = x / v`` for ``a = 0``). ``inf`` when the ball cannot cover ``x`` (it stops
    short or does not approach).

    Args:
        compression_m: ``x`` from eq. (12), >= 0 [m].
        ball_speed_mps: ``v`` [m/s].
        ball_acceleration_mps2: ``a`` [m/s^2].
    """
    return first_arrival_time(compression_m, ball_speed_mps, ball_acceleration_mps2)


def com_velocity_after_impact(
    ball_mass_kg: float, ball_speed_mps: float, robot_mass_kg: float
) -> float:
    """CoM velocity after a 1-D elastic impact on a free robot, ``2 m_o v / (m_o + M)`` [m/s].

    Args:
        ball_mass_kg: ``m_o`` > 0 [kg].
        ball_speed_mps: ``v`` >= 0 [m/s].
        robot_mass_kg: ``M`` > 0 [kg].
    """
    _positive("ball_mass_kg", ball_mass_kg)
    _non_negative("ball_speed_mps", ball_speed_mps)
    _positive("robot_mass_kg", robot_mass_kg)
    return 2.0 * ball_mass_kg * ball_speed_mps / (ball_mass_kg + robot_mass_kg)


def com_acceleration(com_velocity_mps: float, contact_time_s: float) -> float:
    """CoM acceleration of sec. III-B, ``a_CoM = v_CoM / t`` [m/s^2]; 0 if v_CoM = 0 or t = inf."""
    _non_negative("com_velocity_mps", com_velocity_mps)
    if math.isnan(contact_time_s) or contact_time_s < 0.0:
        raise ValueError(f"contact_time_s must be >= 0 [s] (inf allowed), got {contact_time_s}")
    if com_velocity_mps == 0.0 or math.isinf(contact_time_s):
        return 0.0
    if contact_time_s == 0.0:
        raise ValueError("contact_time_s must be > 0 [s] when com_velocity_mps > 0")
    return com_velocity_mps / contact_time_s


class CoMTarget(NamedTuple):
    """CoM target of eq. (14), along the approach axis (positive toward the ball) [m]."""

    x_com: float  # target CoM ground projection, clamped [m]
    x_com_unclamped: float  # x_CoP + z_CoM a_CoM / g [m]
    clamped: bool  # True when the polygon limit cut the lean


def com_target(
    x_cop_m: float,
    z_com_m: float,
    com_acceleration_mps2: float,
    polygon_extent_m: tuple[float, float],
    margin_m: float,
    gravity_mps2: float = GRAVITY_M_S2,
) -> CoMTarget:
    """CoM target of eq. (14), ``x_CoM = x_CoP + z_CoM a_CoM / g``, clamped to the polygon.

    The lean is toward the ball (positive axis), so the CoP starts near the edge the
    ball comes from and has the whole polygon to travel when the impact pushes the
    robot back. In the reached static posture the CoP lies under the CoM, so the target
    is clamped to ``[back + margin, front - margin]`` to keep that CoP inside.

    Args:
        x_cop_m: current CoP along the axis (from the foot F/T sensors) [m].
        z_com_m: CoM height ``z_CoM`` > 0 [m].
        com_acceleration_mps2: ``a_CoM`` >= 0 from :func:`com_acceleration` [m/s^2].
        polygon_extent_m: ``(back, front)`` support-polygon limits along the axis [m],
            same origin as ``x_cop_m``; ``front - back > 2 margin``.
        margin_m: distance to keep from the polygon edges, >= 0 [m].
        gravity_mps2: ``g`` > 0 [m/s^2] (default: the simulation's, MuJoCo's 9.81).
    """
    if not math.isfinite(x_cop_m):
        raise ValueError(f"x_cop_m must be finite, got {x_cop_m}")
    _positive("z_com_m", z_com_m)
    _non_negative("com_acceleration_mps2", com_acceleration_mps2)
    _non_negative("margin_m", margin_m)
    _positive("gravity_mps2", gravity_mps2)
    back, front = (float(v) for v in polygon_extent_m)
    if not (math.isfinite(back) and math.isfinite(front) and front - back > 2.0 * margin_m):
        raise ValueError(
            f"polygon_extent_m must be finite (back, front) with front - back > 2 * margin_m "
            f"= {2.0 * margin_m}, got {polygon_extent_m}"
        )
    raw = x_cop_m + z_com_m * com_acceleration_mps2 / gravity_mps2
    lo, hi = back + margin_m, front - margin_m
    target = min(max(raw, lo), hi)
    return CoMTarget(target, raw, target != raw)


class ImpactPrediction(NamedTuple):
    """The chain of eq. (12)-(14) for one predicted impact."""

    compression_m: float  # x, eq. (12) [m]
    contact_time_s: float  # t, eq. (13) [s]
    com_velocity_mps: float  # 2 m_o v / (m_o + M) [m/s]
    com_acceleration_mps2: float  # v_CoM / t [m/s^2]
    target: CoMTarget  # eq. (14), clamped


def predict_impact(
    ball_mass_kg: float,
    ball_speed_mps: float,
    ball_acceleration_mps2: float,
    robot_mass_kg: float,
    stiffness_n_per_m: float,
    x_cop_m: float,
    z_com_m: float,
    polygon_extent_m: tuple[float, float],
    margin_m: float,
    gravity_mps2: float = GRAVITY_M_S2,
) -> ImpactPrediction:
    """Eq. (12) -> (13) -> elastic CoM velocity -> (14): the CoM target for a predicted impact.

    Arguments as in :func:`compression`, :func:`contact_time`,
    :func:`com_velocity_after_impact` and :func:`com_target`. A ball speed of 0 gives
    no lean (``x_CoM = x_CoP`` up to the clamp).
    """
    x = compression(ball_mass_kg, ball_speed_mps, stiffness_n_per_m)
    t = contact_time(x, ball_speed_mps, ball_acceleration_mps2) if x > 0.0 else math.inf
    v_com = com_velocity_after_impact(ball_mass_kg, ball_speed_mps, robot_mass_kg)
    a_com = com_acceleration(v_com, t)
    target = com_target(x_cop_m, z_com_m, a_com, polygon_extent_m, margin_m, gravity_mps2)
    return ImpactPrediction(x, t, v_com, a_com, target)
