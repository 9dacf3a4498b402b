"""A render-free synthetic RGB-D camera: coloured balls over a textured wall and floor.

Every pixel is ray-traced exactly: the ball is the true perspective image of a sphere with
per-pixel depth from the ray-sphere intersection, so tests can compare perception against
analytic truth. Depth noise follows the Nguyen (2012) model, valid 0.4-3.5 m (0 outside),
as the ASUS Xtion PRO Live of paper 003 section III. No MuJoCo involved.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from perception.frame import DEPTH_MAX_M, DEPTH_MIN_M, Frame, FrameSource, Intrinsics, depth_sigma_m
from perception.geometry import pixel_rays, world_to_camera

__all__ = [
    "BALL_RGB_ORANGE",
    "PendulumTrajectory",
    "SceneConfig",
    "SyntheticBall",
    "SyntheticFrameSource",
    "look_at",
]

BALL_RGB_ORANGE: tuple[int, int, int] = (230, 90, 20)
"""Default ball colour; the simulator uses rgba 0.9 0.35 0.08 1."""

PositionFn = Callable[[float], NDArray[np.float64] | None]
PoseFn = Callable[[float], NDArray[np.float64]]


def look_at(
    eye: Sequence[float], target: Sequence[float], up: Sequence[float] = (0.0, 0.0, 1.0)
) -> NDArray[np.float64]:
    """camera_to_world of an optical-frame camera (x right, y down, z forward) at eye."""
    eye_a = np.asarray(eye, dtype=np.float64)
    z = np.asarray(target, dtype=np.float64) - eye_a
    z /= np.linalg.norm(z)
    x = np.cross(z, np.asarray(up, dtype=np.float64))
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x, y, z])
    pose[:3, 3] = eye_a
    return pose


@dataclass(frozen=True)
class SyntheticBall:
    """A sphere: position(t) -> world centre [m] (None: absent), radius [m], RGB colour."""

    position: PositionFn
    radius_m: float = 0.1
    rgb: tuple[int, int, int] = BALL_RGB_ORANGE

    def __post_init__(self) -> None:
        if not (0.0 < self.radius_m < 2.0):
            raise ValueError(f"radius_m={self.radius_m}: allowed range is (0, 2) m")
        if len(self.rgb) != 3 or not all(0 <= c <= 255 for c in self.rgb):
            raise ValueError(f"rgb={self.rgb}: must be three integers in [0, 255]")


@dataclass(frozen=True)
class SceneConfig:
    """Static scene and sensor model.

    wall_x_m: a textured wall at x = wall_x_m facing the camera [m]; floor_z_m: floor
    height [m]; depth_noise: apply sigma_z(z) of the Nguyen model; rgb_noise_sigma: RGB
    noise per channel [levels]; seed: numpy Generator seed. depth_holes: pixel rectangles
    (x0, y0, x1, y1) where the depth reads 0 (a real sensor's holes: shiny or dark
    surfaces, the projector's shadow); depth_dropout: fraction of further pixels, drawn
    anew each frame, whose depth reads 0.
    """

    intrinsics: Intrinsics = field(default_factory=lambda: Intrinsics.from_fov(640, 480, 45.0))
    wall_x_m: float = 3.0
    floor_z_m: float = 0.0
    depth_noise: bool = True
    rgb_noise_sigma: float = 2.0
    seed: int = 0
    depth_holes: tuple[tuple[int, int, int, int], ...] = ()
    depth_dropout: float = 0.0

    def __post_init__(self) -> None:
        if not (0.0 <= self.depth_dropout < 1.0):
            raise ValueError(f"depth_dropout={self.depth_dropout}: allowed range is [0, 1)")
        for hole in self.depth_holes:
            if len(hole) != 4 or hole[0] >= hole[2] or hole[1] >= hole[3]:
                raise ValueError(f"depth_holes: {hole} is not (x0, y0, x1, y1), x0 < x1, y0 < y1")
        if not (0.0 <= self.rgb_noise_sigma <= 50.0):
            raise ValueError(f"rgb_noise_sigma={self.rgb_noise_sigma}: allowed range is [0, 50]")
        if not math.isfinite(self.wall_x_m):
            raise ValueError(f"wall_x_m={self.wall_x_m}: must be finite")


def _texture(a: NDArray, b: NDArray, square_m: float) -> NDArray[np.float64]:
    """Checker (0/1) times a smooth pattern, in world coordinates a, b of a plane."""
    checker = (np.floor(a / square_m) + np.floor(b / square_m)) % 2.0
    return 0.6 * checker + 0.4 * (0.5 + 0.5 * np.sin(7.0 * a) * np.cos(5.0 * b))


class SyntheticFrameSource(FrameSource):
    """Frames of balls moving in front of a wall (greys/blues) and a floor.

    stamps_s: capture stamps [s] (irregular and dropped frames allowed, increasing);
    ball: the tracked ball (None: empty scene); distractors: other spheres;
    camera_to_world: a fixed (4, 4) pose or a callable t -> pose (ego-motion);
    illumination: callable t -> global RGB gain (1 = nominal).
    """

    def __init__(
        self,
        stamps_s: Sequence[float],
        ball: SyntheticBall | None,
        camera_to_world: NDArray[np.float64] | PoseFn,
        config: SceneConfig = SceneConfig(),
        distractors: Sequence[SyntheticBall] = (),
        illumination: Callable[[float], float] | None = None,
    ) -> None:
        stamps = np.asarray(stamps_s, dtype=np.float64)
        if stamps.ndim != 1 or np.any(np.diff(stamps) <= 0.0):
            raise ValueError("stamps_s must be a 1-D strictly increasing sequence")
        self._stamps = stamps
        self.ball = ball
        self._pose = camera_to_world
        self.config = config
        self.distractors = tuple(distractors)
        self._illumination = illumination
        self._rng = np.random.default_rng(config.seed)
        self._bg_key: bytes | None = None
        self._bg: tuple[NDArray, NDArray] | None = None
        intr = config.intrinsics
        us, vs = np.meshgrid(np.arange(intr.width) + 0.5, np.arange(intr.height) + 0.5)
        self._rays = pixel_rays(intr, np.stack([us, vs], axis=-1))  # (H, W, 3), z = 1

    @property
    def intrinsics(self) -> Intrinsics:
        return self.config.intrinsics

    @property
    def stamps_s(self) -> NDArray[np.float64]:
        return self._stamps.copy()

    def camera_pose(self, t: float) -> NDArray[np.float64]:
        pose = self._pose(t) if callable(self._pose) else self._pose
        return np.asarray(pose, dtype=np.float64)

    def ball_position(self, t: float) -> NDArray[np.float64] | None:
        """True ball centre [m] at time t (None without a ball)."""
        if self.ball is None:
            return None
        p = self.ball.position(t)
        return None if p is None else np.asarray(p, dtype=np.float64)

    def _background(self, pose: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
        key = pose.tobytes()
        if key == self._bg_key and self._bg is not None:
            return self._bg
        cfg = self.config
        dirs = self._rays @ pose[:3, :3].T  # world directions, scaled so optical z = 1
        o = pose[:3, 3]
        with np.errstate(divide="ignore", invalid="ignore"):
            t_wall = np.where(dirs[..., 0] > 1e-9, (cfg.wall_x_m - o[0]) / dirs[..., 0], np.inf)
            t_floor = np.where(dirs[..., 2] < -1e-9, (cfg.floor_z_m - o[2]) / dirs[..., 2], np.inf)
        t_wall = np.where(t_wall > 0.0, t_wall, np.inf)
        t_floor = np.where(t_floor > 0.0, t_floor, np.inf)
        depth = np.minimum(t_wall, t_floor)
        hit = o + dirs * np.where(np.isfinite(depth), depth, 0.0)[..., None]
        rgb = np.full(depth.shape + (3,), 150.0)
        wall = np.isfinite(t_wall) & (t_wall <= t_floor)
        floor = np.isfinite(t_floor) & (t_floor < t_wall)
        tw = _texture(hit[..., 1], hit[..., 2], 0.25)
        tf = _texture(hit[..., 0], hit[..., 1], 0.5)
        wall_rgb = np.array([90.0, 110.0, 150.0])[None, None] + 70.0 * tw[..., None]
        floor_rgb = np.array([95.0, 95.0, 100.0])[None, None] + 60.0 * tf[..., None]
        rgb[wall] = wall_rgb[wall]
        rgb[floor] = floor_rgb[floor]
        self._bg_key, self._bg = key, (rgb, depth)
        return rgb, depth

    def _draw_ball(
        self, ball: SyntheticBall, centre_world: NDArray, pose: NDArray, rgb: NDArray, z: NDArray
    ) -> None:
        intr = self.config.intrinsics
        w2c = world_to_camera(pose)
        c = w2c[:3, :3] @ centre_world + w2c[:3, 3]
        r = ball.radius_m
        if c[2] <= r * 1.01:
            return
        corners = c + r * np.array(
            [[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=np.float64
        )
        u = intr.fx * corners[:, 0] / corners[:, 2] + intr.cx
        v = intr.fy * corners[:, 1] / corners[:, 2] + intr.cy
        c0, c1 = max(int(np.floor(u.min())), 0), min(int(np.ceil(u.max())) + 1, intr.width)
        r0, r1 = max(int(np.floor(v.min())), 0), min(int(np.ceil(v.max())) + 1, intr.height)
        if c0 >= c1 or r0 >= r1:
            return
        d = self._rays[r0:r1, c0:c1]
        a = np.einsum("ijk,ijk->ij", d, d)
        b = d @ c
        disc = b * b - a * (c @ c - r * r)
        hit = disc >= 0.0
        t = np.where(hit, (b - np.sqrt(np.maximum(disc, 0.0))) / a, np.inf)
        closer = hit & (t < z[r0:r1, c0:c1])
        if not np.any(closer):
            return
        normal = (d * np.where(hit, t, 0.0)[..., None] - c) / r
        light_world = np.array([-0.4, 0.3, 1.0]) / np.linalg.norm([-0.4, 0.3, 1.0])
        light = w2c[:3, :3] @ light_world
        shade = 0.6 + 0.4 * np.clip(normal @ light, 0.0, 1.0)
        colour = shade[..., None] * np.asarray(ball.rgb, dtype=np.float64)
        z[r0:r1, c0:c1][closer] = t[closer]
        rgb[r0:r1, c0:c1][closer] = colour[closer]

    def render(self, t: float) -> Frame:
        """The frame at time t (draws noise from this source's Generator)."""
        cfg = self.config
        pose = self.camera_pose(t)
        bg_rgb, bg_depth = self._background(pose)
        rgb = bg_rgb.copy()
        z = bg_depth.copy()
        for obj in (self.ball, *self.distractors):
            if obj is None:
                continue
            p = obj.position(t)
            if p is not None:
                self._draw_ball(obj, np.asarray(p, dtype=np.float64), pose, rgb, z)
        if cfg.depth_noise:
            finite = np.isfinite(z)
            z = np.where(
                finite, z + depth_sigma_m(np.where(finite, z, 1.0)) * self._rng.standard_normal(
                    z.shape), z
            )
        valid = np.isfinite(z) & (z >= DEPTH_MIN_M) & (z <= DEPTH_MAX_M)
        for x0, y0, x1, y1 in cfg.depth_holes:
            valid[y0:y1, x0:x1] = False
        if cfg.depth_dropout > 0.0:
            valid &= self._rng.random(z.shape) >= cfg.depth_dropout
        depth = np.where(valid, z, 0.0).astype(np.float32)
        if self._illumination is not None:
            rgb *= float(self._illumination(t))
        if cfg.rgb_noise_sigma > 0.0:
            rgb += cfg.rgb_noise_sigma * self._rng.standard_normal(rgb.shape)
        img = np.clip(np.rint(rgb), 0, 255).astype(np.uint8)
        return Frame(rgb=img, depth=depth, stamp_s=t, intrinsics=cfg.intrinsics,
                     camera_to_world=pose)

    def frames(self) -> Iterator[Frame]:
        for t in self._stamps:
            yield self.render(float(t))


class PendulumTrajectory:
    """A ball on a rigid massless rod swinging in the x-z plane from rest (exact, RK4).

    pivot_world: pivot [m]; rod_m: rod length [m]; drop_height_m: release height above the
    bottom [m]; the ball is released at release_s on the +x side and held still before.
    """

    def __init__(
        self, pivot_world: Sequence[float], rod_m: float, drop_height_m: float,
        release_s: float = 0.0, g: float = 9.81, duration_s: float = 2.0, dt_s: float = 2.5e-4,
    ) -> None:
        if not (0.0 < drop_height_m < rod_m):
            raise ValueError(f"drop_height_m={drop_height_m}: allowed range is (0, rod_m={rod_m})")
        self.pivot = np.asarray(pivot_world, dtype=np.float64)
        self.rod_m = rod_m
        self.release_s = release_s
        theta0 = math.acos(1.0 - drop_height_m / rod_m)
        n = int(duration_s / dt_s) + 1
        th = np.empty(n)
        om = np.empty(n)
        th[0], om[0] = theta0, 0.0
        k = g / rod_m

        def f(x: NDArray) -> NDArray:
            return np.array([x[1], -k * math.sin(x[0])])

        state = np.array([theta0, 0.0])
        for i in range(1, n):
            k1 = f(state)
            k2 = f(state + 0.5 * dt_s * k1)
            k3 = f(state + 0.5 * dt_s * k2)
            k4 = f(state + dt_s * k3)
            state = state + dt_s / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            th[i], om[i] = state
        self._t = release_s + dt_s * np.arange(n)
        self._theta = th
        self._omega = om
        cross = int(np.argmax(th <= 0.0))
        # linear interpolation of the zero crossing of theta (the bottom of the swing)
        t0, t1 = self._t[cross - 1], self._t[cross]
        self.bottom_time_s = float(t0 + (t1 - t0) * th[cross - 1] / (th[cross - 1] - th[cross]))
        self.impact_speed_mps = math.sqrt(2.0 * g * drop_height_m)

    def _angle(self, t: float) -> tuple[float, float]:
        tt = min(max(t, self.release_s), self._t[-1])
        return float(np.interp(tt, self._t, self._theta)), (
            float(np.interp(tt, self._t, self._omega)) if t >= self.release_s else 0.0
        )

    def position(self, t: float) -> NDArray[np.float64]:
        th, _ = self._angle(t)
        return self.pivot + self.rod_m * np.array([math.sin(th), 0.0, -math.cos(th)])

    def velocity(self, t: float) -> NDArray[np.float64]:
        th, om = self._angle(t)
        return self.rod_m * om * np.array([math.cos(th), 0.0, math.sin(th)])

    def __call__(self, t: float) -> NDArray[np.float64]:
        return self.position(t)
