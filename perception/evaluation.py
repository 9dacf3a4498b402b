"""Scoring perception against ground truth: ``replay_summary`` (printed by ``replay``)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from perception.prediction import PlaneCrossing, time_to_plane
from perception.tracker import BallEstimate

__all__ = ["ReplaySummary", "groundtruth_velocity", "replay_summary", "true_crossing_time"]


def groundtruth_velocity(
    stamps_s: NDArray[np.float64], positions: NDArray[np.float64]
) -> NDArray[np.float64]:
    """(N, 3) velocity [m/s] by central differences (one-sided at the ends), any spacing."""
    if len(stamps_s) < 2:
        return np.full_like(positions, np.nan)
    return np.gradient(positions, stamps_s, axis=0)


@dataclass(frozen=True)
class ReplaySummary:
    """Scores of one replay. Latencies [s] are per-frame processing times (median, p95,
    max); RMSEs over frames with an estimate and ground truth; tti_error_s: predicted minus
    true time to impact at the estimate nearest to ``remaining_s`` before the true impact
    (NaN if not available); nees_position: mean 3-dof NEES of the position."""

    frames: int
    estimates: int
    latency_median_s: float
    latency_p95_s: float
    latency_max_s: float
    position_rmse_m: float
    velocity_rmse_mps: float
    tti_error_s: float
    tti_true_s: float
    nees_position: float

    def to_markdown(self) -> str:
        rows = [
            ("frames", f"{self.frames}"),
            ("frames with an estimate", f"{self.estimates}"),
            ("latency median / p95 / max [ms]",
             f"{1e3 * self.latency_median_s:.2f} / {1e3 * self.latency_p95_s:.2f} / "
             f"{1e3 * self.latency_max_s:.2f}"),
            ("position RMSE [mm]", f"{1e3 * self.position_rmse_m:.2f}"),
            ("velocity RMSE [m/s]", f"{self.velocity_rmse_mps:.4f}"),
            ("time-to-impact error [ms]", f"{1e3 * self.tti_error_s:.1f}"),
            ("position NEES (3 dof)", f"{self.nees_position:.2f}"),
        ]
        return "| metric | value |\n|---|---|\n" + "".join(f"| {a} | {b} |\n" for a, b in rows)


def true_crossing_time(stamps: NDArray, positions: NDArray, point: NDArray, n: NDArray) -> float:
    """First stamp [s] where the path crosses the plane (point, unit normal n) against n,
    linearly interpolated; NaN if it never does."""
    s = (positions - point) @ n
    idx = np.nonzero((s[:-1] > 0.0) & (s[1:] <= 0.0))[0]
    if len(idx) == 0:
        return math.nan
    i = int(idx[0])
    return float(stamps[i] + (stamps[i + 1] - stamps[i]) * s[i] / (s[i] - s[i + 1]))


def replay_summary(
    estimates: Sequence[BallEstimate | None],
    groundtruth: tuple[NDArray[np.float64], NDArray[np.float64]],
    processing_times_s: Sequence[float] | None = None,
    impact_plane: tuple[Sequence[float], Sequence[float]] | None = None,
    remaining_s: float = 0.3,
    include: NDArray[np.bool_] | None = None,
    use_acceleration: bool = True,
    predictor: Callable[[BallEstimate, Sequence[float], Sequence[float]],
                        PlaneCrossing | None] | None = None,
) -> ReplaySummary:
    """Score estimates (one per frame, None where there was none) against ground truth.

    groundtruth: (stamps (N,) [s], ball centres (N, 3) [m]), interpolated to each estimate's
    stamp; its velocity comes from central differences. impact_plane: (point, normal) with
    the normal toward the approaching ball; the time-to-impact error is scored at the
    estimate nearest to ``remaining_s`` before the true crossing. include: optional mask
    over estimates restricting the position/velocity RMSE and NEES (e.g. ball beyond 0.5 m).
    predictor: (estimate, plane point, plane normal) -> PlaneCrossing | None for the
    time-to-impact (default: ``time_to_plane`` with use_acceleration, the filter's
    constant-acceleration path; ``prediction.time_to_plane_pendulum`` is the pendulum prior).
    """
    gt_t, gt_p = (np.asarray(groundtruth[0], dtype=np.float64),
                  np.asarray(groundtruth[1], dtype=np.float64))
    gt_v = groundtruth_velocity(gt_t, gt_p)
    times = np.asarray(processing_times_s if processing_times_s is not None else [], dtype=float)
    pos_err: list[float] = []
    vel_err: list[float] = []
    nees: list[float] = []
    valid = [(k, e) for k, e in enumerate(estimates) if e is not None]
    for k, e in valid:
        if include is not None and not include[k]:
            continue
        if not (gt_t[0] <= e.stamp_s <= gt_t[-1]):
            continue
        p = np.array([np.interp(e.stamp_s, gt_t, gt_p[:, i]) for i in range(3)])
        v = np.array([np.interp(e.stamp_s, gt_t, gt_v[:, i]) for i in range(3)])
        dp = e.position - p
        pos_err.append(float(dp @ dp))
        vel_err.append(float((e.velocity - v) @ (e.velocity - v)))
        try:
            nees.append(float(dp @ np.linalg.solve(e.covariance[:3, :3], dp)))
        except np.linalg.LinAlgError:
            pass
    tti_error = tti_true = math.nan
    if impact_plane is not None and valid:
        point = np.asarray(impact_plane[0], dtype=np.float64)
        normal = np.asarray(impact_plane[1], dtype=np.float64)
        normal = normal / np.linalg.norm(normal)
        t_hit = true_crossing_time(gt_t, gt_p, point, normal)
        if math.isfinite(t_hit):
            candidates = [e for _, e in valid if e.stamp_s <= t_hit]
            if candidates:
                best = min(candidates, key=lambda e: abs((t_hit - e.stamp_s) - remaining_s))
                if abs((t_hit - best.stamp_s) - remaining_s) <= 0.1:
                    if predictor is None:
                        crossing = time_to_plane(best, point, normal, use_acceleration)
                    else:
                        crossing = predictor(best, point, normal)
                    tti_true = t_hit - best.stamp_s
                    if crossing is not None:
                        tti_error = crossing.time_s - tti_true

    def rms(x: list[float]) -> float:
        return math.sqrt(float(np.mean(x))) if x else math.nan

    return ReplaySummary(
        frames=len(estimates),
        estimates=len(valid),
        latency_median_s=float(np.median(times)) if times.size else math.nan,
        latency_p95_s=float(np.percentile(times, 95)) if times.size else math.nan,
        latency_max_s=float(np.max(times)) if times.size else math.nan,
        position_rmse_m=rms(pos_err),
        velocity_rmse_mps=rms(vel_err),
        tti_error_s=tti_error,
        tti_true_s=tti_true,
        nees_position=float(np.mean(nees)) if nees else math.nan,
    )
