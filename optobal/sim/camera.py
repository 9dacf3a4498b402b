"""Off-screen RGB-D camera: one render pass, both the colour and the depth buffer read back.

MuJoCo renders with reversed Z into a float depth buffer (``mjDEPTH_ZEROFAR``); the
metric depth (distance to the camera plane, as an RGB-D sensor reports it) is recovered
from the projection's near and far planes (``znear``/``zfar`` are fractions of
``model.stat.extent``). Depth outside the sensor's valid range reads 0, as on a real
sensor, and background at the far plane falls outside it.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from optobal.errors import ConfigError
from optobal.sim.gl import gl_context
from perception.frame import DEPTH_MAX_M, DEPTH_MIN_M, Frame, Intrinsics

#: The projection's near plane at most this far [m]. MuJoCo puts it at
#: ``vis.map.znear`` x ``stat.extent``, and a scene whose parked pendulum sits 50 m away
#: (`optobal.sim.scene.BALL_PARK_M`) has an extent of ~100 m: a 1 m near plane, which
#: clips a ball about to hit. 0.05 m is well inside the sensor's 0.4 m minimum range; a
#: scene whose near plane is already closer (the humanoid's, 0.015 m) is left as it is.
NEAR_PLANE_MAX_M = 0.05
#: Noise pool size in frames of draws (see `RGBDCamera._noise_window`).
NOISE_POOL_FRAMES = 4
# MuJoCo camera frame (x right, y up, looking along -z) -> OpenCV optical frame
# (x right, y down, looking along +z).
_MJ_TO_OPTICAL = np.diag([1.0, -1.0, -1.0])


@dataclass(frozen=True)
class CameraNoise:
    """Sensor noise. depth: apply sigma_z = 0.0012 + 0.0019 (z - 0.4)^2 m (Nguyen 2012);
    rgb_sigma: standard deviation of additive Gaussian RGB noise [intensity levels 0-255]."""

    depth: bool = True
    rgb_sigma: float = 2.0

    def __post_init__(self) -> None:
        if not (0.0 <= self.rgb_sigma <= 50.0):
            raise ConfigError(f"CameraNoise.rgb_sigma={self.rgb_sigma!r}: allowed range [0, 50]")


def metric_depth(buffer: NDArray[np.float32], znear_m: float, zfar_m: float) -> NDArray[np.float32]:
    """Metric depth [m] from MuJoCo's reversed-Z depth buffer of a perspective camera.

    Mirrors ``mujoco.Renderer``: with c = -(f + n)/(f - n), d = -2 f n/(f - n), reversed Z
    gives c' = -c/2 - 1/2, d' = -d/2, and z = d' / (buffer + c').
    """
    far = np.float32(zfar_m)
    near = np.float32(znear_m)
    c_coef = -(far + near) / (far - near)
    d_coef = -(np.float32(2) * far * near) / (far - near)
    c_coef = np.float32(-0.5) * c_coef - np.float32(0.5)
    d_coef = np.float32(-0.5) * d_coef
    return (d_coef / (buffer.astype(np.float64) + c_coef)).astype(np.float32)


class RGBDCamera:
    """Renders a model camera to `perception.Frame`s (OpenCV optical-frame pose, metres).

    shadows / reflections are off by default: in software GL shadows cost ~10x render time.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        camera: str,
        *,
        noise: CameraNoise | None = None,
        rng: np.random.Generator | None = None,
        shadows: bool = False,
        reflections: bool = False,
    ) -> None:
        cam_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if cam_id < 0:
            names = [model.camera(i).name for i in range(model.ncam)]
            raise ConfigError(f"camera {camera!r} not in the model; cameras: {names}")
        width, height = (int(v) for v in model.cam_resolution[cam_id])
        if width > model.vis.global_.offwidth or height > model.vis.global_.offheight:
            raise ConfigError(
                f"camera {camera!r} is {width}x{height} but the off-screen buffer is "
                f"{model.vis.global_.offwidth}x{model.vis.global_.offheight}: raise "
                "<visual><global offwidth offheight> in the scene"
            )
        if noise is not None and rng is None:
            raise ConfigError("RGBDCamera: noise needs an rng (numpy Generator)")
        self._model = model
        self._cam_id = cam_id
        self.intrinsics = Intrinsics.from_fov(width, height, float(model.cam_fovy[cam_id]))
        self._noise = noise
        self._rng = rng
        self._pools: dict[str, NDArray] = {}
        self._ctx = gl_context(width, height)
        self._scene = mujoco.MjvScene(model, maxgeom=2000)
        self._option = mujoco.MjvOption()
        self._mjcam = mujoco.MjvCamera()
        self._mjcam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._mjcam.fixedcamid = cam_id
        self._context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self._context.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = shadows
        self._scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = reflections
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._rgb = np.empty((height, width, 3), dtype=np.uint8)
        self._depth = np.empty((height, width), dtype=np.float32)
        extent = model.stat.extent
        if model.vis.map.znear * extent > NEAR_PLANE_MAX_M:  # mjv_updateScene reads it
            model.vis.map.znear = NEAR_PLANE_MAX_M / extent
        self._znear = float(model.vis.map.znear * extent)
        self._zfar = float(model.vis.map.zfar * extent)

    def pose(self, data: mujoco.MjData) -> NDArray[np.float64]:
        """Camera-to-world transform (4, 4) of the OpenCV optical frame."""
        pose = np.eye(4)
        pose[:3, :3] = data.cam_xmat[self._cam_id].reshape(3, 3) @ _MJ_TO_OPTICAL
        pose[:3, 3] = data.cam_xpos[self._cam_id]
        return pose

    def _draw(self, data: mujoco.MjData) -> None:
        self._ctx.make_current()
        mujoco.mjv_updateScene(
            self._model,
            data,
            self._option,
            None,
            self._mjcam,
            mujoco.mjtCatBit.mjCAT_ALL,
            self._scene,
        )
        mujoco.mjr_render(self._rect, self._scene, self._context)

    def render(self, data: mujoco.MjData, *, single_pass: bool = True) -> Frame:
        """Render one frame at ``data.time``.

        single_pass: read RGB and depth from the same render (the default); False renders
        twice, once per buffer, as ``mujoco.Renderer`` does (kept for the benchmark).
        """
        self._draw(data)
        if single_pass:
            mujoco.mjr_readPixels(self._rgb, self._depth, self._rect, self._context)
        else:
            mujoco.mjr_readPixels(self._rgb, None, self._rect, self._context)
            self._draw(data)
            mujoco.mjr_readPixels(None, self._depth, self._rect, self._context)
        rgb = np.flipud(self._rgb).copy()
        depth = metric_depth(np.flipud(self._depth), self._znear, self._zfar)
        if self._noise is not None:
            rgb, depth = self._add_noise(rgb, depth)
        depth[(depth < DEPTH_MIN_M) | (depth > DEPTH_MAX_M)] = 0.0
        return Frame(
            rgb=rgb,
            depth=depth,
            stamp_s=float(data.time),
            intrinsics=self.intrinsics,
            camera_to_world=self.pose(data),
        )

    def _noise_window(self, kind: str, shape: tuple[int, ...], make) -> NDArray:
        """Noise of `shape` as a window at a seeded random offset into a pool of
        NOISE_POOL_FRAMES frames of draws (made once per camera). Drawing 1.2 M normals a
        frame costs ~12 ms, a window ~0.1 ms; a pixel sees a different, effectively
        independent pool element each frame."""
        n = int(np.prod(shape))
        pool = self._pools.get(kind)
        if pool is None:
            pool = make(NOISE_POOL_FRAMES * n)
            self._pools[kind] = pool
        start = int(self._rng.integers(0, pool.size - n))
        return pool[start : start + n].reshape(shape)

    def _add_noise(
        self, rgb: NDArray[np.uint8], depth: NDArray[np.float32]
    ) -> tuple[NDArray[np.uint8], NDArray[np.float32]]:
        assert self._noise is not None and self._rng is not None
        rng = self._rng
        if self._noise.depth:
            z = np.clip(depth, np.float32(DEPTH_MIN_M), np.float32(DEPTH_MAX_M)) - np.float32(0.4)
            sigma = np.float32(0.0012) + np.float32(0.0019) * z * z  # depth_sigma_m, float32
            unit = self._noise_window(
                "depth", depth.shape, lambda k: rng.standard_normal(k, dtype=np.float32)
            )
            depth = depth + sigma * unit
        if self._noise.rgb_sigma > 0.0:
            sig = self._noise.rgb_sigma
            steps = self._noise_window(  # integer intensity steps, rounded once
                "rgb",
                rgb.shape,
                lambda k: np.rint(sig * rng.standard_normal(k, dtype=np.float32)).astype(np.int16),
            )
            rgb = np.clip(rgb.astype(np.int16) + steps, 0, 255).astype(np.uint8)
        return rgb, depth

    def close(self) -> None:
        if self._context is not None:
            self._context.free()
            self._context = None
        if self._ctx is not None:
            self._ctx.free()
            self._ctx = None
