"""Camera frames, intrinsics and frame sources.

Conventions (see docs/perception.md):

- Camera frame: the OpenCV optical frame, x right, y down, z forward. ``camera_to_world``
  maps points in that frame to the world frame (z up), as a 4x4 homogeneous transform.
- Pixel coordinates are continuous and follow MuJoCo and Rerun: the image's top-left
  corner is (0, 0), and the pixel with integer index (u, v) (column u, row v) covers
  [u, u+1) x [v, v+1) with its centre at (u + 0.5, v + 0.5). A camera point (x, y, z)
  projects to (fx x / z + cx, fy y / z + cy); for MuJoCo's camera cx = W / 2, cy = H / 2.
- Depth is the z coordinate of the surface point in the optical frame, in metres
  (distance to the camera plane, as MuJoCo and TUM RGB-D report it); 0 means invalid.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "DEPTH_MAX_M",
    "DEPTH_MIN_M",
    "Frame",
    "FrameSource",
    "Intrinsics",
    "depth_sigma_m",
]

DEPTH_MIN_M = 0.4
"""Closest valid depth of an ASUS Xtion PRO Live [m]; nearer pixels read 0."""
DEPTH_MAX_M = 3.5
"""Farthest valid depth [m]; farther pixels read 0."""


def depth_sigma_m(z_m: NDArray[np.floating] | float) -> NDArray[np.float64] | float:
    """Axial depth noise of a structured-light sensor, sigma_z = 0.0012 + 0.0019 (z - 0.4)^2.

    Nguyen, Izadi, Lovell (2012), fitted for a Kinect between 0.4 m and 3.5 m.
    z_m: depth [m]; returns the standard deviation [m].
    """
    if type(z_m) is float:  # the per-frame scalar: the same operations without numpy
        d = z_m - 0.4
        return 0.0012 + 0.0019 * d**2  # as numpy's 0-d power: the same value
    z = np.asarray(z_m, dtype=np.float64)
    sigma = 0.0012 + 0.0019 * (z - 0.4) ** 2
    return float(sigma) if sigma.ndim == 0 else sigma


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics in pixels (fx, fy focal lengths, cx, cy principal point).

    Pixel centres are at integer + 0.5 (module docstring); width and height in pixels.
    """

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    def __post_init__(self) -> None:
        for name in ("fx", "fy"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"Intrinsics.{name}={value!r}: must be finite and > 0")
        for name in ("width", "height"):
            value = getattr(self, name)
            if not (isinstance(value, int | np.integer) and value > 0):
                raise ValueError(f"Intrinsics.{name}={value!r}: must be an integer > 0")
        for name in ("cx", "cy"):
            value = getattr(self, name)
            if not math.isfinite(value):
                raise ValueError(f"Intrinsics.{name}={value!r}: must be finite")

    @classmethod
    def from_fov(cls, width: int, height: int, fovy_deg: float) -> Intrinsics:
        """Square-pixel intrinsics from the vertical field of view, as MuJoCo defines them.

        f = 0.5 H / tan(fovy / 2) (MuJoCo's focal length in pixels), cx = W / 2,
        cy = H / 2 (the optical axis through the image centre, pixel centres at +0.5).
        """
        if not (0.0 < fovy_deg < 180.0):
            raise ValueError(f"fovy_deg={fovy_deg!r}: allowed range is (0, 180) degrees")
        f = 0.5 * height / math.tan(math.radians(fovy_deg) / 2.0)
        return cls(fx=f, fy=f, cx=width / 2.0, cy=height / 2.0, width=width, height=height)

    @property
    def matrix(self) -> NDArray[np.float64]:
        """The 3x3 camera matrix K (image_from_camera)."""
        return np.array(
            [[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]], dtype=np.float64
        )

    def to_dict(self) -> dict[str, float | int]:
        return {
            "fx": self.fx,
            "fy": self.fy,
            "cx": self.cx,
            "cy": self.cy,
            "width": self.width,
            "height": self.height,
        }

    @classmethod
    def from_dict(cls, data: dict[str, float | int]) -> Intrinsics:
        return cls(
            fx=float(data["fx"]),
            fy=float(data["fy"]),
            cx=float(data["cx"]),
            cy=float(data["cy"]),
            width=int(data["width"]),
            height=int(data["height"]),
        )


def _check_pose(name: str, pose: NDArray[np.float64]) -> None:
    if pose.shape != (4, 4):
        raise ValueError(f"{name} has shape {pose.shape}: must be (4, 4)")
    if not np.all(np.isfinite(pose)):
        raise ValueError(f"{name} contains non-finite values")
    if not np.allclose(pose[3], [0.0, 0.0, 0.0, 1.0], atol=1e-9):
        raise ValueError(f"{name} last row is {pose[3].tolist()}: must be [0, 0, 0, 1]")
    rot = pose[:3, :3]
    if not np.allclose(rot.T @ rot, np.eye(3), atol=1e-6) or np.linalg.det(rot) < 0.0:
        raise ValueError(f"{name} rotation block is not a proper rotation (R^T R = I, det = +1)")


@dataclass(frozen=True, eq=False)
class Frame:
    """One RGB-D frame.

    rgb: (H, W, 3) uint8, RGB order. depth: (H, W) float32 [m], 0 = invalid (NaN and inf
    are tolerated, as real drivers produce them, and treated as invalid downstream).
    stamp_s: capture time [s] on the simulation clock. camera_to_world: (4, 4) float64,
    optical frame -> world.
    """

    rgb: NDArray[np.uint8]
    depth: NDArray[np.float32]
    stamp_s: float
    intrinsics: Intrinsics
    camera_to_world: NDArray[np.float64]

    def __post_init__(self) -> None:
        if not isinstance(self.intrinsics, Intrinsics):
            raise ValueError(f"Frame.intrinsics is {type(self.intrinsics).__name__}: "
                             "must be Intrinsics")
        h, w = self.intrinsics.height, self.intrinsics.width
        rgb = self.rgb
        if not isinstance(rgb, np.ndarray) or rgb.dtype != np.uint8 or rgb.shape != (h, w, 3):
            desc = f"{getattr(rgb, 'dtype', type(rgb))} {getattr(rgb, 'shape', '')}"
            raise ValueError(f"Frame.rgb is {desc}: must be uint8 of shape ({h}, {w}, 3)")
        depth = self.depth
        if not isinstance(depth, np.ndarray) or depth.dtype != np.float32 or depth.shape != (h, w):
            desc = f"{getattr(depth, 'dtype', type(depth))} {getattr(depth, 'shape', '')}"
            raise ValueError(f"Frame.depth is {desc}: must be float32 of shape ({h}, {w})")
        if not math.isfinite(self.stamp_s):
            raise ValueError(f"Frame.stamp_s={self.stamp_s!r}: must be finite")
        pose = np.asarray(self.camera_to_world, dtype=np.float64)
        _check_pose("Frame.camera_to_world", pose)
        object.__setattr__(self, "camera_to_world", pose)
        object.__setattr__(self, "stamp_s", float(self.stamp_s))


class FrameSource(ABC):
    """Anything that yields frames: the simulated camera, a recording, a synthetic scene."""

    @property
    @abstractmethod
    def intrinsics(self) -> Intrinsics:
        """Intrinsics shared by all frames of this source."""

    @abstractmethod
    def frames(self) -> Iterator[Frame]:
        """Frames in increasing stamp order."""

    def __iter__(self) -> Iterator[Frame]:
        return self.frames()
