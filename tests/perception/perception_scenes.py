"""Shared synthetic scenes for the perception tests (small images keep them fast)."""

from __future__ import annotations

import numpy as np

from perception.frame import Intrinsics
from perception.synthetic import look_at

SMALL = Intrinsics.from_fov(320, 240, 45.0)
CAMERA_EYE = (0.0, 0.0, 0.9)
TILT_DEG = 20.0


def camera_pose(tilt_deg: float = TILT_DEG) -> np.ndarray:
    return look_at(CAMERA_EYE, (1.0, 0.0, 0.9 - np.tan(np.radians(tilt_deg))))


def linear_path(start, velocity, t0: float = 0.0):
    start = np.asarray(start, dtype=float)
    velocity = np.asarray(velocity, dtype=float)
    return lambda t: start + velocity * max(t - t0, 0.0)

