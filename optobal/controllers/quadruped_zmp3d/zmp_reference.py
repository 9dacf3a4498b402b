"""The 3D ZMP reference of paper 002 (eq. 16-24): switching points between the
supporting diagonals, the step timeline, the piecewise-linear reference path.

Legs are indexed 0..3 = paper legs 1..4 (LF, LH, RH, RF). World frame, z up.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .footholds import FootstepPlan, stance_pair

# Two diagonals whose z at the common x-y point differ by less than this are taken as
# intersecting 3D lines [m] (well below any terrain feature we model).
SKEW_TOLERANCE_M = 1e-9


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
