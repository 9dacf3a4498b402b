"""Trot footholds, 3D ZMP reference path and CoG path of paper 002 (eq. 16-24).

Legs are indexed 0..3 = paper legs 1..4 (LF, LH, RH, RF); trot diagonals are
(0, 2) (paper 1-3) and (1, 3) (paper 2-4). World frame, z up, robot faces +x.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .params import DIAGONAL_13, DIAGONAL_24, DIAGONALS, GaitParams, RobotGeometry
from .terrain import Terrain
from .zmp import cart_table_matrices, optimal_zmp_tracking

# Two diagonals whose z at the common x-y point differ by less than this are taken as
# intersecting 3D lines [m] (well below any terrain feature we model).
SKEW_TOLERANCE_M = 1e-9

# A foothold is "on an edge" when the terrain within edge_margin_m deviates from the
# plane through the foothold (its local gradient) by more than this [m]: a third of the
# 2 cm foot radius, so the sphere rests on one planar patch.
EDGE_TOLERANCE_M = 0.007
# Footholds on an edge are moved along x by up to this much, in 1 cm steps [m].
EDGE_SEARCH_M = 0.12
EDGE_SEARCH_STEP_M = 0.01

# Largest hip-to-foot-centre distance the planner allows, as a fraction of the
# straight leg: keeps the knee off its singular straight pose.
REACH_FRACTION = 0.95


@dataclass(frozen=True)
class FootstepPlan:
    """Footholds of a trot: contact points [m] before and after every step.

    footholds: (n_steps + 1, 4, 3); footholds[0] is the initial stance, footholds[k]
    the stance after step k. swing_pairs[k - 1] is the diagonal swinging in step k;
    the other two feet must not move in that step.
    """

    footholds: np.ndarray
    swing_pairs: tuple[tuple[int, int], ...]

    def __post_init__(self) -> None:
        f = np.asarray(self.footholds, dtype=float)
        if f.ndim != 3 or f.shape[1:] != (4, 3) or f.shape[0] < 2:
            raise ValueError(f"footholds must have shape (n_steps + 1, 4, 3), got {f.shape}")
        if not np.all(np.isfinite(f)):
            raise ValueError("footholds must be finite")
        if len(self.swing_pairs) != f.shape[0] - 1:
            raise ValueError(
                f"swing_pairs needs one pair per step ({f.shape[0] - 1}), "
                f"got {len(self.swing_pairs)}"
            )
        for k, pair in enumerate(self.swing_pairs):
            if tuple(pair) not in DIAGONALS:
                raise ValueError(
                    f"swing_pairs[{k}] must be a trot diagonal {DIAGONALS}, got {pair}"
                )
            stance = stance_pair(pair)
            if not np.allclose(f[k + 1, list(stance)], f[k, list(stance)]):
                raise ValueError(f"stance feet {stance} move during step {k + 1}")
        f.setflags(write=False)
        object.__setattr__(self, "footholds", f)

    @property
    def n_steps(self) -> int:
        return len(self.swing_pairs)


def stance_pair(swing: tuple[int, int]) -> tuple[int, int]:
    """The supporting diagonal while ``swing`` swings."""
    return DIAGONAL_24 if tuple(swing) == DIAGONAL_13 else DIAGONAL_13


def max_step_length_m(geometry: RobotGeometry, gait: GaitParams) -> float:
    """Longest horizontal foot displacement in one swing [m].

    A foot must be reachable from its hip both at lift-off and at touch-down; with the
    hip about cog_height_m above the ground, the horizontal reach on either side of the
    hip is sqrt(L^2 - h^2), L = REACH_FRACTION x leg length.
    """
    reach = REACH_FRACTION * geometry.leg_length_m
    h = gait.cog_height_m - geometry.foot_radius_m
    if h >= reach:
        raise ValueError(
            f"cog_height_m={gait.cog_height_m} leaves no reach for a {reach:.3f} m leg"
        )
    return 2.0 * float(np.sqrt(reach * reach - h * h))


def validate_footstep_plan(plan: FootstepPlan, geometry: RobotGeometry, gait: GaitParams) -> None:
    """Raise ValueError if a swing is longer than the leg can reach."""
    limit = max_step_length_m(geometry, gait)
    for k, pair in enumerate(plan.swing_pairs):
        for leg in pair:
            d = plan.footholds[k + 1, leg, :2] - plan.footholds[k, leg, :2]
            length = float(np.hypot(*d))
            if length > limit:
                raise ValueError(
                    f"infeasible footstep plan: step {k + 1} moves leg {leg + 1} by "
                    f"{length:.3f} m, longer than the leg reach allows ({limit:.3f} m)"
                )


def foothold_on_edge(terrain: Terrain, x_m: float, y_m: float, margin_m: float) -> bool:
    """Whether the terrain within margin_m of (x_m, y_m) leaves the tangent plane at the
    foothold by more than EDGE_TOLERANCE_M (a step edge, a kink or a sharp ripple)."""
    if margin_m <= 0.0:
        return False
    r = np.linspace(0.0, margin_m, 7)[1:]
    ang = np.linspace(0.0, 2.0 * np.pi, 12, endpoint=False)
    dx = (r[:, None] * np.cos(ang)[None, :]).ravel()
    dy = (r[:, None] * np.sin(ang)[None, :]).ravel()
    z0 = float(terrain.height(x_m, y_m))
    # The plane's slope from a coarse central difference (a finer one at a kink would
    # see one side only).
    g = terrain.gradient(x_m, y_m, dx_m=0.5 * margin_m)
    plane = z0 + g[0] * dx + g[1] * dy
    dev = np.abs(terrain.height(x_m + dx, y_m + dy) - plane)
    return bool(dev.max() > EDGE_TOLERANCE_M)


def foothold_too_steep(
    terrain: Terrain, x_m: float, y_m: float, margin_m: float, max_slope_rad: float
) -> bool:
    """Whether the terrain slope anywhere within margin_m of (x_m, y_m) (9 points along
    x and along y) exceeds max_slope_rad (ours: the generalisation of the edge margin to
    eq. 35's cosine ripples, whose flanks reach 60-86 degrees)."""
    if max_slope_rad >= 0.5 * np.pi:
        return False
    r = np.linspace(-margin_m, margin_m, 9)
    xs = np.concatenate([x_m + r, np.full_like(r, x_m)])
    ys = np.concatenate([np.full_like(r, y_m), y_m + r])
    g = terrain.gradient(xs, ys)
    return bool(np.max(np.hypot(g[:, 0], g[:, 1])) > np.tan(max_slope_rad))


def keep_off_edges(
    footholds: np.ndarray,
    terrain: Terrain,
    margin_m: float,
    moved_legs: np.ndarray,
    max_slope_rad: float = 0.5 * np.pi,
    search_m: float = EDGE_SEARCH_M,
) -> np.ndarray:
    """Footholds (n + 1, 4, 3) with every foothold of a swinging leg that lies on an edge
    (``foothold_on_edge``) or on ground steeper than max_slope_rad within margin_m
    (``foothold_too_steep``) moved along x to the nearest position off it, trying
    +-1 cm, +-2 cm, ... up to search_m, nearer-to-the-hip-start first (backward
    first), never behind the leg's previous foothold. moved_legs (n, 4) bool: which
    legs land in each step; stance feet keep their footholds. Heights are re-read from
    the terrain. Raises ValueError if no position within the search range qualifies.
    """
    f = np.array(footholds, dtype=float)
    n = f.shape[0] - 1
    offsets = [0.0]
    for k in range(1, int(round(search_m / EDGE_SEARCH_STEP_M)) + 1):
        offsets += [-k * EDGE_SEARCH_STEP_M, k * EDGE_SEARCH_STEP_M]
    for k in range(1, n + 1):
        for leg in range(4):
            if not moved_legs[k - 1, leg]:
                f[k, leg] = f[k - 1, leg]
                continue
            x, y = f[k, leg, 0], f[k, leg, 1]
            for off in offsets:
                xo = x + off
                if xo < f[k - 1, leg, 0] - 1e-9:
                    continue
                if not foothold_on_edge(terrain, xo, y, margin_m) and not foothold_too_steep(
                    terrain, xo, y, margin_m, max_slope_rad
                ):
                    f[k, leg, 0] = xo
                    break
            else:
                raise ValueError(
                    f"infeasible footstep plan: no foothold within {search_m} m of "
                    f"x = {x:.3f} m for leg {leg + 1} in step {k} is {margin_m} m off an edge "
                    f"and no steeper than {np.degrees(max_slope_rad):.0f} degrees"
                )
            f[k, leg, 2] = float(terrain.height(f[k, leg, 0], y))
    return f


def plan_trot_footholds(
    terrain: Terrain,
    geometry: RobotGeometry,
    gait: GaitParams,
    start_xy_m: tuple[float, float] = (0.0, 0.0),
) -> FootstepPlan:
    """Footholds of a straight trot along +x over ``terrain``.

    The body starts centred at start_xy_m with each foot under its hip. Each step
    advances the nominal body position by d = stride_m / 2: the first step moves
    diagonal (1, 3) (paper legs 2-4) by d, the middle steps move a diagonal by
    stride_m, and the last step moves the trailing diagonal by d so that the robot ends
    square. Foothold heights come from the terrain (the paper's "expert" footstep
    choice is replaced by this regular pattern). Raises ValueError if a step is longer
    than the leg reach (``validate_footstep_plan``). With gait.edge_margin_m > 0 the
    landing footholds are moved off edges and off ground steeper than
    gait.max_foothold_slope_deg (``keep_off_edges``; ours, not the paper's).
    """
    hips = geometry.hip_offsets_m()
    d = 0.5 * gait.stride_m
    n = gait.n_steps
    f = np.zeros((n + 1, 4, 3))
    f[0, :, 0] = start_xy_m[0] + hips[:, 0]
    f[0, :, 1] = start_xy_m[1] + hips[:, 1]
    pairs: list[tuple[int, int]] = []
    for k in range(1, n + 1):
        swing = DIAGONAL_24 if k % 2 == 1 else DIAGONAL_13
        pairs.append(swing)
        f[k] = f[k - 1]
        advance = k * d if k < n else (n - 1) * d
        for leg in swing:
            f[k, leg, 0] = start_xy_m[0] + hips[leg, 0] + advance
    f[..., 2] = terrain.height(f[..., 0], f[..., 1])
    if gait.edge_margin_m > 0.0:
        moved = np.zeros((n, 4), dtype=bool)
        for k, pair in enumerate(pairs):
            moved[k, list(pair)] = True
        f = keep_off_edges(
            f,
            terrain,
            gait.edge_margin_m,
            moved,
            np.radians(gait.max_foothold_slope_deg),
            gait.foothold_search_m,
        )
    plan = FootstepPlan(f, tuple(pairs))
    validate_footstep_plan(plan, geometry, gait)
    return plan


class SwitchingPoint(NamedTuple):
    """Where the ZMP changes from diagonal a to diagonal b (eq. 16-19).

    xy: (2,) the intersection of the two diagonals projected on the x-y plane;
    z_a, z_b: heights of diagonals a and b above that point (equal for intersecting
    3D lines; different for skew lines, eq. 19); skew: whether they differ.
    """

    xy: np.ndarray
    z_a: float
    z_b: float
    skew: bool

    @property
    def point_a(self) -> np.ndarray:
        return np.array([self.xy[0], self.xy[1], self.z_a])

    @property
    def point_b(self) -> np.ndarray:
        return np.array([self.xy[0], self.xy[1], self.z_b])


def switching_point(
    a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray
) -> SwitchingPoint:
    """Switching point between the line a0-a1 and the line b0-b1 (eq. 16-19).

    The x-y projections are intersected (eq. 17/18: solve a0 + s (a1 - a0) =
    b0 + t (b1 - b0) in x-y); the z of each 3D line above that point is its linear
    interpolation with the same parameter (eq. 19 writes it through y). Raises
    ValueError for parallel projections (no switching point).
    """
    a0, a1, b0, b1 = (np.asarray(p, dtype=float) for p in (a0, a1, b0, b1))
    m = np.column_stack([a1[:2] - a0[:2], -(b1[:2] - b0[:2])])  # (2, 2)
    det = float(np.linalg.det(m))
    scale = float(np.linalg.norm(m[:, 0]) * np.linalg.norm(m[:, 1]))
    if abs(det) <= 1e-12 * max(scale, 1e-300):
        raise ValueError("diagonals are parallel in the x-y plane: no switching point")
    s, t = np.linalg.solve(m, b0[:2] - a0[:2])
    pa = a0 + s * (a1 - a0)
    pb = b0 + t * (b1 - b0)
    return SwitchingPoint(
        pa[:2], float(pa[2]), float(pb[2]), bool(abs(pa[2] - pb[2]) > SKEW_TOLERANCE_M)
    )


def diagonal_switching_point(
    stance_now: np.ndarray,
    pair_now: tuple[int, int],
    stance_next: np.ndarray,
    pair_next: tuple[int, int],
) -> SwitchingPoint:
    """Switching point from the diagonal ``pair_now`` of footholds ``stance_now``
    (4, 3) to the diagonal ``pair_next`` of ``stance_next`` (eq. 16: P_swt,1 and
    P_swt,2)."""
    i, j = pair_now
    k, l = pair_next
    return switching_point(stance_now[i], stance_now[j], stance_next[k], stance_next[l])


@dataclass(frozen=True)
class Timeline:
    """Phase times of a plan [s]: dwell, n_steps steps of step_time_s, dwell."""

    dwell_s: float
    step_time_s: float
    n_steps: int

    @property
    def duration_s(self) -> float:
        return 2.0 * self.dwell_s + self.n_steps * self.step_time_s

    def step_start_s(self, k: int) -> float:
        """Start of step k (1-based)."""
        return self.dwell_s + (k - 1) * self.step_time_s

    def step_index(self, t: float) -> int:
        """The step (1..n) running at time t, or 0 in the four-support dwells."""
        if t < self.dwell_s or t >= self.dwell_s + self.n_steps * self.step_time_s:
            return 0
        return int((t - self.dwell_s) // self.step_time_s) + 1


class ZmpReference(NamedTuple):
    """Piecewise-linear 3D ZMP reference (eq. 20-24).

    knot_times_s: (K,), knot_points: (K, 3). Between consecutive knots the reference is
    linear; two knots at the same time are a jump (the z jump at skew switching).
    """

    knot_times_s: np.ndarray
    knot_points: np.ndarray

    def sample(self, t: np.ndarray) -> np.ndarray:
        """Reference at times t (right-continuous at jumps), shape (len(t), 3)."""
        t = np.asarray(t, dtype=float)
        out = np.empty((t.size, 3))
        kt = self.knot_times_s
        idx = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, kt.size - 2)
        # At a jump, searchsorted(right) already picks the later knot pair.
        t0, t1 = kt[idx], kt[idx + 1]
        w = np.where(t1 > t0, np.clip((t - t0) / np.where(t1 > t0, t1 - t0, 1.0), 0, 1), 1.0)
        out[:] = self.knot_points[idx] + w[:, None] * (
            self.knot_points[idx + 1] - self.knot_points[idx]
        )
        return out


def zmp_reference(plan: FootstepPlan, timeline: Timeline) -> ZmpReference:
    """3D ZMP reference path from the footholds (eq. 16-24).

    During step k the ZMP runs linearly along the supporting diagonal from the
    switching point with the previous diagonal to the switching point with the next
    one (the diagonal of the feet that land in step k); so it lies on the supporting
    diagonal throughout and on both diagonals at each switching time. x and y are
    continuous; for skew diagonals z jumps at switching from the old line to the new
    one (eq. 22-23). Four-support dwells hold the ZMP still: at the start on the
    initial diagonals' switching point, at the end on the last one.
    """
    f = plan.footholds
    n = plan.n_steps
    # Step k (1-based) is supported by S_k = stance of swing_pairs[k-1] at footholds[k-1].
    stance = [stance_pair(p) for p in plan.swing_pairs]
    times: list[float] = []
    points: list[np.ndarray] = []
    # Initial: the switching point between the initial diagonals S_1 and swing_1, at z
    # on S_1 (the first supporting line).
    sw0 = diagonal_switching_point(f[0], stance[0], f[0], plan.swing_pairs[0])
    start = sw0.point_a
    times += [0.0, timeline.dwell_s]
    points += [start, start]
    for k in range(1, n + 1):
        # End of step k: switch from S_k (feet f[k-1] == f[k] for those legs) to the
        # pair that just landed (swing_pairs[k-1] at f[k]).
        sw = diagonal_switching_point(f[k], stance[k - 1], f[k], plan.swing_pairs[k - 1])
        t_end = timeline.step_start_s(k) + timeline.step_time_s
        times.append(t_end)
        points.append(sw.point_a)
        times.append(t_end)
        points.append(sw.point_b)
    times.append(timeline.duration_s)
    points.append(points[-1])
    return ZmpReference(np.array(times), np.array(points))


@dataclass(frozen=True)
class CogPlan:
    """CoG path from optimal ZMP tracking, sampled every sample_time_s.

    t_s: (N,); position_m, velocity_m_s, acceleration_m_s2: (N, 3) of the CoG;
    jerk_m_s3: (N, 3), held constant over [t_i, t_i + T); zmp_reference_m and
    zmp_m: (N, 3), the reference and the model's ZMP (eq. 14 with eq. 11).
    """

    t_s: np.ndarray
    position_m: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray
    jerk_m_s3: np.ndarray
    zmp_reference_m: np.ndarray
    zmp_m: np.ndarray
    omega_s2: float
    sample_time_s: float

    def state_at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Exact CoG position, velocity, acceleration at time t [s] (constant jerk
        between samples)."""
        i = int(np.clip(np.floor(t / self.sample_time_s + 1e-9), 0, self.t_s.size - 1))
        tau = float(np.clip(t - self.t_s[i], 0.0, None))
        p, v, a, j = (
            self.position_m[i],
            self.velocity_m_s[i],
            self.acceleration_m_s2[i],
            self.jerk_m_s3[i],
        )
        if i == self.t_s.size - 1:
            j = np.zeros(3)
        return (
            p + v * tau + a * tau**2 / 2 + j * tau**3 / 6,
            v + a * tau + j * tau**2 / 2,
            a + j * tau,
        )


def _sampled_zmp_reference(
    plan: FootstepPlan, gait: GaitParams
) -> tuple[Timeline, np.ndarray, np.ndarray]:
    """The step timeline, the sample times (gait.sample_time_s apart, end included) and the
    3D ZMP reference (eq. 20-24) at them."""
    timeline = Timeline(gait.dwell_s, gait.step_time_s, plan.n_steps)
    n = int(round(timeline.duration_s / gait.sample_time_s)) + 1
    t = np.arange(n) * gait.sample_time_s
    return timeline, t, zmp_reference(plan, timeline).sample(t)


def plan_cog(
    plan: FootstepPlan, gait: GaitParams, cog_start_m: np.ndarray | None = None
) -> CogPlan:
    """CoG path whose 3D ZMP tracks the footstep plan's reference (eq. 12-15, 25-28).

    x and y use the cart-table model directly; z uses the virtual CoG
    P_Gz,v = P_Gz - omega g (eq. 12), whose ZMP relation (eq. 13) has the same form.
    The CoG starts at rest at cog_start_m (default: cog_height_m above the first ZMP
    reference point) and the terminal ZMP equals the last reference value (Y_N = y_f).
    """
    _, t, ref = _sampled_zmp_reference(plan, gait)
    t_step, n = gait.sample_time_s, len(t)
    omega = gait.omega_s2
    g = gait.gravity_m_s2
    if cog_start_m is None:
        cog_start_m = ref[0] + np.array([0.0, 0.0, omega * g])
    a_d, b_d, c_d = cart_table_matrices(t_step, omega)
    pos = np.zeros((n, 3))
    vel = np.zeros((n, 3))
    acc = np.zeros((n, 3))
    jerk = np.zeros((n, 3))
    zmp = np.zeros((n, 3))
    for axis in range(3):
        offset = omega * g if axis == 2 else 0.0  # virtual CoG along z (eq. 12)
        x0 = np.array([cog_start_m[axis] - offset, 0.0, 0.0])
        sol = optimal_zmp_tracking(
            x0, ref[:, axis], ref[-1, axis], a_d, b_d, c_d, gait.q_weight, gait.r_weight
        )
        pos[:, axis] = sol.states[:, 0] + offset
        vel[:, axis] = sol.states[:, 1]
        acc[:, axis] = sol.states[:, 2]
        jerk[:, axis] = sol.jerk
        zmp[:, axis] = sol.output
    return CogPlan(t, pos, vel, acc, jerk, ref, zmp, omega, t_step)


def _smoothstep5(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quintic 10 s^3 - 15 s^4 + 6 s^5 on [0, 1] and its first two derivatives in s."""
    s = np.clip(s, 0.0, 1.0)
    return (
        s**3 * (10.0 - 15.0 * s + 6.0 * s * s),
        30.0 * s * s * (1.0 - s) ** 2,
        60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
    )


def plan_cog_ground(
    plan: FootstepPlan, gait: GaitParams, cog_start_m: np.ndarray | None = None
) -> CogPlan:
    """CoG path of the zero-height-ZMP method (Kalakrishnan et al., paper ref. 13).

    The ZMP is assumed on the ground plane z = 0 (P_zmp,z = 0): x and y track the
    x-y part of the same diagonal reference (eq. 20-24) on the cart-table model of
    eq. 15 with the same omega; the CoG height is prescribed, not planned: cog_height_m
    above the mean of the four footholds, blended between the stances before and after
    each step by a quintic smoothstep (continuous to the acceleration). zmp_m is the
    point mass's real ZMP on z = 0 (where its gravito-inertial line meets the plane);
    zmp_reference_m has z = 0.
    """
    timeline, t, ref = _sampled_zmp_reference(plan, gait)
    t_step, n = gait.sample_time_s, len(t)
    ref[:, 2] = 0.0
    omega = gait.omega_s2
    g = gait.gravity_m_s2
    h = gait.cog_height_m
    mean_z = plan.footholds[:, :, 2].mean(axis=1)  # (n_steps + 1,)
    if cog_start_m is None:
        cog_start_m = np.array([ref[0, 0], ref[0, 1], h + mean_z[0]])
    a_d, b_d, c_d = cart_table_matrices(t_step, omega)
    pos = np.zeros((n, 3))
    vel = np.zeros((n, 3))
    acc = np.zeros((n, 3))
    jerk = np.zeros((n, 3))
    for axis in range(2):
        x0 = np.array([cog_start_m[axis], 0.0, 0.0])
        sol = optimal_zmp_tracking(
            x0, ref[:, axis], ref[-1, axis], a_d, b_d, c_d, gait.q_weight, gait.r_weight
        )
        pos[:, axis], vel[:, axis], acc[:, axis] = sol.states.T
        jerk[:, axis] = sol.jerk
    z0 = float(cog_start_m[2]) - h - mean_z[0]
    pos[:, 2] = h + mean_z[0] + z0
    for k in range(1, plan.n_steps + 1):
        t0 = timeline.step_start_s(k)
        s = (t - t0) / gait.step_time_s
        w, dw, ddw = _smoothstep5(s)
        dz = mean_z[k] - mean_z[k - 1]
        pos[:, 2] += dz * w
        inside = (s > 0.0) & (s < 1.0)
        vel[inside, 2] += dz * dw[inside] / gait.step_time_s
        acc[inside, 2] += dz * ddw[inside] / gait.step_time_s**2
    jerk[:-1, 2] = np.diff(acc[:, 2]) / t_step
    lam = pos[:, 2] / (g + acc[:, 2])
    zmp = pos - lam[:, None] * acc
    zmp[:, 2] = 0.0
    return CogPlan(t, pos, vel, acc, jerk, ref, zmp, omega, t_step)
