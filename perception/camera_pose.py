"""The camera's pose in a gravity-aligned world: given, from a tripod's height and pitch, or
from the floor plane seen in depth frames.

World frame of ``tripod_pose`` and ``fit_floor`` (the "floor frame"): z up (against
gravity), origin on the floor straight below the camera, x along the camera's viewing
direction projected on the floor, y = z x x (to the left). Camera frame: OpenCV optical
(x right, y down, z forward).

``fit_floor`` is a RANSAC plane fit (NumPy, seeded: deterministic) over the back-projected
depth pixels of a few frames. Only planes whose upward normal lies within
``max_tilt_deg`` of the camera's image-up axis (-y) are floor candidates, so a wall is
never taken for the floor; when no candidate holds enough inliers it raises
``FloorNotFound`` instead of guessing an axis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from perception.frame import Frame, Intrinsics

__all__ = [
    "FloorFit",
    "FloorNotFound",
    "fit_floor",
    "floor_frame_pose",
    "pose_from_tum",
    "tripod_pose",
]


class FloorNotFound(ValueError):
    """No plane in the depth frames qualifies as the floor (the message says why)."""


def pose_from_tum(values: Sequence[float]) -> NDArray[np.float64]:
    """camera_to_world (4, 4) from TUM's "tx ty tz qx qy qz qw" (translation [m], unit
    quaternion of the camera in the world). ValueError for a non-unit quaternion."""
    if len(values) != 7 or not all(math.isfinite(float(v)) for v in values):
        raise ValueError("expected 7 finite numbers tx,ty,tz,qx,qy,qz,qw")
    tx, ty, tz, qx, qy, qz, qw = (float(v) for v in values)
    norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if abs(norm - 1.0) > 1e-3:
        raise ValueError(f"quaternion (qx, qy, qz, qw) has norm {norm:.4f}: must be 1")
    qx, qy, qz, qw = qx / norm, qy / norm, qz / norm, qw / norm
    pose = np.eye(4)
    pose[:3, :3] = [
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
        [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
        [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
    ]
    pose[:3, 3] = (tx, ty, tz)
    return pose


def tripod_pose(height_m: float, pitch_deg: float = 0.0) -> NDArray[np.float64]:
    """camera_to_world of an upright camera height_m above the floor, pitched down by
    pitch_deg (negative: up), no roll, looking along world +x (floor frame)."""
    if not (math.isfinite(height_m) and height_m > 0.0):
        raise ValueError(f"height {height_m!r}: must be finite and > 0 m")
    if not (math.isfinite(pitch_deg) and -89.0 <= pitch_deg <= 89.0):
        raise ValueError(f"pitch {pitch_deg!r}: allowed range is [-89, 89] deg")
    p = math.radians(pitch_deg)
    forward = np.array([math.cos(p), 0.0, -math.sin(p)])
    right = np.array([0.0, -1.0, 0.0])
    down = np.cross(forward, right)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([right, down, forward])
    pose[:3, 3] = (0.0, 0.0, height_m)
    return pose


def floor_frame_pose(up_camera: NDArray[np.float64], height_m: float) -> NDArray[np.float64]:
    """camera_to_world in the floor frame from the floor's upward unit normal in camera
    coordinates and the camera's height above it [m]."""
    z = np.asarray(up_camera, dtype=np.float64) / np.linalg.norm(up_camera)
    forward = np.array([0.0, 0.0, 1.0])
    x = forward - (forward @ z) * z
    if np.linalg.norm(x) < 1e-6:
        raise FloorNotFound("the camera looks straight down: the floor frame's x is undefined")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, :3] = np.vstack([x, y, z])  # rows: world axes in camera coordinates
    pose[:3, 3] = (0.0, 0.0, height_m)
    return pose


@dataclass(frozen=True)
class FloorFit:
    """The floor plane in camera coordinates: up_camera . p + offset_m = 0 (up_camera: unit,
    pointing to the camera's side), inliers and the points tried; camera_to_world: the
    floor-frame pose it gives."""

    up_camera: NDArray[np.float64]
    height_m: float
    inliers: int
    points: int
    rms_m: float
    camera_to_world: NDArray[np.float64]

    @property
    def pitch_deg(self) -> float:
        """Downward pitch of the optical axis [deg]."""
        return math.degrees(math.asin(max(-1.0, min(1.0, -float(self.up_camera[2])))))

    def describe(self) -> str:
        return (f"floor fit: camera {self.height_m:.3f} m above the floor, pitched "
                f"{self.pitch_deg:.1f} deg down, gravity in the camera frame "
                f"{np.array2string(-self.up_camera, precision=3)}; {self.inliers} of "
                f"{self.points} points within the threshold, RMS {1e3 * self.rms_m:.1f} mm")


def _points(frames: Sequence[Frame], step_px: int) -> NDArray[np.float64]:
    """(N, 3) camera points of the valid depth pixels on a step_px grid of the frames."""
    out = []
    for frame in frames:
        intr: Intrinsics = frame.intrinsics
        z = frame.depth[::step_px, ::step_px].astype(np.float64)
        vs, us = np.mgrid[0:intr.height:step_px, 0:intr.width:step_px]
        ok = z > 0
        zz = z[ok]
        out.append(np.column_stack([((us[ok] + 0.5) - intr.cx) / intr.fx * zz,
                                    ((vs[ok] + 0.5) - intr.cy) / intr.fy * zz, zz]))
    return np.concatenate(out) if out else np.zeros((0, 3))


def _hypotheses(pts: NDArray, rng: np.random.Generator, n: int) -> tuple[NDArray, NDArray]:
    """n plane hypotheses through 3 random points: unit normals (n, 3) oriented toward
    the camera (origin) and offsets (n,) with normal . p + offset = 0."""
    idx = rng.integers(0, len(pts), size=(n, 3))
    a, b, c = pts[idx[:, 0]], pts[idx[:, 1]], pts[idx[:, 2]]
    normal = np.cross(b - a, c - a)
    norm = np.linalg.norm(normal, axis=1)
    ok = norm > 1e-9
    normal = normal[ok] / norm[ok, None]
    offset = -np.einsum("ij,ij->i", normal, a[ok])
    flip = offset < 0.0  # camera (the origin) on the positive side
    normal[flip] *= -1.0
    offset[flip] *= -1.0
    return normal, offset


def fit_floor(
    frames: Sequence[Frame], *, threshold_m: float = 0.02, max_tilt_deg: float = 55.0,
    min_inlier_fraction: float = 0.05, min_inliers: int = 300, iterations: int = 300,
    step_px: int = 4, seed: int = 0,
) -> FloorFit:
    """The floor plane of depth frames from a static camera (module docstring): RANSAC
    over plane candidates within max_tilt_deg of image-up, inliers within threshold_m,
    refined by least squares on the inliers. FloorNotFound when no candidate holds
    min_inliers and min_inlier_fraction of the valid points."""
    if not frames:
        raise FloorNotFound("no depth frames to fit the floor to")
    pts = _points(frames, step_px)
    if len(pts) < max(min_inliers, 3):
        raise FloorNotFound(f"only {len(pts)} valid depth pixels in the first {len(frames)} "
                            "frames: too few to find the floor")
    rng = np.random.default_rng(seed)
    normal, offset = _hypotheses(pts, rng, iterations)
    image_up = np.array([0.0, -1.0, 0.0])
    floorlike = normal @ image_up >= math.cos(math.radians(max_tilt_deg))
    if not np.any(floorlike):
        raise FloorNotFound(_no_floor(len(frames), 0, len(pts), max_tilt_deg))
    normal, offset = normal[floorlike], offset[floorlike]
    counts = np.array([np.count_nonzero(np.abs(pts @ nrm + off) < threshold_m)
                       for nrm, off in zip(normal, offset, strict=True)])
    best = int(np.argmax(counts))
    inliers = np.abs(pts @ normal[best] + offset[best]) < threshold_m
    up, off = _refine(pts[inliers], normal[best])
    inliers = np.abs(pts @ up + off) < threshold_m
    count = int(np.count_nonzero(inliers))
    if (count < min_inliers or count < min_inlier_fraction * len(pts)
            or up @ image_up < math.cos(math.radians(max_tilt_deg))):
        raise FloorNotFound(_no_floor(len(frames), count, len(pts), max_tilt_deg))
    rms = float(np.sqrt(np.mean((pts[inliers] @ up + off) ** 2)))
    return FloorFit(up, float(off), count, len(pts), rms, floor_frame_pose(up, float(off)))


def _refine(pts: NDArray, normal: NDArray) -> tuple[NDArray, float]:
    """Least-squares plane through pts (smallest singular vector), oriented like normal."""
    centre = pts.mean(axis=0)
    up = np.linalg.svd(pts - centre, full_matrices=False)[2][-1]
    if up @ normal < 0.0:
        up = -up
    off = -float(up @ centre)
    if off < 0.0:
        up, off = -up, -off
    return up, off


def _no_floor(frames: int, best: int, points: int, max_tilt_deg: float) -> str:
    return (f"--camera-pose auto: no floor in the first {frames} depth frames (best "
            f"floor-like plane, within {max_tilt_deg:g} deg of image-up: {best} of {points} "
            "points); give the pose instead: --camera-pose TX,TY,TZ,QX,QY,QZ,QW or "
            "--camera-height M [--camera-pitch DEG]")
