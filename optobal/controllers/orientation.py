"""Orientation helpers shared by the comparison controllers."""

from __future__ import annotations

import numpy as np


def body_angles_from_quat(quat_wxyz: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw [rad] (Z-Y-X Euler angles) of a unit quaternion (w, x, y, z)."""
    w, x, y, z = np.asarray(quat_wxyz, dtype=float) / np.linalg.norm(quat_wxyz)
    roll = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return np.array([roll, pitch, yaw])
