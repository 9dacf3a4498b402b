"""The per-frame perception chain: detect (eq. 11) -> 3D measurement -> estimator.

One call per frame: ``PerceptionPipeline.process(frame)``. Once a track exists the
detector searches only a region of interest around the predicted ball (projected with the
frame's own pose, so the ROI follows ego-motion).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Literal

import cv2
import numpy as np

from perception.detector import BallDetector, Detection, DetectorConfig
from perception.frame import Frame
from perception.geometry import (
    Measurement,
    MeasurementConfig,
    _median,
    _norm3,
    ball_measurement,
    silhouette_measurement,
    world_to_camera,
)
from perception.pendulum import PendulumTrackerConfig
from perception.tracker import (
    ESTIMATORS,
    BallEstimate,
    FiniteDifferenceConfig,
    TrackerConfig,
    make_estimator,
)

__all__ = ["PerceptionPipeline", "PerceptionResult", "PipelineConfig"]


@dataclass(frozen=True)
class PipelineConfig:
    """Whole perception chain. estimator: "kf" or "finite-diff"; use_roi: search only around
    the prediction once tracking; roi_sigma_gain: the ROI half size also grows by this many
    predicted position sigmas (projected to pixels); min_completeness / max_completeness:
    a blob whose area is outside these fractions of the disc expected at its measured range
    (partly hidden, out of view, merged) gives no measurement. silhouette_fallback: when
    the blob is cut by the image border or has no valid depth (closer than the sensor's
    0.4 m minimum), measure the ball from its outline instead
    (``geometry.silhouette_measurement``), with a range sigma of at least
    silhouette_range_sigma_fraction of the range. calibrate_outline: on frames where the
    whole ball is in view with valid depth, also fit the outline and keep the ratio of the
    depth range to the outline range (median of the first outline_calibration_frames
    since the last reset: on renders the ratio is constant within 0.03 %, and fitting
    every frame costs ~0.3 ms);
    outline measurements are then scaled by it along the ray. The outline's range bias is
    a property of the sensor and the ball's edge (on MuJoCo renders +0.5 % from the
    antialiased, tessellated edge, constant within 0.03 %), and without the calibration
    it is a step in range where the measurements change from depth to outline, which the
    filter reads as velocity (docs/perception.md)."""

    detector: DetectorConfig = field(default_factory=DetectorConfig)
    measurement: MeasurementConfig = field(default_factory=MeasurementConfig)
    estimator: Literal["kf", "finite-diff", "pendulum"] = "kf"
    tracker: TrackerConfig = field(default_factory=TrackerConfig)
    finite_difference: FiniteDifferenceConfig = field(default_factory=FiniteDifferenceConfig)
    pendulum: PendulumTrackerConfig = field(default_factory=PendulumTrackerConfig)
    use_roi: bool = True
    roi_sigma_gain: float = 3.0
    min_completeness: float = 0.6
    max_completeness: float = 1.6
    silhouette_fallback: bool = True
    silhouette_range_sigma_fraction: float = 0.005
    calibrate_outline: bool = True
    outline_calibration_frames: int = 3

    def __post_init__(self) -> None:
        if not (0.0 <= self.min_completeness < 1.0):
            raise ValueError(f"min_completeness={self.min_completeness}: allowed range is [0, 1)")
        if not (self.max_completeness > 1.0):
            raise ValueError(f"max_completeness={self.max_completeness}: allowed range is > 1")
        if self.estimator not in ESTIMATORS:
            raise ValueError(f"estimator={self.estimator!r}: allowed values are "
                             f"{', '.join(map(repr, ESTIMATORS))}")
        if not (0.0 <= self.silhouette_range_sigma_fraction < 1.0):
            raise ValueError(f"silhouette_range_sigma_fraction="
                             f"{self.silhouette_range_sigma_fraction}: allowed range is [0, 1)")
        if self.outline_calibration_frames < 1:
            raise ValueError(f"outline_calibration_frames={self.outline_calibration_frames}: "
                             "allowed range is >= 1")
        if self.roi_sigma_gain < 0.0:
            raise ValueError(f"roi_sigma_gain={self.roi_sigma_gain}: allowed range is >= 0")


@dataclass(frozen=True, eq=False)
class PerceptionResult:
    """What one frame produced (each may be None)."""

    stamp_s: float
    detection: Detection | None
    measurement: Measurement | None
    estimate: BallEstimate | None


def _touches_border(detection: Detection, width: int, height: int, margin_px: int = 1) -> bool:
    """Whether the blob's bounding box reaches the image border (ball partly out of view)."""
    x, y, w, h = detection.bbox
    return x < margin_px or y < margin_px or x + w > width - margin_px or y + h > height - margin_px


class PerceptionPipeline:
    """Detector + geometry + estimator, stateful across frames."""

    def __init__(self, config: PipelineConfig = PipelineConfig()) -> None:
        self.config = config
        self.detector = BallDetector(config.detector)
        est_cfg = {"kf": config.tracker, "finite-diff": config.finite_difference,
                   "pendulum": config.pendulum}[config.estimator]
        self.estimator = make_estimator(config.estimator, est_cfg)
        self._outline_ratios: deque[float] = deque(maxlen=config.outline_calibration_frames)
        self._outline_scale: float | None = None  # median of _outline_ratios, kept current
        self._w2c_key: bytes | None = None  # camera_to_world bytes of the cached inverse
        self._w2c: np.ndarray | None = None
        self.release_point: np.ndarray | None = None
        self.release_covariance: np.ndarray | None = None

    def learn_background(self, frames: Iterable[Frame]) -> int:
        """Learn the detector's background from frames before the ball moves; where the
        background shows a held ball, its 3D position becomes the tracker's release point
        (``TrackerConfig.release_confirm_hits``)."""
        frames = list(frames)
        n = self.detector.learn_background(frames)
        held = self._held_ball_measurement(frames[-1])
        self.release_point = None if held is None else held.position_world
        self.release_covariance = None if held is None else held.covariance_world
        setter = getattr(self.estimator, "set_release_point", None)
        if setter is not None:
            setter(self.release_point, self.release_covariance)
        return n

    def _held_ball_measurement(self, frame: Frame) -> Measurement | None:
        """World centre of the held ball of the learned background (None: no held ball)."""
        held = self.detector.held_ball_blob
        if held is None:
            return None
        contours, _ = cv2.findContours(held, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        if not contours:
            return None
        best = max(contours, key=cv2.contourArea)
        hull = np.zeros_like(held)
        cv2.drawContours(hull, [cv2.convexHull(best)], -1, 255, thickness=cv2.FILLED)
        m = cv2.moments(hull, binaryImage=True)
        if m["m00"] <= 0:
            return None
        centroid = np.array([m["m10"] / m["m00"] + 0.5, m["m01"] / m["m00"] + 0.5])
        x, y, w, h = cv2.boundingRect(best)
        det = Detection(centroid, int(m["m00"]), held, (x, y, w, h),
                        (0, 0, frame.intrinsics.width, frame.intrinsics.height),
                        self.detector.mode, 0.0)
        measurement = None
        if _touches_border(det, frame.intrinsics.width, frame.intrinsics.height):
            measurement = self._silhouette(frame, det)
        if measurement is None:
            measurement = ball_measurement(frame, centroid, self.config.measurement, held)
        return measurement

    def reset(self) -> None:
        self.detector.reset()
        self.estimator.reset()
        self._outline_ratios.clear()
        self._outline_scale = None

    @property
    def outline_calibrations(self) -> int:
        """Outline calibration fits kept since the last reset (at most
        ``PipelineConfig.outline_calibration_frames``)."""
        return len(self._outline_ratios)

    @property
    def outline_range_scale(self) -> float | None:
        """Depth range over outline range from recent whole-ball frames (None: none yet)."""
        return self._outline_scale

    def _calibrate_outline(self, frame: Frame, detection: Detection, depth: Measurement) -> None:
        outline = silhouette_measurement(
            frame, detection.mask, self.config.measurement,
            hull_tolerance_px=1.0 if self.config.detector.convex_hull else None,
            bbox=detection.bbox,
        )
        if outline is None:
            return
        cam = frame.camera_to_world[:3, 3]
        ratio = _norm3(depth.position_world - cam) / _norm3(outline.position_world - cam)
        if 0.9 < ratio < 1.1:  # a wild ratio is a bad fit, not a calibration
            self._outline_ratios.append(ratio)
            self._outline_scale = _median(np.array(self._outline_ratios))

    def completeness(self, frame: Frame, detection: Detection, measurement: Measurement) -> float:
        """Blob area over the area of the sphere's image at the measured position."""
        r = self.config.measurement.ball_radius_m
        c2w = frame.camera_to_world
        centre_cam = (measurement.position_world - c2w[:3, 3]) @ c2w[:3, :3]
        d = _norm3(centre_cam)
        if d <= r:
            return 0.0
        f = math.sqrt(frame.intrinsics.fx * frame.intrinsics.fy)
        cos_theta = centre_cam[2] / d
        # image of a sphere: ellipse with semi-axes f tan(alpha)/cos(theta)... (small-angle
        # form: area = pi (f r / sqrt(d^2 - r^2))^2 / cos^3 theta)
        radius_px = f * r / math.sqrt(d * d - r * r)
        expected = math.pi * radius_px**2 / max(cos_theta, 1e-3) ** 3
        return detection.area_px / expected

    def _roi(self, frame: Frame) -> tuple[np.ndarray | None, float | None]:
        if not (self.config.use_roi and self.estimator.is_tracking):
            return None, None
        pred = self.estimator.predict(frame.stamp_s)
        if pred is None:
            return None, None
        # project_world_points for one point: the same products, the division as floats
        intr = frame.intrinsics
        key = frame.camera_to_world.tobytes()
        if key != self._w2c_key:  # the inverse pose, once per camera pose
            self._w2c_key, self._w2c = key, world_to_camera(frame.camera_to_world)
        w2c = self._w2c
        x, y, z = (pred.position[None] @ w2c[:3, :3].T + w2c[:3, 3])[0].tolist()
        r = self.config.measurement.ball_radius_m
        if not (z > r):
            return None, None
        u = intr.fx * x / z + intr.cx
        v = intr.fy * y / z + intr.cy
        if not (math.isfinite(u) and math.isfinite(v)):
            return None, None
        f = math.sqrt(intr.fx * intr.fy)
        sigma_m = math.sqrt(float(np.max(np.linalg.eigvalsh(pred.covariance[:3, :3]))))
        radius_px = f * r / z
        margin_px = f * self.config.roi_sigma_gain * sigma_m / z
        return np.array([u, v]), radius_px + margin_px / self.config.detector.roi_margin

    def _silhouette(self, frame: Frame, detection: Detection) -> Measurement | None:
        m = silhouette_measurement(
            frame, detection.mask, self.config.measurement,
            range_sigma_fraction=self.config.silhouette_range_sigma_fraction,
            hull_tolerance_px=1.0 if self.config.detector.convex_hull else None,
            bbox=detection.bbox,
        )
        scale = self.outline_range_scale if self.config.calibrate_outline else None
        if m is None or scale is None:
            return m
        cam = frame.camera_to_world[:3, 3]
        return Measurement(
            position_world=cam + scale * (m.position_world - cam),
            covariance_world=scale * scale * m.covariance_world,
            surface_depth_m=m.surface_depth_m,
            n_depth_pixels=0,
            stamp_s=m.stamp_s,
        )

    def process(self, frame: Frame) -> PerceptionResult:
        centre, radius_px = self._roi(frame)
        detection = self.detector.detect(frame, centre, radius_px)
        if detection is None and centre is not None:
            detection = self.detector.detect(frame)  # lost in the ROI: search the full frame
        measurement = None
        if detection is not None:
            silhouette = self.config.silhouette_fallback
            cut = silhouette and _touches_border(detection, frame.intrinsics.width,
                                                 frame.intrinsics.height)
            if cut:  # partly out of view: the moment centroid is biased, use the outline
                measurement = self._silhouette(frame, detection)
            if measurement is None:
                measurement = ball_measurement(
                    frame, detection.centroid_px, self.config.measurement, detection.mask
                )
                if measurement is not None:
                    ratio = self.completeness(frame, detection, measurement)
                    if not (self.config.min_completeness <= ratio
                            <= self.config.max_completeness):
                        measurement = None
                    elif (silhouette and self.config.calibrate_outline and not cut
                          and len(self._outline_ratios) < self.config.outline_calibration_frames):
                        self._calibrate_outline(frame, detection, measurement)
                elif silhouette and not cut:  # no valid depth (inside the minimum range)
                    measurement = self._silhouette(frame, detection)
        estimate = self.estimator.update(frame.stamp_s, measurement)
        return PerceptionResult(frame.stamp_s, detection, measurement, estimate)
