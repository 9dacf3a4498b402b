"""The protocol's pendulum beside a standing robot, at its release: what the head camera
sees before the swing (`tests/experiments/test_cross_robot_camera.py`).

`release_scene(cross, s)` puts the robot of `cross` in its standing keyframe on its flat
floor, adds the protocol's ball for severity `s` (`protocol.ball_for`) and hangs it, as
every comparison robot's world does at the onset, with the bottom of its swing touching
the robot at the CoM height, released at rest from its drop height (``swing``).
"""

from __future__ import annotations

import mujoco
import numpy as np

from optobal.errors import ConfigError
from optobal.runs.disturbance import azimuth_direction
from optobal.runs.job import CrossRobot
from optobal.sim.disturbance import PendulumBall, add_pendulum
from optobal.sim.robot_size import measure_size
from optobal.sim.scene import PendulumConfig
from optobal.sim.world import World

from .protocol import ProtocolBall, ball_for

RAY_START_M = 3.0  # the strike ray starts this far outside the robot [m]


def strike_surface(
    model: mujoco.MjModel, data: mujoco.MjData, com_m: np.ndarray, direction: np.ndarray
) -> np.ndarray:
    """Where a horizontal ray at the CoM height, coming from `direction`, meets the robot
    (any non-static geom: the floor is static, the parked ball far away) [m]."""
    origin = np.asarray(com_m, dtype=float) + RAY_START_M * direction
    geomid = np.array([-1], dtype=np.int32)
    dist = mujoco.mj_ray(model, data, origin, -direction, None, 0, -1, geomid)
    if dist < 0 or geomid[0] < 0:
        raise ConfigError("the strike ray at the CoM height misses the robot")
    return origin - dist * direction


def release_scene(
    cross: CrossRobot, s: float, azimuth_deg: float = 0.0
) -> tuple[mujoco.MjModel, mujoco.MjData, ProtocolBall]:
    """The robot standing with the protocol ball held at its release (module docstring).
    A robot without a floor scene (``floor_xml`` None: the humanoid, whose scene holds its
    pendulum) is built by its own `World.pendulum_impact`."""
    size = measure_size(cross.robot_xml, cross.standing_key)
    ball = ball_for(size, s)
    if cross.floor_xml is None:
        config = PendulumConfig(**ball.fields(), azimuth_deg=azimuth_deg)
        world = World.pendulum_impact(config, stance=cross.standing_key)
        return world.model, world.data, ball
    direction = azimuth_direction(azimuth_deg)
    spec = mujoco.MjSpec.from_file(cross.floor_xml)
    add_pendulum(spec, ball.ball_mass_kg, direction, ball.rod_length_m, ball.ball_radius_m)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(cross.standing_key).id)
    mujoco.mj_forward(model, data)
    root = int(model.jnt_bodyid[0])  # the robot's floating base
    com = data.subtree_com[root].copy()
    pendulum = PendulumBall(
        model, ball.drop_height_m, direction, ball.rod_length_m, ball.ball_radius_m,
        release="swing",
    )  # fmt: skip
    rest = pendulum.rest_centre(strike_surface(model, data, com, direction))
    rest[2] = com[2]
    pendulum.place(data, rest)
    mujoco.mj_forward(model, data)
    return model, data, ball
