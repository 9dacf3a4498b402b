"""A robot's size as the cross-robot impact protocol needs it, measured on its model.

`measure_size(robot_xml, key)` compiles the robot alone, puts it in its standing keyframe
and reads its total mass and its CoM height above the floor (z = 0: every robot's
standing keyframe puts its soles or feet on it). Nothing is typed in: a change to a
robot's masses or posture changes the protocol's ball with it.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import mujoco

from optobal.errors import SceneError


@dataclass(frozen=True)
class RobotSize:
    mass_kg: float  # the robot's total mass M [kg]
    com_height_m: float  # its CoM height l above the floor, standing [m]


@functools.cache
def measure_size(robot_xml: str, key: str) -> RobotSize:
    """Total mass and standing CoM height of the robot in `robot_xml` at keyframe `key`."""
    path = Path(robot_xml)
    if not path.is_file():
        raise SceneError(f"robot_xml={robot_xml!r}: no such file")
    model = mujoco.MjModel.from_xml_path(str(path))
    key_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, key)
    if key_id < 0:
        raise SceneError(f"standing_key={key!r}: no such keyframe in {path}")
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, key_id)
    mujoco.mj_forward(model, data)
    # subtree_com[0]: the CoM of everything under the world body, i.e. the whole robot
    return RobotSize(float(model.body_subtreemass[0]), float(data.subtree_com[0][2]))
