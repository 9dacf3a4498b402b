"""Rerun logging of perception (optional: rerun is imported only when a log_* is called).

Entity tree (docs/perception.md)::

    world                          ViewCoordinates RIGHT_HAND_Z_UP (static)
    world/camera                   Transform3D camera_to_world (optical frame -> world)
    world/camera/image             Pinhole (K, resolution, camera_xyz = RDF)
    world/camera/image/rgb         Image
    world/camera/image/depth       EncodedDepthImage (16-bit PNG, millimetres)
    world/camera/image/mask        SegmentationImage (1 = detected ball blob)
    world/camera/image/centroid    Points2D (eq. 11 centroid, pixel centres at +0.5)
    world/camera/image/roi         Boxes2D (searched region)
    world/ball/measurement         Points3D (3D measurement)
    world/ball/estimate            Points3D + Arrows3D velocity
    world/ball/estimate/covariance Ellipsoids3D (1-sigma position ellipsoid)
    world/ball/truth               Points3D (ground truth, when known)

Time: ``rr.set_time("sim_time", duration=stamp_s)``, the simulation clock.
Computation lives elsewhere; these helpers only log.
"""

from __future__ import annotations

from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from perception.detector import Detection
from perception.frame import Frame
from perception.geometry import Measurement
from perception.tracker import BallEstimate

__all__ = [
    "TIMELINE",
    "covariance_ellipsoid",
    "log_detection",
    "log_estimate",
    "log_frame",
    "log_measurement",
    "log_truth",
    "log_world_axes",
    "set_time",
]

TIMELINE = "sim_time"
CAMERA = "world/camera"
IMAGE = "world/camera/image"
BALL = "world/ball"


def _rr() -> Any:
    import rerun as rr  # lazy: rerun is optional for perception

    return rr


def covariance_ellipsoid(
    covariance: NDArray[np.float64], n_sigma: float = 1.0
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Half sizes (3,) and rotation (3, 3) (columns = axes) of an n-sigma ellipsoid."""
    values, vectors = np.linalg.eigh(0.5 * (covariance + covariance.T))
    if np.linalg.det(vectors) < 0.0:
        vectors[:, 0] = -vectors[:, 0]
    return n_sigma * np.sqrt(np.maximum(values, 0.0)), vectors


def _quat_xyzw(rot: NDArray[np.float64]) -> list[float]:
    w = np.sqrt(max(0.0, 1.0 + rot[0, 0] + rot[1, 1] + rot[2, 2])) / 2.0
    x = np.sqrt(max(0.0, 1.0 + rot[0, 0] - rot[1, 1] - rot[2, 2])) / 2.0
    y = np.sqrt(max(0.0, 1.0 - rot[0, 0] + rot[1, 1] - rot[2, 2])) / 2.0
    z = np.sqrt(max(0.0, 1.0 - rot[0, 0] - rot[1, 1] + rot[2, 2])) / 2.0
    x = np.copysign(x, rot[2, 1] - rot[1, 2])
    y = np.copysign(y, rot[0, 2] - rot[2, 0])
    z = np.copysign(z, rot[1, 0] - rot[0, 1])
    return [float(x), float(y), float(z), float(w)]


#: JPEG quality of the logged colour frames (~40 kB instead of 0.9 MB per 640x480 frame).
JPEG_QUALITY = 85
#: Depth is logged as a lossless 16-bit PNG of whole millimetres (the Rerun viewer's
#: default unit for integer depth): 0 = invalid, as the sensor reports it.
DEPTH_UNITS_PER_M = 1000.0


def depth_png(depth_m: NDArray[np.floating]) -> bytes:
    """16-bit PNG of a depth image in metres, rounded to millimetres (0 = invalid:
    non-finite, non-positive or beyond 65.535 m)."""
    depth = np.asarray(depth_m, dtype=np.float64)
    valid = np.isfinite(depth) & (depth > 0.0) & (depth * DEPTH_UNITS_PER_M <= 65535.0)
    units = np.where(valid, np.rint(depth * DEPTH_UNITS_PER_M), 0.0).astype(np.uint16)
    ok, png = cv2.imencode(".png", units)
    if not ok:  # pragma: no cover - OpenCV encodes any uint16 single-channel image
        raise ValueError("depth image: OpenCV could not encode it as PNG")
    return png.tobytes()


def set_time(stamp_s: float, recording: Any = None) -> None:
    """Set the simulation-time timeline for the following logs."""
    _rr().set_time(TIMELINE, duration=stamp_s, recording=recording)


def log_world_axes(recording: Any = None) -> None:
    rr = _rr()
    rr.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True, recording=recording)


def log_frame(
    frame: Frame, images: bool = True, depth: bool | None = None, recording: Any = None
) -> None:
    """Camera pose, pinhole and (when `images`) the RGB image of one frame, JPEG
    compressed; the depth image (PNG) when `depth` (default: with the RGB image)."""
    rr = _rr()
    pose = frame.camera_to_world
    rr.log(CAMERA, rr.Transform3D(translation=pose[:3, 3], mat3x3=pose[:3, :3]),
           recording=recording)
    intr = frame.intrinsics
    rr.log(IMAGE, rr.Pinhole(image_from_camera=intr.matrix, resolution=[intr.width, intr.height],
                             camera_xyz=rr.ViewCoordinates.RDF), recording=recording)
    if images:
        # JPEG: ~40 kB instead of 0.9 MB per 640x480 frame (the ~1 MB-per-image trap)
        rr.log(f"{IMAGE}/rgb", rr.Image(frame.rgb).compress(jpeg_quality=JPEG_QUALITY),
               recording=recording)
    if images if depth is None else depth:
        rr.log(f"{IMAGE}/depth", rr.EncodedDepthImage(depth_png(frame.depth),
                                                      media_type=rr.components.MediaType.PNG),
               recording=recording)


def log_detection(detection: Detection | None, mask: bool = True, recording: Any = None) -> None:
    rr = _rr()
    if detection is None:
        rr.log(f"{IMAGE}/centroid", rr.Clear(recursive=False), recording=recording)
        return
    rr.log(f"{IMAGE}/centroid", rr.Points2D([detection.centroid_px], radii=4.0,
                                            colors=[[0, 255, 0]]), recording=recording)
    x0, y0, x1, y1 = detection.roi
    rr.log(f"{IMAGE}/roi", rr.Boxes2D(mins=[[x0, y0]], sizes=[[x1 - x0, y1 - y0]]),
           recording=recording)
    if mask:
        rr.log(f"{IMAGE}/mask", rr.SegmentationImage((detection.mask > 0).astype(np.uint8)),
               recording=recording)


def log_measurement(measurement: Measurement | None, recording: Any = None) -> None:
    rr = _rr()
    if measurement is not None:
        rr.log(f"{BALL}/measurement", rr.Points3D([measurement.position_world], radii=0.01,
                                                  colors=[[255, 255, 0]]), recording=recording)


def log_estimate(estimate: BallEstimate | None, recording: Any = None) -> None:
    """Estimated centre, velocity arrow and 1-sigma position ellipsoid."""
    rr = _rr()
    if estimate is None:
        for path in (f"{BALL}/estimate", f"{BALL}/estimate/velocity",
                     f"{BALL}/estimate/covariance"):  # flat clears: recursive is deprecated
            rr.log(path, rr.Clear(recursive=False), recording=recording)
        return
    rr.log(f"{BALL}/estimate", rr.Points3D([estimate.position], radii=0.015,
                                           colors=[[255, 120, 0]]), recording=recording)
    rr.log(f"{BALL}/estimate/velocity", rr.Arrows3D(origins=[estimate.position],
                                                    vectors=[0.1 * estimate.velocity]),
           recording=recording)
    half, rot = covariance_ellipsoid(estimate.covariance[:3, :3])
    rr.log(f"{BALL}/estimate/covariance", rr.Ellipsoids3D(
        centers=[estimate.position], half_sizes=[half], quaternions=[_quat_xyzw(rot)]),
        recording=recording)


def log_truth(position_world: NDArray[np.float64] | None, recording: Any = None) -> None:
    rr = _rr()
    if position_world is not None:
        rr.log(f"{BALL}/truth", rr.Points3D([position_world], radii=0.015, colors=[[0, 200, 255]]),
               recording=recording)
