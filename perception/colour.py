"""The ball's colour: a user's description of it, or a band learned from the recording.

``parse_ball_colour`` turns a named colour, an RGB or hex value, or an explicit OpenCV HSV
range into a ``ColourBand`` (the detector's ``hsv_lower`` / ``hsv_upper``).
``learn_ball_colour`` learns the band from the first confirmed moving blob of the ball's
size: MOG2 foreground against the background frames, a blob whose area is that of a sphere
of the given radius at the blob's measured depth, seen in two consecutive frames at
different places (a moving ball, not a flicker), away from the image border.

OpenCV HSV: H in [0, 180) (degrees / 2), S and V in [0, 255]. A band whose lower hue is
above its upper hue wraps through red (``DetectorConfig``).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from perception.detector_types import DetectorConfig, rgb_to_hsv_cv
from perception.frame import Frame

__all__ = [
    "NAMED_COLOURS",
    "ColourBand",
    "ColourLearningError",
    "LearnedColour",
    "learn_ball_colour",
    "parse_ball_colour",
]

#: Named colours of ``parse_ball_colour`` (sRGB); "orange" is the default band itself.
NAMED_COLOURS: dict[str, tuple[int, int, int]] = {
    "red": (210, 30, 30), "orange": (230, 90, 20), "yellow": (230, 210, 30),
    "green": (40, 170, 60), "cyan": (30, 190, 200), "blue": (30, 70, 200),
    "purple": (120, 40, 170), "magenta": (200, 40, 170), "pink": (235, 90, 150),
}
#: Half width of the hue band around a given colour's hue [OpenCV hue units, 2 deg].
HUE_HALF_WIDTH = 10
#: A colour with less saturation than this cannot be told from grey walls and floors.
MIN_SATURATION = 60


class ColourLearningError(ValueError):
    """No blob in the recording qualified as the ball (the message says what was seen)."""


@dataclass(frozen=True)
class ColourBand:
    """OpenCV HSV bounds (H in [0, 180], S, V in [0, 255]); lower H > upper H wraps."""

    hsv_lower: tuple[int, int, int]
    hsv_upper: tuple[int, int, int]

    def __post_init__(self) -> None:
        DetectorConfig(hsv_lower=self.hsv_lower, hsv_upper=self.hsv_upper)  # validates

    def describe(self) -> str:
        return f"HSV {self.hsv_lower} to {self.hsv_upper}"


def _band_around(rgb: tuple[int, int, int], what: str) -> ColourBand:
    h, s, v = rgb_to_hsv_cv(rgb)
    if s < MIN_SATURATION:
        raise ValueError(f"{what}: saturation {s} is below {MIN_SATURATION} (of 255): a grey or "
                         "white ball cannot be told from the background by colour")
    lo_h, hi_h = (h - HUE_HALF_WIDTH) % 180, (h + HUE_HALF_WIDTH) % 180
    # shading darkens the ball and highlights desaturate it: wide S and V bands
    return ColourBand((lo_h, max(MIN_SATURATION // 2, s // 2), max(30, v // 4)),
                      (hi_h, 255, 255))


def _ints(text: str, n: int, what: str) -> tuple[int, ...]:
    parts = [p for p in re.split(r"[,\s]+", text.strip()) if p]
    try:
        values = tuple(int(p) for p in parts)
    except ValueError:
        raise ValueError(f"{what}: expected {n} integers, got {text!r}") from None
    if len(values) != n:
        raise ValueError(f"{what}: expected {n} integers, got {text!r}")
    return values


def parse_ball_colour(text: str, flag: str = "--ball-colour") -> ColourBand:
    """A ColourBand from a colour name (``NAMED_COLOURS``), "R,G,B" (0-255), "#RRGGBB", or
    "hsv:H,S,V-H,S,V" (an explicit OpenCV range). ValueError naming flag otherwise."""
    t = text.strip().lower()
    if t == "orange":
        d = DetectorConfig()
        return ColourBand(d.hsv_lower, d.hsv_upper)
    if t in NAMED_COLOURS:
        return _band_around(NAMED_COLOURS[t], f"{flag} {text}")
    if t.startswith("hsv:"):
        halves = t[4:].split("-")
        if len(halves) != 2:
            raise ValueError(f"{flag} {text!r}: an HSV range is hsv:H,S,V-H,S,V")
        lo = _ints(halves[0], 3, f"{flag} {text!r}")
        hi = _ints(halves[1], 3, f"{flag} {text!r}")
        try:
            return ColourBand(lo, hi)  # type: ignore[arg-type]
        except ValueError as err:
            raise ValueError(f"{flag} {text!r}: {err}") from None
    if re.fullmatch(r"#?[0-9a-f]{6}", t):
        h = t.lstrip("#")
        rgb = (int(h[0:2], 16), int(h[2:4], 16), int(h[4:6], 16))
        return _band_around(rgb, f"{flag} {text}")
    if "," in t:
        rgb = _ints(t, 3, f"{flag} {text!r}")
        if not all(0 <= c <= 255 for c in rgb):
            raise ValueError(f"{flag} {text!r}: RGB values must be in [0, 255]")
        return _band_around(rgb, f"{flag} {text}")  # type: ignore[arg-type]
    raise ValueError(f"{flag} {text!r}: expected auto, a colour name "
                     f"({', '.join(NAMED_COLOURS)}), R,G,B, #RRGGBB or hsv:H,S,V-H,S,V")


@dataclass(frozen=True)
class LearnedColour:
    """A band learned from a blob: where and when it was seen, and its size [px]."""

    band: ColourBand
    stamp_s: float
    centroid_px: tuple[float, float]
    area_px: int
    range_m: float
    frames_examined: int
    background_fraction: float
    """Fraction of the background image inside the band (near 0 for a distinct ball)."""

    def describe(self) -> str:
        u, v = self.centroid_px
        return (f"ball colour learned from the blob at ({u:.0f}, {v:.0f}) px, {self.area_px} "
                f"px, {self.range_m:.2f} m, t = {self.stamp_s:.3f} s (frame "
                f"{self.frames_examined} after the background): {self.band.describe()}; "
                f"{100 * self.background_fraction:.2f} % of the background image (a held "
                "ball included) in the band")


@dataclass(frozen=True)
class _Blob:
    centroid: NDArray[np.float64]
    area: int
    pixels: NDArray[np.bool_]  # (H, W)
    range_m: float


def _sphere_area_px(frame: Frame, centroid: NDArray, surface_depth_m: float,
                    radius_m: float) -> float:
    """Image area of a sphere whose nearest-surface median depth is surface_depth_m."""
    intr = frame.intrinsics
    ray = np.array([(centroid[0] - intr.cx) / intr.fx, (centroid[1] - intr.cy) / intr.fy, 1.0])
    # the median depth over a sphere's disc is about 0.75 r before its centre
    d = (surface_depth_m + 0.75 * radius_m) * float(np.linalg.norm(ray))
    if d <= radius_m:
        return math.inf
    cos_theta = 1.0 / float(np.linalg.norm(ray))
    r_px = math.sqrt(intr.fx * intr.fy) * radius_m / math.sqrt(d * d - radius_m * radius_m)
    return math.pi * r_px * r_px / cos_theta**3


def _ball_sized_blobs(frame: Frame, fg: NDArray[np.uint8], radius_m: float,
                      min_area_px: int) -> list[_Blob]:
    """Blobs of fg away from the border whose shape and area fit a sphere of radius_m at
    their measured depth (area within 0.7-1.4 of the expected, round bounding box)."""
    h, w = fg.shape
    count, labels, stats, cents = cv2.connectedComponentsWithStats(fg, connectivity=8)
    out = []
    for k in range(1, count):
        x, y, bw, bh, area = (int(v) for v in stats[k])
        if area < min_area_px or x <= 1 or y <= 1 or x + bw >= w - 1 or y + bh >= h - 1:
            continue
        if not (0.75 <= bw / bh <= 1.33 and 0.6 <= area / (bw * bh) <= 0.95):
            continue
        pixels = labels == k
        depth = frame.depth[pixels]
        depth = depth[depth > 0]
        if depth.size < 0.3 * area:
            continue
        z = float(np.median(depth))
        expected = _sphere_area_px(frame, cents[k], z, radius_m)
        if 0.7 <= area / expected <= 1.4:
            out.append(_Blob(np.asarray(cents[k]), area, pixels, z))
    return out


def _band_of(rgb: NDArray[np.uint8], pixels: NDArray[np.bool_]) -> ColourBand:
    """The hue band (circular, 2-98 % of the blob's hues plus 4) and S, V floors."""
    inner = cv2.erode(pixels.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    if np.count_nonzero(inner) >= 20:
        pixels = inner
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)[pixels].astype(np.float64)  # (n, 3)
    angle = hsv[:, 0] * (2.0 * math.pi / 180.0)
    centre = math.atan2(float(np.mean(np.sin(angle))), float(np.mean(np.cos(angle))))
    centre_h = (centre * 180.0 / (2.0 * math.pi)) % 180.0
    offset = (hsv[:, 0] - centre_h + 90.0) % 180.0 - 90.0  # signed hue distance
    lo = float(np.percentile(offset, 2)) - 4.0
    hi = float(np.percentile(offset, 98)) + 4.0
    lo, hi = min(lo, -6.0), max(hi, 6.0)
    s_lo = max(int(np.percentile(hsv[:, 1], 2)) - 25, MIN_SATURATION // 2)
    v_lo = max(int(0.6 * np.percentile(hsv[:, 2], 2)), 20)
    h_lo = int(math.floor(centre_h + lo)) % 180
    h_hi = int(math.ceil(centre_h + hi)) % 180
    return ColourBand((h_lo, s_lo, v_lo), (h_hi, 255, 255))


def _mog2(config: DetectorConfig, background: Sequence[Frame]) -> cv2.BackgroundSubtractorMOG2:
    model = cv2.createBackgroundSubtractorMOG2(
        history=config.history, varThreshold=config.var_threshold,
        detectShadows=config.detect_shadows)
    model.setNMixtures(config.nmixtures)
    for frame in background:
        model.apply(frame.rgb, learningRate=-1.0)
    return model


def _same_ball(a: _Blob, b: _Blob) -> bool:
    """b is a's ball one frame later: similar size, moved by 1 px to 3 radii."""
    r_px = math.sqrt(a.area / math.pi)
    step = float(np.linalg.norm(b.centroid - a.centroid))
    return 0.7 <= b.area / a.area <= 1.4 and 1.0 <= step <= 3.0 * r_px


def learn_ball_colour(
    background: Sequence[Frame], frames: Iterable[Frame], radius_m: float,
    config: DetectorConfig | None = None, max_frames: int = 200,
) -> LearnedColour:
    """The ball's colour band from the first confirmed moving blob of its size (module
    docstring). background: frames before the ball moves; frames: the following ones
    (read until a blob is confirmed, at most max_frames); config: the MOG2 parameters and
    min_area_px (default ``DetectorConfig()``). ColourLearningError if none."""
    if not background:
        raise ColourLearningError("colour learning needs background frames")
    config = config or DetectorConfig()
    model = _mog2(config, background)
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (3, 3))
    previous: list[_Blob] = []
    n = 0
    for frame in frames:
        n += 1
        fg = model.apply(frame.rgb, learningRate=config.learning_rate)
        _, fg = cv2.threshold(fg, 200, 255, cv2.THRESH_BINARY)  # shadows (127) out
        fg = cv2.morphologyEx(fg, cv2.MORPH_OPEN, kernel)
        blobs = _ball_sized_blobs(frame, fg, radius_m, config.min_area_px)
        for blob in blobs:
            if any(_same_ball(p, blob) for p in previous):
                band = _band_of(frame.rgb, blob.pixels)
                bg_mask = _band_mask(model.getBackgroundImage(), band)
                return LearnedColour(
                    band, frame.stamp_s, (float(blob.centroid[0]), float(blob.centroid[1])),
                    blob.area, blob.range_m, n, float(np.count_nonzero(bg_mask)) / bg_mask.size)
        previous = blobs
        if n >= max_frames:
            break
    raise ColourLearningError(
        f"--ball-colour auto: no moving blob the size of a {radius_m:g} m ball in {n} frames "
        "after the background (check --ball-radius, or give the colour: --ball-colour NAME, "
        "R,G,B, #RRGGBB or hsv:H,S,V-H,S,V)")


def _band_mask(rgb: NDArray[np.uint8], band: ColourBand) -> NDArray[np.uint8]:
    hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
    lo, hi = np.array(band.hsv_lower, np.uint8), np.array(band.hsv_upper, np.uint8)
    if band.hsv_lower[0] <= band.hsv_upper[0]:
        return cv2.inRange(hsv, lo, hi)
    top = cv2.inRange(hsv, lo, np.array((180, *band.hsv_upper[1:]), np.uint8))
    return cv2.bitwise_or(top, cv2.inRange(hsv, np.array((0, *band.hsv_lower[1:]), np.uint8), hi))
