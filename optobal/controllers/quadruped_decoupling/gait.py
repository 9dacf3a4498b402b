"""Velocity adjustment (paper 000, section 3): landing point, swing trajectories, foot
VMC and the region-intervention area N, as pure functions.

Positions are in {B} (origin at the CoM, world axes) [m], times [s], velocities [m/s].
"""

from __future__ import annotations

import numpy as np

from .params import VmcGains


def distance_factor(
    speed_m_s: float,
    commanded_speed_m_s: float,
    factors: tuple[float, float, float] = (0.85, 0.75, 0.55),
    slow_fraction: float = 0.5,
) -> float:
    """The distance-regulating factor S of eq. 24 from Table III's three values.

    Reading (Table III lists "S 0.85, 0.75, 0.55" and the text says "the value
    decreases along with the decreasing speed"): S is scheduled on the present CoM
    speed ^B V_XCoM, the same speed eq. 24 multiplies. At or above the commanded speed
    S = 0.85 (land further ahead: slow down); from ``slow_fraction`` of it up to it
    S = 0.75; below that S = 0.55 (land closer: speed up). For the inverted pendulum of
    this robot (h = 0.6 m, 0.5 s stance) the landing point that keeps the speed is
    S = tanh(w T/2) / (w T/2) = 0.76 with w = sqrt(g / h), so 0.75 is the holding value
    and the other two brake or push.

    Args:
        speed_m_s: ^B V_XCoM now [m/s].
        commanded_speed_m_s: the desired average speed [m/s], >= 0.
        factors: (fast, nominal, slow) values of S.
        slow_fraction: boundary of the slow band as a fraction of the commanded speed.
    """
    fast, nominal, slow = factors
    if speed_m_s >= commanded_speed_m_s:
        return fast
    if speed_m_s >= slow_fraction * commanded_speed_m_s:
        return nominal
    return slow


def landing_offset(speed_m_s: float, stance_s: float, factor_s: float) -> float:
    """Eq. 24: ^B X_footT = S (^B V_XCoM T_stance / 2), ahead of ^B O_fx [m]."""
    return factor_s * speed_m_s * stance_s / 2.0


def _hermite(
    t: float, t0: float, t1: float, x0: float, v0: float, x1: float, v1: float
) -> tuple[float, float]:
    """Cubic through (t0, x0, v0) and (t1, x1, v1): position and velocity at t."""
    h = t1 - t0
    s = (t - t0) / h
    h00 = 2 * s**3 - 3 * s**2 + 1
    h10 = s**3 - 2 * s**2 + s
    h01 = -2 * s**3 + 3 * s**2
    h11 = s**3 - s**2
    pos = h00 * x0 + h10 * h * v0 + h01 * x1 + h11 * h * v1
    d00 = (6 * s**2 - 6 * s) / h
    d10 = 3 * s**2 - 4 * s + 1
    d01 = (-6 * s**2 + 6 * s) / h
    d11 = 3 * s**2 - 2 * s
    vel = d00 * x0 + d10 * v0 + d01 * x1 + d11 * v1
    return float(pos), float(vel)


def swing_x(
    t: float, t_fly: float, x_lift: float, v_lift: float, x_land: float
) -> tuple[float, float]:
    """Swing-foot x in {B}, eq. 25 as read from its boundary conditions: (x, dx/dt).

    - 0 <= t < T/4: x_lift + v t - (4 v / T) t^2: leaves with the foot's velocity at the
      switch v and is back over the lift-off point at T/4 with velocity -v;
    - T/4 <= t < 3T/4: the cubic from (x_lift, -v) to (x_land, 0);
    - t >= 3T/4: x_land, at rest in {B}.

    With x measured from the lift-off point and v the printed V_CoMx0, these are the
    printed eq. 25 coefficients (a3 = (-4 T v - 16 X) / T^3, ..., a0 = (9 T v + 16 X) / 16
    on the middle piece with t from the swing start). Reading: v is the foot's velocity
    in {B} at the switch, -V_CoMx0 for a foot that stood still on the ground, so that the
    swing starts without a velocity jump; the caller passes it.

    Args:
        t: time since the swing started [s].
        t_fly: swing duration T_fly [s].
        x_lift: foot x in {B} at the switch [m].
        v_lift: foot x velocity in {B} at the switch [m/s].
        x_land: ^B O_fx + ^B X_footT, the landing point (eq. 26) [m].
    """
    quarter = t_fly / 4.0
    if t < quarter:
        return x_lift + v_lift * t - 4.0 * v_lift / t_fly * t * t, v_lift - 8.0 * v_lift / t_fly * t
    if t < 3.0 * quarter:
        return _hermite(t, quarter, 3.0 * quarter, x_lift, -v_lift, x_land, 0.0)
    return float(x_land), 0.0


def swing_z(
    t: float, t_fly: float, z_lift: float, z_top: float, z_land: float, q: float
) -> tuple[float, float]:
    """Swing-foot z in {B}, eq. 27 as read from its boundary conditions: (z, dz/dt).

    - 0 <= t < T/2: the cubic from (z_lift, 0) to (z_top, 0) (the printed first piece:
      16 (Z0 - ZT) / T^3 t^3 + 12 (ZT - Z0) / T^2 t^2 + Z0);
    - T/2 <= t < Q T: the cubic from (z_top, 0) to (z_land, 0). The printed second piece
      is a quadratic that reaches Z0 only at t = T and then jumps to Z0 at Q T; the
      cubic keeps the stated end point Q T with zero landing velocity;
    - t >= Q T: z_land.

    Args:
        t: time since the swing started [s]; t_fly: T_fly [s].
        z_lift: foot z at the switch; z_top: the lift height Z_footT; z_land: ^B O_fz [m].
        q: Table III time factor Q, in (0.5, 1].
    """
    half = t_fly / 2.0
    if t < half:
        return _hermite(t, 0.0, half, z_lift, 0.0, z_top, 0.0)
    if t < q * t_fly:
        return _hermite(t, half, q * t_fly, z_top, 0.0, z_land, 0.0)
    return float(z_land), 0.0


def foot_vmc_force(
    position_desired_m: np.ndarray,
    velocity_desired_m_s: np.ndarray,
    position_m: np.ndarray,
    velocity_m_s: np.ndarray,
    gains: VmcGains,
) -> np.ndarray:
    """Eq. 28: ^B F_fvmc = K_pf (P_d(t) - P) + B_pf (V_d(t) - V) per axis (3,) [N].

    P, V: the foot's current position and velocity in {B} (the printed "initial
    positions" read as the measured ones: a VMC spring acts on the present error).
    """
    g = gains
    k = np.array([g.k_pfx, g.k_pfy, g.k_pfz])
    b = np.array([g.b_pfx, g.b_pfy, g.b_pfz])
    return k * (np.asarray(position_desired_m) - position_m) + b * (
        np.asarray(velocity_desired_m_s) - velocity_m_s
    )


def _line_y(x: float, xa: float, ya: float, xb: float, yb: float) -> float:
    return (yb - ya) / (xb - xa) * (x - xa) + ya


def in_region(
    point_m: np.ndarray,
    foot_i_m: np.ndarray,
    foot_j_m: np.ndarray,
    dy_m: float,
    dy_prime_m: float,
) -> bool:
    """Whether a point lies in the intervention area N = N1 & N2 (eq. 30, Fig. 8).

    N1: the parallelogram between Line 1, through (d_xi, d_yi - dy) and (d_xj, d_yj), and
    Line 2, through (d_xi, d_yi) and (d_xj, d_yj + dy) (eq. 30 with d_yi' = d_yi - dy,
    d_yj' = d_yj + dy and d_x' = d_x), closed by the two dy-long sides at the feet: a
    band of vertical width dy around the diagonal, centred on MP. N2: the rectangle
    between the feet in x with |y| < dy'. (The paper prints "d_x1 < x < d_x3", empty for
    d_x1 > d_x3; read as "between".) Only x and y of the arguments are used.

    Args:
        point_m: the point in {B}; the CMPG is the origin of {B} (x, y = 0, 0).
        foot_i_m, foot_j_m: stance feet i and i+2 in {B} [m].
        dy_m: Table III delta y [m]; dy_prime_m: Table III delta y' [m].
    """
    x, y = float(point_m[0]), float(point_m[1])
    xi, yi = float(foot_i_m[0]), float(foot_i_m[1])
    xj, yj = float(foot_j_m[0]), float(foot_j_m[1])
    if xi == xj:
        return False  # feet side by side: no diagonal, no area
    if not (min(xi, xj) < x < max(xi, xj)):
        return False
    y1 = _line_y(x, xi, yi - dy_m, xj, yj)
    y2 = _line_y(x, xi, yi, xj, yj + dy_m)
    in_n1 = min(y1, y2) <= y <= max(y1, y2)
    in_n2 = -dy_prime_m < y < dy_prime_m
    return in_n1 and in_n2
