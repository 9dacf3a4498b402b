"""Pixel <-> camera <-> world geometry and the ball's 3D measurement.

Paper 003 section III-A: "We then calculate the 3D position P of the object using a small
neighborhood of the corresponding C pixel [eq. 11] in the depth image". Readings taken here:
the neighbourhood statistic is the median of the valid depth pixels (0 and non-finite
ignored) inside the blob mask when given, in a window that grows until enough are valid;
the depth lies on the ball's surface, so the centre is one radius further along the ray;
the centroid of the projected disc is corrected for perspective (the image of a sphere is
an ellipse whose centre lies farther from the principal point than the centre's projection).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from perception.frame import Frame, Intrinsics, depth_sigma_m
from perception.outline import outline_points

__all__ = [
    "DepthWindowConfig",
    "Measurement",
    "MeasurementConfig",
    "backproject",
    "ball_measurement",
    "camera_points_to_pixels",
    "pixel_rays",
    "project_world_points",
    "robust_depth",
    "silhouette_measurement",
    "sphere_centre_direction",
    "transform_points",
    "world_to_camera",
]


def transform_points(transform: NDArray[np.float64], points: NDArray[np.float64]) -> NDArray:
    """Apply a 4x4 transform to (N, 3) or (3,) points."""
    pts = np.asarray(points, dtype=np.float64)
    return pts @ transform[:3, :3].T + transform[:3, 3]


def world_to_camera(camera_to_world: NDArray[np.float64]) -> NDArray[np.float64]:
    """Inverse of a rigid camera_to_world transform."""
    inv = np.eye(4)
    rot = camera_to_world[:3, :3]
    inv[:3, :3] = rot.T
    inv[:3, 3] = -rot.T @ camera_to_world[:3, 3]
    return inv


def pixel_rays(intrinsics: Intrinsics, uv: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rays (x, y, 1) in the optical frame through continuous pixel coordinates (N, 2) or (2,)."""
    uv = np.asarray(uv, dtype=np.float64)
    x = (uv[..., 0] - intrinsics.cx) / intrinsics.fx
    y = (uv[..., 1] - intrinsics.cy) / intrinsics.fy
    return np.stack([x, y, np.ones_like(x)], axis=-1)


def backproject(intrinsics: Intrinsics, uv: NDArray[np.float64], z_m: NDArray | float) -> NDArray:
    """Camera-frame points at depth z_m [m] (optical z) seen at pixel coordinates uv."""
    return pixel_rays(intrinsics, uv) * np.asarray(z_m, dtype=np.float64)[..., None]


def camera_points_to_pixels(
    intrinsics: Intrinsics, points_cam: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Continuous pixel coordinates (N, 2) and depths z (N,) of camera-frame points."""
    p = np.asarray(points_cam, dtype=np.float64)
    z = p[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = intrinsics.fx * p[..., 0] / z + intrinsics.cx
        v = intrinsics.fy * p[..., 1] / z + intrinsics.cy
    return np.stack([u, v], axis=-1), z


def project_world_points(
    intrinsics: Intrinsics, camera_to_world: NDArray[np.float64], points_world: NDArray
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Pixel coordinates and optical depth of world points (z <= 0: behind the camera)."""
    return camera_points_to_pixels(
        intrinsics, transform_points(world_to_camera(camera_to_world), points_world)
    )


@dataclass(frozen=True)
class DepthWindowConfig:
    """Median depth over a window around the centroid.

    half_window_px: initial half size (window 2 h + 1); max_half_window_px: largest one tried;
    min_valid: fewest valid pixels accepted.
    """

    half_window_px: int = 2
    max_half_window_px: int = 8
    min_valid: int = 5

    def __post_init__(self) -> None:
        if self.half_window_px < 0:
            raise ValueError(f"half_window_px={self.half_window_px}: allowed range is >= 0")
        if self.max_half_window_px < self.half_window_px:
            raise ValueError(
                f"max_half_window_px={self.max_half_window_px}: allowed range is "
                f">= half_window_px ({self.half_window_px})"
            )
        if self.min_valid < 1:
            raise ValueError(f"min_valid={self.min_valid}: allowed range is >= 1")


def robust_depth(
    depth: NDArray[np.float32],
    uv: NDArray[np.float64],
    config: DepthWindowConfig = DepthWindowConfig(),
    mask: NDArray[np.uint8] | None = None,
) -> tuple[float, int] | None:
    """Median of valid depth [m] around continuous pixel uv, and how many pixels it used.

    Valid: finite and > 0 (and inside ``mask`` where given). The window doubles from
    half_window_px up to max_half_window_px until min_valid pixels are valid; None if never.
    """
    h, w = depth.shape
    col = int(math.floor(uv[0]))
    row = int(math.floor(uv[1]))
    half = config.half_window_px
    while True:
        r0, r1 = max(row - half, 0), min(row + half + 1, h)
        c0, c1 = max(col - half, 0), min(col + half + 1, w)
        if r0 < r1 and c0 < c1:
            patch = depth[r0:r1, c0:c1]
            valid = np.isfinite(patch) & (patch > 0.0)
            if mask is not None:
                valid &= mask[r0:r1, c0:c1] > 0
            values = patch[valid]
            n = values.size
            if n >= config.min_valid:
                return _median(values), n
        if half >= config.max_half_window_px:
            return None
        half = min(max(2 * half, half + 1), config.max_half_window_px)


def _median(values: NDArray[np.floating]) -> float:
    """np.median of a small 1-D array without NaN, the same value (the middle element, or
    the mean of the two middle ones in the array's dtype, as np.mean computes it), without
    np.median's overhead (~10 us)."""
    s = np.sort(values)
    k = s.size // 2
    if s.size % 2:
        return float(s[k])
    return float((s[k - 1] + s[k]) / 2)


def _largest_eigenvalue_exceeds(cov: NDArray[np.float64], limit_sq: float,
                                 limit: float) -> bool:
    """Whether sqrt(largest eigenvalue of the symmetric cov) > limit, as
    ``math.sqrt(max(np.linalg.eigvalsh(cov))) > limit`` decides it, but without the
    eigendecomposition when the Frobenius norm (>= every |eigenvalue|) is clearly below
    limit^2 (the usual case: a relative margin of 1e-9 covers the rounding of both)."""
    if math.sqrt(float(np.add.reduce(cov * cov, axis=None))) < limit_sq * (1.0 - 1e-9):
        return False
    return math.sqrt(float(np.max(np.linalg.eigvalsh(cov)))) > limit


def _norm3(v: NDArray[np.float64]) -> float:
    """np.linalg.norm of a 1-D float64 vector, the same value (it is sqrt(v.dot(v)))."""
    return math.sqrt(v.dot(v))


def sphere_centre_direction(
    intrinsics: Intrinsics, centroid_uv: NDArray[np.float64], centre_range_m: float,
    radius_m: float, iterations: int = 3,
) -> NDArray[np.float64]:
    """Unit ray (optical frame) to a sphere's centre from the centroid of its image.

    A sphere at angle theta off the optical axis with angular radius alpha
    (sin alpha = r / D) images to an ellipse spanning tan(theta -+ alpha) along the radial
    direction, so its centroid sits at (tan(theta + alpha) + tan(theta - alpha)) / 2
    (normalised image coordinates), not at tan(theta). Solved for theta by Newton steps.
    """
    return _centre_direction(pixel_rays(intrinsics, centroid_uv), centre_range_m, radius_m,
                             iterations)


def _centre_direction(ray: NDArray[np.float64], centre_range_m: float, radius_m: float,
                      iterations: int = 3) -> NDArray[np.float64]:
    """``sphere_centre_direction`` from the centroid's ray (x, y, 1)."""
    rho_c = math.hypot(ray[0], ray[1])
    if rho_c < 1e-12 or centre_range_m <= radius_m:
        return ray / _norm3(ray)
    alpha = math.asin(radius_m / centre_range_m)
    theta = math.atan(rho_c)
    for _ in range(iterations):
        g = 0.5 * (math.tan(theta + alpha) + math.tan(theta - alpha)) - rho_c
        dg = 0.5 / math.cos(theta + alpha) ** 2 + 0.5 / math.cos(theta - alpha) ** 2
        theta -= g / dg
    rho = math.tan(theta)
    centre_ray = np.array([ray[0] * rho / rho_c, ray[1] * rho / rho_c, 1.0])
    return centre_ray / _norm3(centre_ray)


@dataclass(frozen=True)
class MeasurementConfig:
    """How a detection becomes a 3D measurement.

    ball_radius_m: ball radius [m]; pixel_sigma_px: centroid noise [px]; depth_sigma_floor_m:
    smallest range sigma used [m] (quantisation, surface curvature inside the window);
    perspective_correction: correct the centroid for the sphere's perspective ellipse.
    """

    ball_radius_m: float = 0.1
    pixel_sigma_px: float = 0.5
    depth_sigma_floor_m: float = 0.0005
    perspective_correction: bool = True
    window: DepthWindowConfig = DepthWindowConfig()

    def __post_init__(self) -> None:
        if not (0.0 < self.ball_radius_m < 2.0):
            raise ValueError(f"ball_radius_m={self.ball_radius_m}: allowed range is (0, 2) m")
        if not (0.0 < self.pixel_sigma_px < 100.0):
            raise ValueError(f"pixel_sigma_px={self.pixel_sigma_px}: allowed range is (0, 100)")
        if not (0.0 <= self.depth_sigma_floor_m < 1.0):
            raise ValueError(
                f"depth_sigma_floor_m={self.depth_sigma_floor_m}: allowed range is [0, 1) m"
            )


@dataclass(frozen=True, eq=False)
class Measurement:
    """A 3D ball-centre measurement in the world frame.

    position_world: (3,) [m]; covariance_world: (3, 3) [m^2], long along the viewing ray;
    surface_depth_m: median depth used [m]; n_depth_pixels: pixels in the median;
    stamp_s: frame stamp [s].
    """

    position_world: NDArray[np.float64]
    covariance_world: NDArray[np.float64]
    surface_depth_m: float
    n_depth_pixels: int
    stamp_s: float


def ball_measurement(
    frame: Frame,
    centroid_uv: NDArray[np.float64],
    config: MeasurementConfig = MeasurementConfig(),
    mask: NDArray[np.uint8] | None = None,
) -> Measurement | None:
    """Ball centre in the world from a centroid (eq. 11) and the depth around it; None if no
    valid depth (e.g. inside the sensor's minimum range)."""
    found = robust_depth(frame.depth, centroid_uv, config.window, mask)
    if found is None:
        # The blob mask can miss the depth pixels near the rim: retry without it.
        if mask is None:
            return None
        found = robust_depth(frame.depth, centroid_uv, config.window, None)
        if found is None:
            return None
    z, n = found
    intr = frame.intrinsics
    # pixel_rays for one point, as plain floats (the same IEEE operations)
    ray = np.array([(float(centroid_uv[0]) - intr.cx) / intr.fx,
                    (float(centroid_uv[1]) - intr.cy) / intr.fy, 1.0])
    ray_norm = _norm3(ray)
    surface_range = z * ray_norm
    centre_range = surface_range + config.ball_radius_m
    if config.perspective_correction:
        direction = _centre_direction(ray, centre_range, config.ball_radius_m)
    else:
        direction = ray / ray_norm
    centre_cam = direction * centre_range
    # Covariance: range noise from the depth model (median of n samples: 1.2533 sigma/sqrt n),
    # lateral noise from the centroid's pixel noise.
    sigma_range = max(
        float(depth_sigma_m(z)) * 1.2533 / math.sqrt(n) * ray_norm,
        config.depth_sigma_floor_m,
    )
    sigma_lat = centre_range * config.pixel_sigma_px / math.sqrt(intr.fx * intr.fy)
    # sigma_lat^2 across the unit ray e, sigma_range^2 along it: s_l^2 I + (s_r^2 - s_l^2) e e^T
    # (the outer product scaled, then s_l^2 added on the diagonal: the same sums)
    e3 = direction
    cov_cam = np.multiply.outer(e3, e3)
    cov_cam *= sigma_range**2 - sigma_lat**2
    cov_cam.flat[::4] += sigma_lat**2
    rot = frame.camera_to_world[:3, :3]
    return Measurement(
        position_world=transform_points(frame.camera_to_world, centre_cam),
        covariance_world=rot @ cov_cam @ rot.T,
        surface_depth_m=z,
        n_depth_pixels=n,
        stamp_s=frame.stamp_s,
    )


def silhouette_measurement(
    frame: Frame,
    mask: NDArray[np.uint8],
    config: MeasurementConfig = MeasurementConfig(),
    border_px: int = 2,
    min_points: int = 40,
    min_visible_fraction: float = 0.4,
    range_sigma_fraction: float = 0.0,
    max_sigma_fraction: float = 0.03,
    hull_tolerance_px: float | None = 1.0,
    bbox: tuple[int, int, int, int] | None = None,
) -> Measurement | None:
    """Ball centre from the outline of its image alone (no depth): the sphere's silhouette
    is a cone of rays at angle alpha around the centre ray c, r_i . c = cos(alpha), with
    sin(alpha) = r / D. Linear least squares for w = c / cos(alpha) over the outline rays
    (r_i . w = 1) gives the centre direction and the range D = r / sin(alpha) exactly
    under perspective, also for an outline cut by the image border (points within
    border_px of it are left out).

    For a ball inside the sensor's minimum range (no valid depth) or partly out of view.
    Covariance from the fit's residuals (floored at config.pixel_sigma_px) and the
    geometry of the visible arc, with neighbouring outline points counted as one in four
    (they are correlated by the mask's clean-up). None when fewer than min_points outline
    points are usable or they span less than min_visible_fraction of the outline.
    range_sigma_fraction: a floor on the range sigma as a fraction of the range, for
    outline biases the fit cannot see (a tessellated, antialiased render draws the ball's
    edge 1-3 px inside the true silhouette: docs/perception.md). max_sigma_fraction: a fit
    whose own largest position sigma exceeds this fraction of the range (a short arc of a
    ball mostly out of view) gives None. hull_tolerance_px: only outline points within this
    distance of the outline's convex hull are fitted (a sphere's image is convex: points
    inside the hull are a notch cut by something thin in front of the ball, such as the
    pendulum's rod, which put rendered fits 2.3 % too far); None fits every point.
    bbox: (x, y, w, h) of the mask's pixels when known (``Detection.bbox``), which saves
    scanning the whole mask for it.
    """
    h, w = mask.shape
    outline = outline_points(mask, hull_tolerance_px, bbox)
    if outline is None:
        return None
    pts, total = outline
    keep = ((pts[:, 0] >= border_px) & (pts[:, 0] < w - border_px)
            & (pts[:, 1] >= border_px) & (pts[:, 1] < h - border_px))
    pts = pts[keep]
    if len(pts) < min_points or len(pts) < min_visible_fraction * total:
        return None
    intr = frame.intrinsics
    rays = _outline_rays(intr, pts)
    wv, *_ = np.linalg.lstsq(rays, np.ones(len(pts)), rcond=None)
    norm_w = _norm3(wv)
    if not (norm_w > 1.0):
        return None
    cos_a = 1.0 / norm_w
    sin_a = math.sqrt(1.0 - cos_a * cos_a)
    r = config.ball_radius_m
    centre_range = r / sin_a
    centre_cam = wv / norm_w * centre_range
    # covariance of w from the residuals, then of the centre by a numerical Jacobian
    f = math.sqrt(intr.fx * intr.fy)
    cov_w = _cone_fit_covariance(rays, wv, cos_a, config.pixel_sigma_px / f)
    if cov_w is None:
        return None
    jac = _cone_centre_jacobian(wv, norm_w, r)
    cov_cam = jac @ cov_w @ jac.T
    if _largest_eigenvalue_exceeds(cov_cam, (max_sigma_fraction * centre_range) ** 2,
                                   max_sigma_fraction * centre_range):
        return None
    if range_sigma_fraction > 0.0:
        cov_cam = _floor_range_sigma(cov_cam, centre_cam / centre_range,
                                     range_sigma_fraction * centre_range)
    rot = frame.camera_to_world[:3, :3]
    surface_z = float(centre_cam[2] - r)
    return Measurement(
        position_world=transform_points(frame.camera_to_world, centre_cam),
        covariance_world=rot @ cov_cam @ rot.T,
        surface_depth_m=surface_z,
        n_depth_pixels=0,
        stamp_s=frame.stamp_s,
    )


def _floor_range_sigma(cov_cam: NDArray[np.float64], e3: NDArray[np.float64],
                       min_sigma_m: float) -> NDArray[np.float64]:
    """cov_cam with its variance along the unit ray e3 raised to min_sigma_m^2 where it is
    smaller."""
    var_r = float(e3 @ cov_cam @ e3)
    floor = min_sigma_m**2
    if var_r < floor:
        cov_cam = cov_cam + (floor - var_r) * np.outer(e3, e3)
    return cov_cam


def _outline_rays(intr: Intrinsics, pts: NDArray[np.float64]) -> NDArray[np.float64]:
    """(N, 3) unit rays (optical frame) through the ball's edge at outline points pts."""
    # (np.mean, np.linalg.norm(axis=1) and pixel_rays spelled out as the same ufunc
    # calls, without their per-call overhead)
    npts = len(pts)
    centre_px = np.add.reduce(pts, axis=0) / npts
    # contour pixels are inside the blob: its edge lies half a pixel further out
    out = pts + 0.5 - centre_px
    out /= np.maximum(np.sqrt(np.add.reduce(out * out, axis=1, keepdims=True)), 1e-9)
    uv = pts + 0.5 + 0.5 * out
    rays = np.ones((npts, 3))
    rays[:, 0] = (uv[:, 0] - intr.cx) / intr.fx
    rays[:, 1] = (uv[:, 1] - intr.cy) / intr.fy
    rays /= np.sqrt(np.add.reduce(rays * rays, axis=1, keepdims=True))
    return rays


def _cone_fit_covariance(rays: NDArray[np.float64], wv: NDArray[np.float64], cos_a: float,
                         min_sigma_rad: float) -> NDArray[np.float64] | None:
    """(3, 3) covariance of the cone fit w (rays . w = 1) from its residuals, their
    angular sigma floored at min_sigma_rad, neighbouring outline points counted as one in
    four; None when the rays do not determine w."""
    npts = len(rays)
    resid = rays @ wv - 1.0
    resid -= np.add.reduce(resid) / npts
    resid *= resid
    std = math.sqrt(np.add.reduce(resid) / npts)  # np.std
    sigma_ang = max(std * cos_a, min_sigma_rad)  # [rad]
    n_eff = max(npts / 4.0, 4.0)
    ata = rays.T @ rays * (n_eff / npts)
    try:
        return (sigma_ang / cos_a) ** 2 * np.linalg.inv(ata)
    except np.linalg.LinAlgError:
        return None


def _cone_centre_jacobian(wv: NDArray[np.float64], norm_w: float,
                          radius_m: float) -> NDArray[np.float64]:
    """(3, 3) Jacobian of the ball centre w / |w| * r / sin(alpha) (cos(alpha) = 1 / |w|)
    with respect to w, by central differences."""

    def centre_of(wx: NDArray[np.float64]) -> NDArray[np.float64]:
        nw = _norm3(wx)
        sa = math.sqrt(max(1.0 - 1.0 / (nw * nw), 1e-12))
        return wx / nw * (radius_m / sa)

    jac = np.empty((3, 3))
    h = 1e-6 * norm_w
    for i in range(3):
        step = np.zeros(3)
        step[i] = h
        jac[:, i] = (centre_of(wv + step) - centre_of(wv - step)) / (2 * h)
    return jac
