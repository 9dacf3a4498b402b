"""The ball's outline in a blob mask, for the outline (silhouette) measurement.

``geometry.silhouette_measurement`` fits the cone of rays through the ball's outline; this
module traces that outline (the largest external contour of the mask) and leaves out the
arcs inside notches, which a sphere's convex image does not have: something thin in front
of the ball (the pendulum's rod) cut them.
"""

from __future__ import annotations

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["outline_points"]


def outline_points(
    mask: NDArray[np.uint8], hull_tolerance_px: float | None,
    bbox: tuple[int, int, int, int] | None,
) -> tuple[NDArray[np.float64], int] | None:
    """(N, 2) pixel coordinates of the largest outline of mask, without the arcs inside
    notches deeper than hull_tolerance_px (None: keep them), and how many points the
    whole outline has; None when mask has no outline. bbox: (x, y, w, h) of the mask's
    pixels when known."""
    h, w = mask.shape
    # trace the outline inside the blob's box only
    bx, by, bw, bh = cv2.boundingRect(mask) if bbox is None else bbox
    if bw == 0 or bh == 0:
        return None
    x0, y0 = max(bx - 1, 0), max(by - 1, 0)
    contours, _ = cv2.findContours(
        np.ascontiguousarray(mask[y0 : min(by + bh + 1, h), x0 : min(bx + bw + 1, w)]),
        cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE, offset=(x0, y0),
    )
    if not contours:
        return None
    contour = max(contours, key=cv2.contourArea)
    pts = contour.reshape(-1, 2).astype(np.float64)
    total = len(pts)
    if hull_tolerance_px is not None and total >= 4:
        keep_hull = _off_notches(contour, total, hull_tolerance_px)
        if keep_hull is not None:
            pts = pts[keep_hull]
    return pts, total


def _off_notches(contour: NDArray, total: int,
                 hull_tolerance_px: float) -> NDArray[np.bool_] | None:
    """(total,) mask of the contour's points that are not inside a notch (a convexity
    defect deeper than hull_tolerance_px); None for a self-intersecting contour (fit
    every point)."""
    hull_idx = cv2.convexHull(contour, returnPoints=False)
    try:
        defects = cv2.convexityDefects(contour, hull_idx)
    except cv2.error:  # self-intersecting contour: fit every point
        defects = None
    if defects is None:
        return None
    keep_hull = np.ones(total, dtype=bool)
    defects = defects.reshape(-1, 4)
    notches = defects[defects[:, 3] / 256.0 > hull_tolerance_px]
    for start, end, _, _ in notches:  # a notch: drop the arc inside it
        if start < end:
            keep_hull[start + 1 : end] = False
        else:
            keep_hull[start + 1 :] = False
            keep_hull[:end] = False
    return keep_hull
