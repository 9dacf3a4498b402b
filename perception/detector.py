"""Moving-ball detector: MOG2 background subtraction + colour filter + image moments.

Paper 003 section III-A: a Gaussian-mixture background model [18] with 3 mixtures on the
RGB image, then erosion, dilation and blurring against noise, then a colour filter that
removes the shadow and small colour variations; the centroid of the moving object is
C = (M10 / M00, M01 / M00), eq. 11, the image moments of its foreground pixels.

Choices this module makes (docs/perception.md):

- The background is learned by ``learn_background`` from frames taken before the ball
  moves, because MOG2 marks the whole first frame as foreground.
- MOG2's shadow label (127) is not trusted (its shadow test also fires on the saturated
  ball over a bright grey wall): foreground and shadow pixels are AND-ed with an HSV
  colour mask, which removes the real shadows, as the paper does;
  the largest blob of at least ``min_area_px`` (cv2.findContours) is the ball, and its
  centroid is eq. 11 over the blob's pixels (cv2.moments on the filled blob).
- Region of interest: given a predicted pixel position (from the tracker), the detector
  works inside a window around it only. There the foreground is the difference to the MOG2
  background image (its per-pixel dominant mode, read once after learning) instead of a
  full-frame MOG2 update, which is what makes a tracked frame cheap.
- Ego-motion: the background model only holds for the camera pose it was learned at. When
  the frame's pose moves away from it (rotation > ``max_rotation_rad`` or translation >
  ``max_translation_m``), or when the full-frame foreground fraction exceeds
  ``flood_fraction`` (a shaken camera, a light switched), the detector falls back to
  colour-only detection (in the ROI when tracking, else full frame) and relearns a fresh
  MOG2 from the next ``relearn_frames`` frames taken at a steady pose; the relearned
  model is then used at that pose. While colour-only, the detector only continues an
  existing track inside its ROI and returns nothing for a full-frame search, so a moving
  camera (or a switched light) cannot start a track on a static ball-coloured object.
  A camera on a walking or trotting trunk never holds a pose long enough to relearn:
  ``colour_only_search`` lets its full-frame search return the largest ball-coloured
  blob, so a track can start (the view must then hold no other ball-coloured object).
- Before any background is learned (UNTRAINED) a full-frame search is colour-only.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import cv2
import numpy as np
from numpy.typing import NDArray

from perception.detector_types import Detection, DetectorConfig, DetectorMode, rgb_to_hsv_cv
from perception.frame import Frame

__all__ = ["BallDetector", "Detection", "DetectorConfig", "DetectorMode", "rgb_to_hsv_cv"]

_DEFAULT_CONFIG = DetectorConfig()  # BallDetector's default, built once (as a default would be)


def _pose_change(a: NDArray[np.float64], b: NDArray[np.float64]) -> tuple[float, float]:
    """Rotation angle [rad] and translation [m] between two poses."""
    rel = a[:3, :3].T @ b[:3, :3]
    cos = max(-1.0, min(1.0, 0.5 * (float(np.trace(rel)) - 1.0)))
    return math.acos(cos), float(np.linalg.norm(a[:3, 3] - b[:3, 3]))


class BallDetector:
    """Detects the ball in frames; stateful (background model, ego-motion handling)."""

    def __init__(self, config: DetectorConfig = _DEFAULT_CONFIG) -> None:
        self.config = config
        self._kernel = cv2.getStructuringElement(
            cv2.MORPH_ELLIPSE, (config.kernel_px, config.kernel_px)
        )
        # how far the clean-up (erosion, dilation, blur) reaches from a foreground pixel
        self._clean_reach_px = (config.kernel_px // 2) * (
            config.erode_iterations + config.dilate_iterations) + config.blur_ksize_px // 2
        self._lower = np.array(config.hsv_lower, dtype=np.uint8)
        self._upper = np.array(config.hsv_upper, dtype=np.uint8)
        self._wraps = config.hsv_lower[0] > config.hsv_upper[0]
        # a wrapping hue band: [lower, 180] and [0, upper] (the same S and V bounds)
        self._lower_from_0 = np.array((0, *config.hsv_lower[1:]), dtype=np.uint8)
        self._upper_to_180 = np.array((180, *config.hsv_upper[1:]), dtype=np.uint8)
        self._buffers: dict[str, NDArray[np.uint8]] = {}
        self._moved_cache: dict[bytes, bool] = {}
        self.reset()

    def _buf(self, name: str, shape: tuple[int, ...]) -> NDArray[np.uint8]:
        """A reused, C-contiguous uint8 work array of this shape (contents undefined): the
        tracked-frame path's intermediates, written by OpenCV through dst=, so a frame
        allocates (and page-faults) no fresh images for them. Never returned to callers."""
        size = shape[0] * shape[1] * (shape[2] if len(shape) == 3 else 1)
        store = self._buffers.get(name)
        if store is None or store.size < size:
            store = np.empty(max(size, 1), dtype=np.uint8)
            self._buffers[name] = store
        return store[:size].reshape(shape)

    def _moved(self, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
        """Whether pose b is farther than max_rotation_rad or max_translation_m from pose a
        (``_pose_change``); the decision is cached by the poses' bytes (a static camera
        repeats the same pair every frame)."""
        key = a.tobytes() + b.tobytes()
        moved = self._moved_cache.get(key)
        if moved is None:
            rot, trans = _pose_change(a, b)
            moved = rot > self.config.max_rotation_rad or trans > self.config.max_translation_m
            if len(self._moved_cache) >= 8:
                self._moved_cache.clear()
            self._moved_cache[key] = moved
        return moved

    def _new_model(self) -> cv2.BackgroundSubtractorMOG2:
        c = self.config
        model = cv2.createBackgroundSubtractorMOG2(
            history=c.history, varThreshold=c.var_threshold, detectShadows=c.detect_shadows
        )
        model.setNMixtures(c.nmixtures)
        return model

    def reset(self) -> None:
        """Forget the background model."""
        self._model: cv2.BackgroundSubtractorMOG2 | None = None
        self._background: NDArray[np.uint8] | None = None
        self._background_pose: NDArray[np.float64] | None = None
        self._held_mask: NDArray[np.uint8] | None = None
        self._held_bbox: tuple[int, int, int, int] | None = None  # (x0, y0, x1, y1)
        self._held_blob: NDArray[np.uint8] | None = None
        self._relearn_model: cv2.BackgroundSubtractorMOG2 | None = None
        self._relearn_count = 0
        self._last_pose: NDArray[np.float64] | None = None
        self._last_stamp: float | None = None
        self._last_consumed = False
        self.mode = DetectorMode.UNTRAINED
        self.last_foreground_fraction = 0.0
        self.relearn_events = 0

    # ---------------------------------------------------------------- background
    def learn_background(self, frames: Iterable[Frame]) -> int:
        """Learn the background from frames taken before the ball moves; returns how many."""
        model = self._new_model()
        n = 0
        last: Frame | None = None
        for frame in frames:
            model.apply(frame.rgb, learningRate=-1.0)
            last = frame
            n += 1
        if last is None:
            raise ValueError("learn_background: got no frames")
        self._install(model, last.camera_to_world)
        return n

    def _install(self, model: cv2.BackgroundSubtractorMOG2, pose: NDArray[np.float64]) -> None:
        self._model = model
        self._background = model.getBackgroundImage()
        self._background_pose = pose.copy()
        self._held_mask = self._held_ball_mask(self._background)
        self._held_bbox = None
        if self._held_mask is not None:
            hx, hy, hw, hh = cv2.boundingRect(self._held_mask)
            self._held_bbox = (hx, hy, hx + hw, hy + hh)
        self._relearn_model = None
        self._relearn_count = 0
        self.mode = DetectorMode.MOG2

    def _held_ball_mask(self, background: NDArray[np.uint8]) -> NDArray[np.uint8] | None:
        """Largest ball-coloured blob of the background image (dilated), or None."""
        c = self.config
        self._held_blob = None
        if not c.mask_held_ball:
            return None
        colour = self._colour(background)
        count, labels, stats, _ = cv2.connectedComponentsWithStats(colour, connectivity=8)
        if count <= 1:
            return None
        best = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        if stats[best, cv2.CC_STAT_AREA] < c.min_area_px:
            return None
        mask = np.where(labels == best, 255, 0).astype(np.uint8)
        self._held_blob = mask
        if c.held_ball_dilate_px:
            k = 2 * c.held_ball_dilate_px + 1
            mask = cv2.dilate(mask, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (k, k)))
        return mask

    @property
    def held_ball_mask(self) -> NDArray[np.uint8] | None:
        """(H, W) uint8 mask (255) where the learned background shows the held ball."""
        return self._held_mask

    @property
    def held_ball_blob(self) -> NDArray[np.uint8] | None:
        """(H, W) uint8 mask (255) of the held ball's blob itself, not dilated (for
        measuring where it is: the dilated mask's outline is 2 px too large)."""
        return self._held_blob if self._held_mask is not None else None

    def _invalidate(self) -> None:
        self.mode = DetectorMode.COLOUR_ONLY
        self._relearn_model = None
        self._relearn_count = 0
        self.relearn_events += 1

    def _update_pose_state(self, frame: Frame) -> bool:
        """Switch to colour-only on a pose change; relearn once the pose is steady.

        Returns True when this frame was consumed by the relearning model (detect it
        colour-only).
        """
        c = self.config
        pose = frame.camera_to_world
        steady = True
        if self._last_pose is not None:
            steady = not self._moved(self._last_pose, pose)
        self._last_pose = pose
        if self.mode is DetectorMode.MOG2 and self._background_pose is not None:
            if self._moved(self._background_pose, pose):
                self._invalidate()
        if self.mode is not DetectorMode.COLOUR_ONLY:
            return False
        if not steady:
            self._relearn_model, self._relearn_count = None, 0
            return True
        if self._relearn_model is None:
            self._relearn_model = self._new_model()
        self._relearn_model.apply(frame.rgb, learningRate=-1.0)
        self._relearn_count += 1
        if self._relearn_count >= c.relearn_frames:
            self._install(self._relearn_model, pose)
        return True

    # ---------------------------------------------------------------- detection
    def _clean(self, fg: NDArray[np.uint8], binary: bool = False,
               reuse: bool = False) -> NDArray[np.uint8]:
        """Erosion, dilation, blur, threshold. binary: fg is already 0 / 255 (the ROI's
        difference mask), so the shadow threshold, which maps it to itself, is skipped;
        reuse: write into the detector's work buffers (the result is one of them)."""
        c = self.config
        # MOG2 marks shadows 127. Its shadow test also fires on a saturated colour over a
        # brighter grey background, so shadow pixels stay candidates by default and the
        # colour filter removes the real shadows, as in paper 003.
        if not binary:
            level = 100 if c.keep_shadow_pixels else 200
            _, fg = cv2.threshold(fg, level, 255, cv2.THRESH_BINARY)
        shape = fg.shape
        if c.erode_iterations:
            fg = cv2.erode(fg, self._kernel, iterations=c.erode_iterations,
                           dst=self._buf("erode", shape) if reuse else None)
        if c.dilate_iterations:
            fg = cv2.dilate(fg, self._kernel, iterations=c.dilate_iterations,
                            dst=self._buf("dilate", shape) if reuse else None)
        if c.blur_ksize_px > 1:
            fg = cv2.GaussianBlur(fg, (c.blur_ksize_px, c.blur_ksize_px), 0,
                                  dst=self._buf("blur", shape) if reuse else None)
        _, fg = cv2.threshold(fg, 64, 255, cv2.THRESH_BINARY,
                              dst=self._buf("clean", shape) if reuse else None)
        return fg

    def _colour(self, rgb: NDArray[np.uint8], reuse: bool = False) -> NDArray[np.uint8]:
        if self._wraps:
            return self._colour_wrapped(rgb)
        if not reuse:
            return cv2.inRange(cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV), self._lower, self._upper)
        h, w = rgb.shape[:2]
        hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV, dst=self._buf("hsv", (h, w, 3)))
        return cv2.inRange(hsv, self._lower, self._upper, dst=self._buf("colour", (h, w)))

    def _colour_wrapped(self, rgb: NDArray[np.uint8]) -> NDArray[np.uint8]:
        """The colour mask of a hue band through red: [lower, 180] OR [0, upper]."""
        hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
        high = cv2.inRange(hsv, self._lower, self._upper_to_180)
        return cv2.bitwise_or(high, cv2.inRange(hsv, self._lower_from_0, self._upper))

    def detect(
        self,
        frame: Frame,
        predicted_px: NDArray[np.float64] | None = None,
        expected_radius_px: float | None = None,
    ) -> Detection | None:
        """Detect the ball; with predicted_px (and expected_radius_px) only inside an ROI."""
        c = self.config
        h, w = frame.rgb.shape[:2]
        if frame.stamp_s != self._last_stamp:  # a second search of the same frame: no update
            self._last_consumed = self._update_pose_state(frame)
            self._last_stamp = frame.stamp_s
        consumed = self._last_consumed
        use_roi = predicted_px is not None and bool(np.all(np.isfinite(predicted_px)))
        if use_roi:
            assert predicted_px is not None
            radius = expected_radius_px if expected_radius_px and expected_radius_px > 0 else 10.0
            half = int(max(c.roi_margin * radius, c.roi_min_half_px))
            cu, cv_ = int(predicted_px[0]), int(predicted_px[1])
            x0, x1 = max(cu - half, 0), min(cu + half + 1, w)
            y0, y1 = max(cv_ - half, 0), min(cv_ + half + 1, h)
            if x0 >= x1 or y0 >= y1:
                use_roi = False
        if not use_roi:
            x0, y0, x1, y1 = 0, 0, w, h
        roi_rgb = frame.rgb[y0:y1, x0:x1]
        mode = self.mode
        if mode is DetectorMode.MOG2 and not consumed and use_roi:
            return self._detect_roi(roi_rgb, (x0, y0, x1, y1), (h, w))
        colour = self._colour(roi_rgb)
        if mode is DetectorMode.MOG2 and not consumed:
            assert self._model is not None and self._background is not None
            fg = self._model.apply(frame.rgb, learningRate=c.learning_rate)
            fg = self._clean(fg)
            fraction = float(np.count_nonzero(fg)) / fg.size
            self.last_foreground_fraction = fraction
            if fraction > c.flood_fraction:
                self._invalidate()
                mode = DetectorMode.COLOUR_ONLY
                mask = colour
            else:
                mask = self._with_held_ball(fg, colour, (0, 0, w, h))
        else:
            self.last_foreground_fraction = float("nan")
            fraction = float("nan")
            if mode is DetectorMode.MOG2:  # this frame went to the relearning model
                mode = DetectorMode.COLOUR_ONLY
            mask = colour
        if mode is DetectorMode.COLOUR_ONLY and not use_roi and not c.colour_only_search:
            return None  # no background: continue a track in its ROI, start none
        return self._largest_blob(mask, (x0, y0, x1, y1), (h, w), mode, fraction)

    def _with_held_ball(self, fg: NDArray[np.uint8], colour: NDArray[np.uint8],
                        box: tuple[int, int, int, int],
                        reuse: bool = False) -> NDArray[np.uint8]:
        """fg AND colour, where the held ball's region counts as foreground once something
        ball-coloured moves outside it (``DetectorConfig.mask_held_ball``); box: (x0, y0,
        x1, y1) of fg in the frame. reuse: write into the work buffers."""
        shape = fg.shape
        mask = cv2.bitwise_and(fg, colour, dst=self._buf("mask", shape) if reuse else None)
        if self._held_mask is None or not self._held_overlaps(box):
            # (no held-ball pixel in box: OR-ing the empty region changes nothing)
            return mask
        x0, y0, x1, y1 = box
        held = self._held_mask[y0:y1, x0:x1]
        # only once something ball-coloured moves outside the held region (a static
        # ball-coloured object stays background)
        outside = cv2.bitwise_not(held, dst=self._buf("not_held", shape) if reuse else None)
        moving = cv2.countNonZero(cv2.bitwise_and(mask, outside, dst=outside))
        if moving >= self.config.min_area_px:
            grown = cv2.bitwise_or(fg, held, dst=outside)
            mask = cv2.bitwise_and(grown, colour, dst=mask)
        return mask

    def _held_overlaps(self, box: tuple[int, int, int, int]) -> bool:
        """Whether the held ball's bounding box meets box (x0, y0, x1, y1)."""
        if self._held_bbox is None:
            return False
        hx0, hy0, hx1, hy1 = self._held_bbox
        x0, y0, x1, y1 = box
        return hx0 < x1 and x0 < hx1 and hy0 < y1 and y0 < hy1

    def _detect_roi(self, roi_rgb: NDArray[np.uint8], roi: tuple[int, int, int, int],
                    shape: tuple[int, int]) -> Detection | None:
        """The tracked-frame path: difference to the learned background inside the ROI.

        Same result as cleaning and colour-filtering the whole ROI, computed only on the
        bounding box of the raw foreground (and of the held-ball region), grown by the
        clean-up's reach: outside it the foreground is zero, and zero padding wider than
        the erosion, dilation and blur kernels leaves the result inside unchanged. The
        channel maximum of the difference is tested as "any channel above the
        threshold" (per-channel threshold, then grey > 0), without splitting channels.
        """
        c = self.config
        assert self._background is not None
        x0, y0, x1, y1 = roi
        rh, rw = y1 - y0, x1 - x0
        diff = cv2.absdiff(roi_rgb, self._background[y0:y1, x0:x1],
                           dst=self._buf("diff", (rh, rw, 3)))
        cv2.threshold(diff, c.diff_threshold, 255, cv2.THRESH_BINARY, dst=diff)
        fg = cv2.cvtColor(diff, cv2.COLOR_RGB2GRAY, dst=self._buf("fg", (rh, rw)))
        cv2.threshold(fg, 0, 255, cv2.THRESH_BINARY, dst=fg)
        area = rw * rh
        if self._held_mask is not None and self._held_overlaps(roi):
            both = cv2.bitwise_or(fg, self._held_mask[y0:y1, x0:x1],
                                  dst=self._buf("fg_held", (rh, rw)))
            bx, by, bw, bh = cv2.boundingRect(both)
        else:  # no held-ball pixel in the ROI: the OR is fg itself
            bx, by, bw, bh = cv2.boundingRect(fg)
        if bw == 0 or bh == 0:
            self.last_foreground_fraction = 0.0
            return None
        pad = self._clean_reach_px + 1
        cx0, cy0 = max(bx - pad, 0), max(by - pad, 0)
        cx1, cy1 = min(bx + bw + pad, rw), min(by + bh + pad, rh)
        fg = self._clean(fg[cy0:cy1, cx0:cx1], binary=True, reuse=True)
        fraction = float(cv2.countNonZero(fg)) / area
        self.last_foreground_fraction = fraction
        colour = self._colour(roi_rgb[cy0:cy1, cx0:cx1], reuse=True)
        mask = self._with_held_ball(fg, colour, (x0 + cx0, y0 + cy0, x0 + cx1, y0 + cy1),
                                    reuse=True)
        return self._largest_blob(mask, roi, shape, DetectorMode.MOG2, fraction,
                                  offset=(x0 + cx0, y0 + cy0), reuse=True)

    def _largest_blob(
        self, mask: NDArray[np.uint8], roi: tuple[int, int, int, int], shape: tuple[int, int],
        mode: DetectorMode, fraction: float, offset: tuple[int, int] | None = None,
        reuse: bool = False,
    ) -> Detection | None:
        """The largest blob of mask (whose top-left pixel is at offset in the frame, the
        ROI's corner by default). reuse: draw the hull into a work buffer."""
        contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        if not contours:
            return None
        best = max(contours, key=cv2.contourArea)
        bx, by, bw, bh = cv2.boundingRect(best)
        if self.config.convex_hull:  # moments of the hull (holes and notches filled)
            if reuse:
                hull = self._buf("hull", (bh, bw))
                hull.fill(0)
            else:
                hull = np.zeros((bh, bw), dtype=np.uint8)
            cv2.drawContours(hull, [cv2.convexHull(best)], -1, 255, thickness=cv2.FILLED,
                             offset=(-bx, -by))
            m = cv2.moments(hull, binaryImage=True)
            area = int(round(m["m00"]))
            if area < self.config.min_area_px:
                return None
        x0, y0 = (roi[0], roi[1]) if offset is None else offset
        # the blob: its filled contour AND the mask, drawn straight into the full-frame mask
        full = np.zeros(shape, dtype=np.uint8)
        cv2.drawContours(full, [best], -1, 255, thickness=cv2.FILLED, offset=(x0, y0))
        blob = full[y0 + by : y0 + by + bh, x0 + bx : x0 + bx + bw]
        cv2.bitwise_and(blob, mask[by : by + bh, bx : bx + bw], dst=blob)
        if not self.config.convex_hull:
            m = cv2.moments(blob, binaryImage=True)
            area = int(round(m["m00"]))
            if area < self.config.min_area_px:
                return None
        # eq. 11 over pixel indices, + 0.5 to continuous coordinates (pixel centres)
        centroid = np.array(
            [x0 + bx + m["m10"] / m["m00"] + 0.5, y0 + by + m["m01"] / m["m00"] + 0.5]
        )
        return Detection(
            centroid_px=centroid, area_px=area, mask=full, bbox=(x0 + bx, y0 + by, bw, bh),
            roi=roi, mode=mode, foreground_fraction=fraction,
        )
