"""Load the paper-002 quadruped scenes, with terrains written into the height field.

Choice: the terrain is written through MjSpec before compiling (``build_terrain_spec``):
the hfield's size, resolution and elevation data come from a ``Terrain`` height
function, so the compiled model's bounding volumes and the renderer see the real
terrain (writing ``model.hfield_data`` after compiling would leave the placeholder's
size and bounds in place).
"""

from __future__ import annotations

import mujoco
import numpy as np

from optobal.robots.quadruped_zmp3d import (
    JOINT_NAMES,
    SCENE_FLAT_XML,
    SCENE_TERRAIN_XML,
    TERRAIN_HFIELD,
)

from .terrain import Terrain, make_terrain

# Height-field base thickness below the lowest terrain point [m]: the solid under the
# surface, thick enough that a foot cannot tunnel through it.
HFIELD_BASE_M = 0.1
# Smallest elevation span MuJoCo is given [m] (it needs a positive size[2]).
MIN_ELEVATION_M = 1e-3


def build_terrain_spec(terrain: Terrain | str) -> mujoco.MjSpec:
    """MjSpec of scene_terrain.xml with the hfield "terrain" sampled from ``terrain``.

    MuJoCo's hfield: node (r, c) lies at x = x0 + c dx, y = y0 + r dy relative to the
    geom; its elevation is pos_z + data[r, c] size[2] with data in [0, 1].
    """
    if isinstance(terrain, str):
        terrain = make_terrain(terrain)
    spec = mujoco.MjSpec.from_file(str(SCENE_TERRAIN_XML))
    xs, ys, z = terrain.grid()
    z_min, z_max = float(z.min()), float(z.max())
    span = max(z_max - z_min, MIN_ELEVATION_M)
    hfield = spec.hfield(TERRAIN_HFIELD)
    hfield.nrow, hfield.ncol = z.shape
    hfield.size = [
        0.5 * (xs[-1] - xs[0]),
        0.5 * (ys[-1] - ys[0]),
        span,
        HFIELD_BASE_M,
    ]
    hfield.userdata = ((z - z_min) / span).ravel().tolist()
    geom = spec.geom(TERRAIN_HFIELD)
    geom.pos = [0.5 * (xs[0] + xs[-1]), 0.5 * (ys[0] + ys[-1]), z_min]
    return spec


def load_model(terrain: Terrain | str = "flat") -> mujoco.MjModel:
    """Compiled model: scene_flat.xml for "flat", else the height-field scene."""
    if isinstance(terrain, str) and terrain == "flat":
        return mujoco.MjModel.from_xml_path(str(SCENE_FLAT_XML))
    return build_terrain_spec(terrain).compile()


def actuator_and_qpos_indices(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """Actuator ids and qpos addresses of the 12 leg joints in paper order, by name."""
    act = np.array([model.actuator(n).id for n in JOINT_NAMES])
    qadr = np.array([model.joint(n).qposadr[0] for n in JOINT_NAMES])
    return act, qadr


def ray_height(model: mujoco.MjModel, data: mujoco.MjData, x: float, y: float) -> float:
    """Height of the scene's group-0 geoms (floor or terrain) below (x, y), by casting
    a ray down from 10 m [m]; the robot's geoms (groups 2 and 3) are not seen."""
    geomid = np.zeros(1, dtype=np.int32)
    start = np.array([x, y, 10.0])
    group0 = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)
    dist = mujoco.mj_ray(model, data, start, np.array([0.0, 0.0, -1.0]), group0, 1, -1, geomid)
    if dist < 0:
        return float("nan")
    return 10.0 - dist
