"""The ball detector's tuning and results: ``DetectorConfig``, ``DetectorMode``, ``Detection``.

``detector.BallDetector`` is configured with a ``DetectorConfig`` (colour band in OpenCV
HSV, ``rgb_to_hsv_cv``; MOG2, clean-up, region of interest, ego-motion and held-ball
settings) and returns a ``Detection`` per frame, tagged with the ``DetectorMode`` its
foreground came from. ``colour`` learns the colour band of a ``DetectorConfig``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["Detection", "DetectorConfig", "DetectorMode", "rgb_to_hsv_cv"]


def rgb_to_hsv_cv(rgb: tuple[int, int, int]) -> tuple[int, int, int]:
    """OpenCV HSV (H in [0, 180), S, V in [0, 255]) of an RGB colour."""
    px = np.array([[rgb]], dtype=np.uint8)
    h, s, v = cv2.cvtColor(px, cv2.COLOR_RGB2HSV)[0, 0]
    return int(h), int(s), int(v)


@dataclass(frozen=True)
class DetectorConfig:
    """Detector tuning. Defaults match paper 003 (3 mixtures, shadows) and the orange ball.

    hsv_lower / hsv_upper: OpenCV HSV bounds of the ball colour (H in [0, 180)); a lower
    hue above the upper one is a band that wraps through red (H >= lower or H <= upper).
    history, var_threshold, nmixtures, detect_shadows: MOG2 parameters; keep_shadow_pixels:
    pass MOG2's shadow-labelled pixels on to the colour filter (which removes shadows)
    instead of dropping them. learning_rate: MOG2 learning rate while detecting (small and
    fixed: with OpenCV's automatic 1/n a slowly moving ball is absorbed into the
    background within a few frames of learning).
    kernel_px, erode_iterations, dilate_iterations, blur_ksize_px: noise clean-up.
    min_area_px: smallest blob accepted [px]. roi_margin: ROI half size in multiples of the
    expected ball radius in pixels (plus roi_min_half_px). diff_threshold: background
    difference (max over channels, levels) that counts as foreground inside the ROI.
    flood_fraction: full-frame foreground fraction above which the model is declared
    invalid. max_rotation_rad / max_translation_m: pose change from the learned pose that
    invalidates the model. relearn_frames: steady frames to relearn from.
    mask_held_ball: the ball is usually in view, held still, while the background is learned,
    so its image becomes background and a slowly leaving ball is seen only as a crescent
    (biased centroid, rejected area). With this on, the largest ball-coloured blob of the
    learned background (dilated by held_ball_dilate_px) is "background unknown": there the
    colour filter alone decides (a pixel that shows the ball now is ball-coloured; one the
    ball has left shows the real background and is not), but only in frames where a
    ball-coloured foreground of at least min_area_px appears outside that region (the ball
    has started to move), so a static ball-coloured object stays background.
    convex_hull: the blob's moments (eq. 11) and area are those of the convex hull of its
    largest contour (the image of a sphere is convex, so a concavity is an occlusion by
    something thin in front of it: the pendulum's rod notches the top of the ball's image).
    ``Detection.mask`` stays the blob itself; the outline fit keeps only its points on the
    hull (``geometry.silhouette_measurement``). Evidence on rendered frames (dev seeds
    0-2, all drop heights): without it the notch put the centroid 1.0 px low and the
    outline fit 2.3 % too far; with it -0.2 px and 0.5 % (docs/perception.md). Off: the
    filled contour AND-ed with the mask, holes included.
    colour_only_search: in colour-only mode (no valid background: the camera moved) a
    full-frame search returns the largest ball-coloured blob instead of nothing, so a
    track can start. For a camera on a moving trunk, whose pose never stays within
    max_rotation_rad / max_translation_m long enough to relearn; the view must hold no
    other ball-coloured object. Off: a standing robot's camera starts tracks only from
    the background model (a static ball-coloured object never starts one).
    """

    hsv_lower: tuple[int, int, int] = (0, 120, 60)
    hsv_upper: tuple[int, int, int] = (22, 255, 255)
    history: int = 500
    var_threshold: float = 16.0
    nmixtures: int = 3
    detect_shadows: bool = True
    keep_shadow_pixels: bool = True
    learning_rate: float = 0.001
    kernel_px: int = 3
    erode_iterations: int = 1
    dilate_iterations: int = 2
    blur_ksize_px: int = 5
    min_area_px: int = 30
    roi_margin: float = 1.4
    roi_min_half_px: int = 16
    diff_threshold: int = 30
    flood_fraction: float = 0.25
    max_rotation_rad: float = math.radians(0.3)
    max_translation_m: float = 0.003
    relearn_frames: int = 5
    mask_held_ball: bool = True
    held_ball_dilate_px: int = 2
    convex_hull: bool = True
    colour_only_search: bool = False

    def __post_init__(self) -> None:
        for name in ("hsv_lower", "hsv_upper"):
            value = getattr(self, name)
            if len(value) != 3 or not (0 <= value[0] <= 180) or not all(
                0 <= c <= 255 for c in value[1:]
            ):
                raise ValueError(f"{name}={value}: allowed range is H in [0, 180], S, V in "
                                 "[0, 255]")
        if any(lo > hi for lo, hi in zip(self.hsv_lower[1:], self.hsv_upper[1:], strict=True)):
            raise ValueError(f"hsv_lower={self.hsv_lower}: S and V must be <= hsv_upper="
                             f"{self.hsv_upper}'s")
        checks: list[tuple[str, bool, str]] = [
            ("history", self.history >= 1, ">= 1"),
            ("var_threshold", self.var_threshold > 0.0, "> 0"),
            ("nmixtures", 1 <= self.nmixtures <= 10, "[1, 10]"),
            ("learning_rate", self.learning_rate == -1.0 or 0.0 <= self.learning_rate <= 1.0,
             "-1 (automatic) or [0, 1]"),
            ("kernel_px", self.kernel_px >= 1 and self.kernel_px % 2 == 1, "odd and >= 1"),
            ("erode_iterations", self.erode_iterations >= 0, ">= 0"),
            ("dilate_iterations", self.dilate_iterations >= 0, ">= 0"),
            ("blur_ksize_px", self.blur_ksize_px >= 1 and self.blur_ksize_px % 2 == 1,
             "odd and >= 1"),
            ("min_area_px", self.min_area_px >= 1, ">= 1"),
            ("roi_margin", self.roi_margin >= 1.0, ">= 1"),
            ("roi_min_half_px", self.roi_min_half_px >= 4, ">= 4"),
            ("diff_threshold", 1 <= self.diff_threshold <= 255, "[1, 255]"),
            ("flood_fraction", 0.0 < self.flood_fraction <= 1.0, "(0, 1]"),
            ("max_rotation_rad", self.max_rotation_rad > 0.0, "> 0"),
            ("max_translation_m", self.max_translation_m > 0.0, "> 0"),
            ("relearn_frames", self.relearn_frames >= 1, ">= 1"),
            ("held_ball_dilate_px", self.held_ball_dilate_px >= 0, ">= 0"),
        ]
        for name, ok, allowed in checks:
            if not ok:
                raise ValueError(f"{name}={getattr(self, name)!r}: allowed range is {allowed}")


class DetectorMode(Enum):
    """What the foreground is computed from."""

    UNTRAINED = "untrained"  # no background learned yet: colour only
    MOG2 = "mog2"  # background model valid at the current pose
    COLOUR_ONLY = "colour-only"  # camera moved or scene flooded: colour only, relearning


@dataclass(frozen=True, eq=False)
class Detection:
    """A detected blob.

    centroid_px: (2,) continuous pixel coordinates (pixel centres at +0.5) of eq. 11;
    area_px: blob pixels (M00; of its convex hull with ``DetectorConfig.convex_hull``);
    mask: (H, W) uint8 full-frame blob mask (255 = ball);
    bbox: (x, y, w, h) of the blob; roi: (x0, y0, x1, y1) searched; mode: foreground source.
    """

    centroid_px: NDArray[np.float64]
    area_px: int
    mask: NDArray[np.uint8]
    bbox: tuple[int, int, int, int]
    roi: tuple[int, int, int, int]
    mode: DetectorMode
    foreground_fraction: float
