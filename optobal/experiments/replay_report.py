"""What ``replay`` measured: one ``FrameRecord`` per frame and the ``ReplayReport`` over them.

Position errors are scored up to the true impact (afterwards the ball bounces off the
robot, which no filter models), over all frames with an estimate, over frames with the
ball beyond ``NEAR_RANGE_M`` of the camera, and over measured and predicted frames apart.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from perception.evaluation import replay_summary, true_crossing_time
from perception.recording import RecordingSource
from perception.tracker import BallEstimate

__all__ = ["NEAR_RANGE_M", "FrameRecord", "ReplayReport", "summarise", "truth_at"]

#: A ball nearer than this to the camera is not scored in the "far" RMSE [m].
NEAR_RANGE_M = 0.5
MEASURED = ("measured-depth", "measured-outline")
nan = math.nan


@dataclass(frozen=True, eq=False)
class FrameRecord:
    """One processed frame. status: measured-depth, measured-outline (the ball's outline
    where depth is missing), predicted (no measurement fused: out of view, in a depth
    hole without an outline, gated out) or none (no track); residual_m: |measurement -
    filter prediction| (NaN without either); time_to_impact_s: to the impact plane."""

    stamp_s: float
    status: str
    detected: bool
    estimate: BallEstimate | None
    residual_m: float
    latency_s: float
    time_to_impact_s: float
    camera_world: NDArray[np.float64]  # (3,) camera position at this frame [m]

    @property
    def position_sigma_m(self) -> float:
        if self.estimate is None:
            return nan
        return math.sqrt(float(np.max(np.linalg.eigvalsh(self.estimate.covariance[:3, :3]))))

    def csv_row(self) -> list[str]:
        e = self.estimate
        p = e.position if e is not None else np.full(3, nan)
        v = e.velocity if e is not None else np.full(3, nan)
        values = [*p, *v, self.position_sigma_m, self.residual_m]
        return [f"{self.stamp_s:.6f}", self.status, str(int(self.detected)),
                *(f"{x:.6f}" for x in values), f"{1e3 * self.latency_s:.3f}",
                f"{self.time_to_impact_s:.4f}"]

    def line(self) -> str:
        """A human-readable line for this frame."""
        e = self.estimate
        if e is None:
            return f"t={self.stamp_s:.3f} s  no track{'  (detected)' if self.detected else ''}"
        tti = (f"  time to impact {1e3 * self.time_to_impact_s:.0f} ms"
               if math.isfinite(self.time_to_impact_s) else "")
        x, y, z = e.position
        return (f"t={self.stamp_s:.3f} s  {self.status:<16} p = ({x:+.3f}, {y:+.3f}, {z:+.3f}) m"
                f"  sigma {1e3 * self.position_sigma_m:.1f} mm{tti}")


@dataclass(frozen=True)
class ReplayReport:
    """Scores of one replay; NaN where not available (no ground truth, no plane)."""

    frames: int
    background_frames: int
    skipped_frames: int
    records: tuple[FrameRecord, ...]
    estimates: int
    measured: int
    predicted: int
    detections_per_s: float
    residual_rms_m: float
    latency_median_s: float
    latency_p95_s: float
    position_rmse_m: float
    position_rmse_far_m: float
    position_rmse_measured_m: float
    position_rmse_predicted_m: float
    velocity_rmse_mps: float
    impact_speed_mps: float
    tti_error_s: float
    tti_true_s: float
    nees_position: float
    predictor: str
    has_groundtruth: bool
    setup_s: dict[str, float]
    impact_plane: bool

    def tti_lines(self) -> list[str]:
        # (a prediction of 0 s is a ball already at or past the plane)
        with_tti = [r for r in self.records
                    if math.isfinite(r.time_to_impact_s) and r.time_to_impact_s > 0.0]
        if not self.impact_plane:
            return ["time to impact: n/a (no impact plane: pass --impact-plane or set "
                    "camera.json impact_plane)"]
        if not with_tti:
            return ["time to impact: n/a (no estimate predicts a crossing of the impact plane)"]
        out = []
        for label, r in (("first", with_tti[0]), ("last", with_tti[-1])):
            out.append(f"time to impact ({self.predictor}), {label} prediction: "
                       f"{1e3 * r.time_to_impact_s:.0f} ms from t = {r.stamp_s:.3f} s "
                       f"(impact at t = {r.stamp_s + r.time_to_impact_s:.3f} s)")
        return out

    def lines(self) -> list[str]:
        """Human-readable report lines."""
        out = [f"{k}: {1e3 * v:.1f} ms (once)" for k, v in self.setup_s.items()]
        out += [
            f"frames: {self.frames} ({self.background_frames} for the background, "
            f"{self.skipped_frames} skipped as bad), estimates: {self.estimates} "
            f"({self.measured} measured, {self.predicted} predicted)",
            f"detections per second: {self.detections_per_s:.1f}; measurement residual "
            f"against the filter: RMS {1e3 * self.residual_rms_m:.1f} mm",
            f"latency per frame: median {1e3 * self.latency_median_s:.2f} ms, "
            f"p95 {1e3 * self.latency_p95_s:.2f} ms",
        ]
        out += self.tti_lines()
        if math.isfinite(self.position_rmse_m):
            out.append(
                f"position RMSE: {1e3 * self.position_rmse_m:.1f} mm (all frames before the "
                f"impact), {1e3 * self.position_rmse_far_m:.1f} mm (ball beyond "
                f"{NEAR_RANGE_M} m of the camera), {1e3 * self.position_rmse_measured_m:.1f} "
                f"mm (measured frames), {1e3 * self.position_rmse_predicted_m:.1f} mm "
                "(predicted frames)")
            pct = (f" = {100 * self.velocity_rmse_mps / self.impact_speed_mps:.1f} % of the "
                   f"impact speed {self.impact_speed_mps:.2f} m/s"
                   if math.isfinite(self.impact_speed_mps) else "")
            out.append(f"velocity RMSE: {self.velocity_rmse_mps:.3f} m/s{pct}")
            out.append(f"position NEES (3 dof, ideal 3): {self.nees_position:.2f}")
            if math.isfinite(self.tti_true_s):
                out.append(f"time-to-impact error ({self.predictor}) with "
                           f"{1e3 * self.tti_true_s:.0f} ms to go: "
                           f"{1e3 * self.tti_error_s:+.1f} ms")
            else:
                out.append("time-to-impact error: n/a (no impact plane, no crossing, or no "
                           "estimate 0.3 s before it)")
        elif self.has_groundtruth:
            out.append("accuracy: n/a (no estimate overlaps the ground truth)")
        else:
            out.append("accuracy: n/a (no groundtruth.txt)")
        return out


def truth_at(gt: tuple[NDArray, NDArray] | None, stamp_s: float) -> NDArray | None:
    """The true ball centre at stamp_s (linear interpolation), None outside the ground truth."""
    if gt is None or not (gt[0][0] <= stamp_s <= gt[0][-1]):
        return None
    return np.array([np.interp(stamp_s, gt[0], gt[1][:, i]) for i in range(3)])


def _rmse(records, gt, include) -> float:
    errors = [float(np.sum((r.estimate.position - truth_at(gt, r.stamp_s)) ** 2))
              for r, keep in zip(records, include, strict=True)
              if keep and r.estimate is not None and truth_at(gt, r.stamp_s) is not None]
    return math.sqrt(float(np.mean(errors))) if errors else nan


def _scores(records, source: RecordingSource, plane, predict) -> dict[str, float]:
    gt = source.groundtruth
    if gt is None or len(gt[0]) < 2:
        return {}
    stamps = np.array([r.stamp_s for r in records])
    before = np.ones(len(records), dtype=bool)
    if plane is not None:
        t_hit = true_crossing_time(gt[0], gt[1], plane[0], plane[1])
        if math.isfinite(t_hit):
            before = stamps <= t_hit
    far = np.array([(p := truth_at(gt, r.stamp_s)) is not None
                    and float(np.linalg.norm(p - r.camera_world)) > NEAR_RANGE_M
                    for r in records])
    measured = np.array([r.status in MEASURED for r in records])
    estimates = [r.estimate for r in records]
    summary = replay_summary(estimates, gt, impact_plane=plane, predictor=predict,
                             include=before)
    return {
        "position_rmse_m": summary.position_rmse_m,
        "position_rmse_far_m": _rmse(records, gt, before & far),
        "position_rmse_measured_m": _rmse(records, gt, before & measured),
        "position_rmse_predicted_m": _rmse(records, gt, before & ~measured),
        "velocity_rmse_mps": summary.velocity_rmse_mps,
        "tti_error_s": summary.tti_error_s,
        "tti_true_s": summary.tti_true_s,
        "nees_position": summary.nees_position,
    }


def summarise(records: list[FrameRecord], source: RecordingSource, frames: int, skipped: int,
              background_frames: int, plane, predict, predictor: str,
              setup_s: dict[str, float], settings) -> ReplayReport:
    """The report over the per-frame records of a replay."""
    lat = np.array([r.latency_s for r in records]) if records else np.array([nan])
    span = records[-1].stamp_s - records[0].stamp_s if len(records) > 1 else nan
    residuals = np.array([r.residual_m for r in records
                          if r.status in MEASURED and math.isfinite(r.residual_m)])
    scores = _scores(records, source, plane, predict)
    impact_speed = (source.metadata.get("pendulum") or {}).get("impact_speed_mps")
    return ReplayReport(
        frames=frames, background_frames=background_frames, skipped_frames=skipped,
        records=tuple(records),
        estimates=sum(r.estimate is not None for r in records),
        measured=sum(r.status in MEASURED for r in records),
        predicted=sum(r.status == "predicted" for r in records),
        detections_per_s=sum(r.detected for r in records) / span if span > 0 else nan,
        residual_rms_m=float(np.sqrt(np.mean(residuals**2))) if residuals.size else nan,
        latency_median_s=float(np.median(lat)), latency_p95_s=float(np.percentile(lat, 95)),
        position_rmse_m=scores.get("position_rmse_m", nan),
        position_rmse_far_m=scores.get("position_rmse_far_m", nan),
        position_rmse_measured_m=scores.get("position_rmse_measured_m", nan),
        position_rmse_predicted_m=scores.get("position_rmse_predicted_m", nan),
        velocity_rmse_mps=scores.get("velocity_rmse_mps", nan),
        impact_speed_mps=float(impact_speed) if impact_speed is not None else nan,
        tti_error_s=scores.get("tti_error_s", nan), tti_true_s=scores.get("tti_true_s", nan),
        nees_position=scores.get("nees_position", nan), predictor=predictor,
        has_groundtruth=source.groundtruth is not None, setup_s=dict(setup_s),
        impact_plane=plane is not None,
    )
