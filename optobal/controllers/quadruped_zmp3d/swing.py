"""Swing-foot paths of paper 002 (eq. 29-34): clamped cubic splines through waypoints.

A swing from P_i to P_f passes through three waypoints (eq. 29): the apex P_mid,
swing_height_m above the chord's midpoint along the chord's normal in the vertical
plane (eq. 30-31), and the midpoints P_midi, P_midf between it and the ends (eq. 32).
Four cubics, one per quarter of the swing time, continuous in position, velocity and
acceleration at the waypoints and at rest at both ends (eq. 33-34): exactly a clamped
cubic spline.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from .terrain import Terrain

# Largest number of times a waypoint is raised to clear the terrain before giving up,
# and the least raise per try [m] (300 tries span more than the 1 m apex limit).
MAX_LIFT_ITERATIONS = 300
LIFT_STEP_M = 0.005
# Samples per swing used to check clearance (1 mm of travel per sample for a 0.16 m
# swing; features finer than this are below the height field's 1 cm grid anyway).
CLEARANCE_SAMPLES = 200


def clamped_spline(times_s: np.ndarray, waypoints_m: np.ndarray) -> CubicSpline:
    """Piecewise cubic through ``waypoints_m`` (K, d) at ``times_s`` (K,), C2 at the
    interior waypoints, zero velocity at both ends (eq. 33-34)."""
    return CubicSpline(
        np.asarray(times_s, float), np.asarray(waypoints_m, float), axis=0, bc_type="clamped"
    )


def swing_waypoints(
    p_start: np.ndarray,
    p_end: np.ndarray,
    height_m: float,
    vertical_landing: bool = False,
    lift_m: float | np.ndarray = 0.0,
) -> np.ndarray:
    """The five waypoints [P_i, P_midi, P_mid, P_midf, P_f] (5, 3) of eq. 29-32.

    P_mid = (P_i + P_f) / 2 + h n, n the unit normal of the chord in the vertical plane
    containing it (eq. 30: n = (-sin theta_i, cos theta_i) in x-z, theta_i the chord's
    angle of eq. 31); n = z for a vertical-plane-free (purely vertical) chord; P_midi,
    P_midf the midpoints of eq. 32. lift_m (ours, 0 in the paper: "the waypoints are
    selected based on this [terrain] equation"), a number or one per interior waypoint
    (3,), then raises P_midi, P_mid, P_midf straight up: on a steep chord (eq. 35's
    risers, up to 60 degrees) a larger h along n would move the apex backwards, behind
    the lift-off point, by h sin theta_i.
    """
    p0 = np.asarray(p_start, dtype=float)
    p1 = np.asarray(p_end, dtype=float)
    chord = p1 - p0
    ez = np.array([0.0, 0.0, 1.0])
    length = float(np.linalg.norm(chord))
    if length < 1e-12:
        normal = ez
    else:
        u = chord / length
        normal = ez - (ez @ u) * u
        nn = float(np.linalg.norm(normal))
        normal = ez if nn < 1e-9 else normal / nn
    mid = 0.5 * (p0 + p1) + height_m * normal
    mid_f = 0.5 * (mid + p1)
    if vertical_landing:
        # Ours (not the paper's): P_midf straight above P_f, so the last quarter of the
        # swing comes down nearly vertically and an early touch-down lands on target.
        mid_f[:2] = p1[:2]
    wps = np.array([p0, 0.5 * (p0 + mid), mid, mid_f, p1])
    wps[1:4, 2] += np.broadcast_to(np.asarray(lift_m, dtype=float), (3,))
    return wps


def constant_velocity_warp(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time warp s(tau) on [0, 1] of Table 2's method 2 ("a constant velocity path"):
    constant acceleration over the first quarter, constant speed 4/3 over the middle
    half, constant deceleration over the last quarter; s(0) = 0, s(1) = 1, s'(0) =
    s'(1) = 0. Returns s, ds/dtau, d2s/dtau2."""
    tau = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    b, v = 0.25, 1.0 / 0.75
    a = v / b
    s = np.where(
        tau < b,
        0.5 * a * tau**2,
        np.where(tau <= 1.0 - b, 0.5 * a * b * b + v * (tau - b), 1.0 - 0.5 * a * (1.0 - tau) ** 2),
    )
    ds = np.where(tau < b, a * tau, np.where(tau <= 1.0 - b, v, a * (1.0 - tau)))
    dds = np.where(tau < b, a, np.where(tau <= 1.0 - b, 0.0, -a))
    return s, ds, dds


@dataclass(frozen=True)
class SwingPath:
    """One foot's swing: spline of the foot contact point over [t_start_s, t_end_s]."""

    t_start_s: float
    t_end_s: float
    waypoints_m: np.ndarray
    height_m: float
    spline: CubicSpline
    profile: str = "spline"
    lift_m: float = 0.0  # largest extra vertical raise of a waypoint (``swing_waypoints``)

    @property
    def waypoint_times_s(self) -> np.ndarray:
        return np.linspace(self.t_start_s, self.t_end_s, 5)

    def __call__(self, t: float | np.ndarray, nu: int = 0) -> np.ndarray:
        """Position (nu=0), velocity (1) or acceleration (2) at t, clipped to the swing.

        profile "constant_velocity": the spline's path at time t0 + s(tau) (t1 - t0),
        tau the swing phase, s from ``constant_velocity_warp`` (chain rule for nu > 0).
        """
        tc = np.clip(t, self.t_start_s, self.t_end_s)
        if self.profile == "spline":
            return self.spline(tc, nu)
        dur = self.t_end_s - self.t_start_s
        s, ds, dds = constant_velocity_warp((tc - self.t_start_s) / dur)
        tw = self.t_start_s + s * dur
        if nu == 0:
            return self.spline(tw)
        d1 = self.spline(tw, 1)
        ds_ = np.asarray(ds)[..., None] if np.ndim(tw) else ds
        if nu == 1:
            return d1 * ds_
        dds_ = np.asarray(dds)[..., None] if np.ndim(tw) else dds
        return self.spline(tw, 2) * ds_**2 + d1 * dds_ / dur


def plan_swing(
    p_start: np.ndarray,
    p_end: np.ndarray,
    t_start_s: float,
    t_end_s: float,
    terrain: Terrain,
    swing_height_m: float = 0.1,
    clearance_m: float = 0.02,
    foot_radius_m: float = 0.0,
    vertical_landing: bool = False,
    profile: str = "spline",
) -> SwingPath:
    """Swing path from p_start to p_end (contact points on the terrain) over
    [t_start_s, t_end_s], clearing the terrain.

    Starts with swing_height_m (Table 1: h = 0.1 m). The path must stay above the
    terrain by clearance_m x min(1, (phase / 0.25)^2), phase being the time from the
    nearer end as a fraction of the swing: full clearance between the quarter
    waypoints, shrinking quadratically (as the path does, leaving and meeting the
    ground at rest) to zero at the ends. Where it does not, the interior waypoint
    nearest in time to the worst deficit is raised straight up (``lift_m``) by that
    deficit (at least LIFT_STEP_M) and the spline recomputed, until it clears (the
    paper picks waypoints "based on the terrain equation" without a rule: this rule is
    ours; raising only the waypoint next to the obstacle keeps the rest of the path,
    and the foot, low: on eq. 35 a raised apex brings the foot within the knee's full
    fold of its hip).
    Heights are those of the terrain dilated by foot_radius_m (its highest point
    within that horizontal distance), so that a foot sphere travelling past a step
    edge does not catch it. Raises ValueError if no apex up to 1 m above the chord
    clears.
    """
    if not t_end_s > t_start_s:
        raise ValueError(f"t_end_s must exceed t_start_s, got {t_start_s}, {t_end_s}")
    times = np.linspace(t_start_s, t_end_s, 5)
    ts = np.linspace(t_start_s, t_end_s, CLEARANCE_SAMPLES)[1:-1]
    tr = ts
    if profile == "constant_velocity":  # the clearance rule follows the path, not the clock
        s, _, _ = constant_velocity_warp((ts - t_start_s) / (t_end_s - t_start_s))
        tr = t_start_s + s * (t_end_s - t_start_s)
    required = required_clearance_m(tr, t_start_s, t_end_s, clearance_m)
    h = swing_height_m
    lift = np.zeros(3)
    phase = (tr - t_start_s) / (t_end_s - t_start_s)
    for _ in range(MAX_LIFT_ITERATIONS):
        wps = swing_waypoints(p_start, p_end, h, vertical_landing, lift)
        spline = clamped_spline(times, wps)
        path = SwingPath(t_start_s, t_end_s, wps, h, spline, profile)(ts)
        gap = path[:, 2] - dilated_height_m(terrain, path[:, 0], path[:, 1], foot_radius_m)
        short = required - gap
        worst = int(np.argmax(short))
        if short[worst] <= 0.0:
            return SwingPath(t_start_s, t_end_s, wps, h, spline, profile, float(lift.max()))
        nearest = int(np.clip(np.rint(4.0 * phase[worst]) - 1, 0, 2))
        lift[nearest] += max(float(short[worst]), LIFT_STEP_M)
        if h + lift.max() > 1.0:
            break
    raise ValueError(
        f"no swing path from {np.round(p_start, 3)} to {np.round(p_end, 3)} clears the "
        f"terrain by {clearance_m} m with an apex below 1 m"
    )


def dilated_height_m(terrain: Terrain, x: np.ndarray, y: np.ndarray, radius_m: float) -> np.ndarray:
    """Highest terrain point within radius_m of (x, y) [m], sampled on a 9-point
    stencil (centre, 4 axis and 4 diagonal points at radius_m)."""
    z = terrain.height(x, y)
    if radius_m <= 0.0:
        return z
    for ang in np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False):
        z = np.maximum(z, terrain.height(x + radius_m * np.cos(ang), y + radius_m * np.sin(ang)))
    return z


def required_clearance_m(
    t: np.ndarray, t_start_s: float, t_end_s: float, clearance_m: float
) -> np.ndarray:
    """Clearance demanded of a swing path at times t [m] (see ``plan_swing``)."""
    phase = np.minimum(t - t_start_s, t_end_s - t) / (t_end_s - t_start_s)
    return clearance_m * np.minimum(1.0, (np.clip(phase, 0.0, None) / 0.25) ** 2)


def swing_clearance_m(path: SwingPath, terrain: Terrain, n: int = CLEARANCE_SAMPLES) -> np.ndarray:
    """Height of the path above the terrain at n evenly spaced times [m]."""
    ts = np.linspace(path.t_start_s, path.t_end_s, n)
    p = path(ts)
    return p[:, 2] - terrain.height(p[:, 0], p[:, 1])
