"""The biped's MuJoCo world for one scenario: the model, and the disturbance acting on it.

Both disturbances act at the same point: where a ray at the CoM height along the
approach direction meets the robot's collision geoms (``optobal.sim.scene`` places the
humanoid's pendulum this way), so a push and a ball compare directly.
"""

from __future__ import annotations

import mujoco
import numpy as np

from optobal.errors import ConfigError
from optobal.robots import biped_force_distribution as facts
from optobal.sim.disturbance import PendulumBall, configure_pendulum
from optobal.sim.scene import BALL_GEOM, BALL_SITE, BALL_WITHDRAW_S, CONTACT_GAP_M, ROD_GEOM

from .scenario import StandConfig
from .swing import SwingBall

#: Gap between ball and robot when the ball is put at the bottom of its swing [m]
#: (positive, so the ball does not preload the robot).
BALL_GAP_M = CONTACT_GAP_M
RAY_START_M = 3.0  # the ray starts this far outside the robot [m]


def load_model(config: StandConfig) -> mujoco.MjModel:
    """The flat-floor scene, or for a ball the pendulum scene with the scenario's ball
    (mass, radius), rod and swing plane (positive hinge rotation swings the ball away
    from the robot). The scene file holds no ball mass: it is always the scenario's."""
    if config.disturbance != "ball":
        return mujoco.MjModel.from_xml_path(str(facts.SCENE_XML))
    spec = mujoco.MjSpec.from_file(str(facts.SCENE_PENDULUM_XML))
    configure_pendulum(spec, config.ball_mass_kg, config.source_direction)
    length, radius = config.rod_length_m, config.ball_radius_m
    ball = spec.geom(BALL_GEOM)
    ball.size = [radius, 0.0, 0.0]
    ball.pos = [0.0, 0.0, -length]
    spec.geom(ROD_GEOM).fromto = [0.0, 0.0, 0.0, 0.0, 0.0, -(length - radius)]
    spec.site(BALL_SITE).pos = [0.0, 0.0, -length]
    return spec.compile()


def strike_point(
    model: mujoco.MjModel, data: mujoco.MjData, com_m: np.ndarray, approach: np.ndarray
) -> tuple[int, np.ndarray]:
    """Where a ray at the CoM height along -approach meets the robot's collision geoms.

    Returns the body hit and the point in the world [m]. Raises ConfigError when the ray
    misses the robot (it cannot: the trunk spans the CoM height).
    """
    origin = np.asarray(com_m, dtype=float) + RAY_START_M * approach
    groups = np.zeros(6, dtype=np.uint8)
    groups[facts.COLLISION_GROUP] = 1
    geomid = np.array([-1], dtype=np.int32)
    dist = mujoco.mj_ray(model, data, origin, -approach, groups, 0, -1, geomid)
    if dist < 0 or geomid[0] < 0:
        raise ConfigError("the disturbance ray misses the robot: no surface to strike")
    return int(model.geom_bodyid[geomid[0]]), origin - dist * approach


class StandDisturbance:
    """The scenario's disturbance, one call per physics step (`__call__(i)`), between
    ``mj_step1`` and the controller, and `measure()` after ``mj_step2``; ``applied`` is
    then its force on the robot during this step, world frame [N] (zero for none).

    A push's force is the one it sets. The ball's is its contact force, which MuJoCo
    solves in ``mj_step2``: read between ``mj_step1`` and ``mj_step2`` it would be the
    previous step's solution laid over this step's contacts, and at the first contact
    step memory no solution has written yet.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, config: StandConfig) -> None:
        self.model, self.data, self.config = model, data, config
        dt = float(model.opt.timestep)
        self.trunk = model.body(facts.TRUNK_BODY).id
        self.onset_step = int(round(config.onset_s / dt))
        self.push_steps = max(1, int(round(config.push_duration_s / dt)))
        self.withdraw_steps = int(round(BALL_WITHDRAW_S / dt))
        self.direction = config.source_direction
        self.push_force = -self.direction * config.push_force_profile_n
        self.push_body, self.push_local = -1, np.zeros(3)
        self.ball = self.swing = None
        if config.disturbance == "ball" and config.ball_release == "swing":
            self.swing = SwingBall(model, config, self.direction, BALL_GAP_M)
            self.ball = self.swing.ball
            self.swing.hang(data, self._rest_centre())  # held in view from the start
            mujoco.mj_forward(model, data)
        elif config.disturbance == "ball":
            self.ball = PendulumBall(
                model,
                config.drop_height_m,
                self.direction,
                config.rod_length_m,
                config.ball_radius_m,
                BALL_GAP_M,
            )
        self.applied = np.zeros(3)

    def __call__(self, i: int) -> None:
        k = i - self.onset_step  # steps since the onset (integer: no clock round-off)
        self.applied = np.zeros(3)
        if self.config.disturbance == "push":
            self._push(k)
        elif self.swing is not None:
            if self.swing(i, self.data):
                mujoco.mj_forward(self.model, self.data)
        elif self.ball is not None:
            self._ball(k)

    def _push(self, k: int) -> None:
        """A constant force on the struck body, fixed on it at the onset, for push_steps."""
        model, data = self.model, self.data
        data.xfrc_applied[:] = 0.0
        if not 0 <= k < self.push_steps:
            return
        if self.push_body < 0:  # fix the strike point on the body at the onset
            self.push_body, point = strike_point(
                model, data, data.subtree_com[self.trunk], self.direction
            )
            rot = data.xmat[self.push_body].reshape(3, 3)
            self.push_local = rot.T @ (point - data.xpos[self.push_body])
        body = self.push_body
        rot = data.xmat[body].reshape(3, 3)
        point = data.xpos[body] + rot @ self.push_local
        data.xfrc_applied[body, :3] = self.push_force
        data.xfrc_applied[body, 3:] = np.cross(point - data.xipos[body], self.push_force)
        self.applied = self.push_force

    def _ball(self, k: int) -> None:
        """Put the ball beside the robot at the onset, withdraw it BALL_WITHDRAW_S later."""
        model, data, ball = self.model, self.data, self.ball
        assert ball is not None
        if k >= 0 and not ball.placed:
            ball.place(data, self._rest_centre())
            mujoco.mj_forward(model, data)
        elif k >= self.withdraw_steps and not ball.withdrawn:
            ball.withdraw(data)
            mujoco.mj_forward(model, data)

    def _rest_centre(self) -> np.ndarray:
        """The ball's centre at the bottom of its swing: at the CoM height, touching the
        surface a ray along the approach meets (the cross-robot protocol's geometry)."""
        assert self.ball is not None
        com = self.data.subtree_com[self.trunk].copy()
        _, surface = strike_point(self.model, self.data, com, self.direction)
        rest = self.ball.rest_centre(surface)
        rest[2] = com[2]  # the ball's centre at the CoM height
        return rest

    def measure(self) -> None:
        """After ``mj_step2``: the ball's contact force on the robot during this step."""
        ball = self.ball
        if ball is not None and ball.placed and not ball.withdrawn:
            self.applied = ball.force_on_robot(self.model, self.data)
