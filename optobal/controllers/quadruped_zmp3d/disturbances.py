"""The disturbances of a paper-002 trot: a push on the base, or the scaled pendulum ball
(`optobal.sim.disturbance`), as the episode's hooks.

Each has `act(data)`, the episode's disturbance hook (before the control tick: set or
clear the push force, place or withdraw the ball), `measure(model, data)`, read with the
record (the ball's contact force on the robot, from the contacts of the last physics
step) and `metrics()`. The paper has no disturbance experiment; these are for the
cross-robot comparison.
"""

from __future__ import annotations

import mujoco
import numpy as np

from optobal.robots.quadruped_zmp3d import BASE_BODY, BASE_HALF_EXTENTS_M, SCENE_FLAT_XML
from optobal.runs.disturbance import azimuth_direction
from optobal.sim.disturbance import PendulumBall, add_pendulum

from .scenario import TrotConfig
from .scene import build_terrain_spec
from .scene import load_model as load_scene
from .terrain import Terrain


class PushDisturbance:
    """A constant force on the base for ``push_duration_s`` from ``onset_s``, pushing away
    from ``azimuth_deg`` (`Disturbance.push_force_profile_n`: the force, or the impulse
    over the duration). The force acts at the base's CoM (``xfrc_applied``)."""

    def __init__(self, config: TrotConfig, model: mujoco.MjModel) -> None:
        self.onset_s = config.onset_s
        self.duration_s = config.push_duration_s
        # + 0.0 turns the -0.0 of a negated zero component into 0.0
        self.force_n = config.push_force_profile_n * -azimuth_direction(config.azimuth_deg) + 0.0
        self.base = model.body(BASE_BODY).id

    def act(self, data: mujoco.MjData) -> None:
        on = 0.0 <= float(data.time) - self.onset_s < self.duration_s
        data.xfrc_applied[self.base, :3] = self.force_n if on else 0.0

    def measure(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Nothing to measure: the push is what it is set to."""

    def metrics(self) -> dict[str, float]:
        return {}


def surface_distance_m(direction: np.ndarray) -> float:
    """Distance from the base centre to its box's side along the horizontal unit vector
    `direction` [m] (0.15 m from the left, 0.4 m from ahead)."""
    hx, hy, _ = BASE_HALF_EXTENTS_M
    dx, dy = abs(float(direction[0])), abs(float(direction[1]))
    return min(hx / dx if dx > 0.0 else np.inf, hy / dy if dy > 0.0 else np.inf)


class BallDisturbance:
    """The pendulum ball: placed at ``onset_s`` at the bottom of its swing beside the
    base, on the side it comes from (``azimuth_deg``; the base box's side along that
    direction in the world frame, the body's yaw neglected: the trot walks along +x),
    withdrawn after ``BALL_WITHDRAW_S``; records the contact force it exerts (on the
    robot: the ball only touches contype-1 geoms and hangs at base height, far above
    the terrain)."""

    def __init__(self, config: TrotConfig, model: mujoco.MjModel) -> None:
        self.onset_s = config.onset_s
        direction = azimuth_direction(config.azimuth_deg)
        self.ball = PendulumBall(
            model, config.drop_height_m, direction, config.rod_length_m, config.ball_radius_m
        )
        self.base = model.body(BASE_BODY).id
        self.timestep_s = float(model.opt.timestep)
        self.half = surface_distance_m(direction)
        self.peak_force_n = 0.0
        self.impulse_n_s = np.zeros(3)
        self.contact_steps = 0
        self.touched: set[int] = set()
        self.impact_time_s = float("nan")  # the first contact's time [s]

    def act(self, data: mujoco.MjData) -> None:
        td = float(data.time) - self.onset_s
        if td >= 0.0 and not self.ball.placed:
            surface = data.xpos[self.base] + self.half * self.ball.direction
            self.ball.place(data, self.ball.rest_centre(surface))
        elif self.ball.due_for_withdrawal(td):
            self.ball.withdraw(data)

    def measure(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if not self.ball.placed or self.ball.withdrawn:
            return
        f = self.ball.force_on_robot(model, data)  # contacts of the last step
        norm = float(np.linalg.norm(f))
        if norm > 0.0:
            if self.contact_steps == 0:
                self.impact_time_s = float(data.time)
            self.touched |= self.ball.touched_bodies(model, data)
            self.contact_steps += 1
            self.peak_force_n = max(self.peak_force_n, norm)
            self.impulse_n_s += f * self.timestep_s

    def metrics(self) -> dict[str, float]:
        return {
            "ball_hit_base": float(self.base in self.touched),
            "ball_contact_time_s": self.contact_steps * self.timestep_s,
            "ball_peak_force_n": self.peak_force_n,
            "ball_impulse_n_s": float(np.linalg.norm(self.impulse_n_s)),
            "ball_impact_speed_m_s": self.ball.speed_m_s,
        }


TrotDisturbance = PushDisturbance | BallDisturbance


def load_model(config: TrotConfig, terrain: Terrain) -> mujoco.MjModel:
    """The scene of ``config``: with a ball, the flat scene (flat terrain) or the
    height-field scene with the pendulum added (`add_pendulum`, the scenario's ball mass,
    radius and rod); without, `scene.load_model` of the plan's terrain (a `Terrain`:
    the height-field scene, flat terrain included)."""
    if config.disturbance != "ball":
        return load_scene(terrain)
    if terrain.name == "flat":
        spec = mujoco.MjSpec.from_file(str(SCENE_FLAT_XML))
    else:
        spec = build_terrain_spec(terrain)
    add_pendulum(
        spec,
        config.ball_mass_kg,
        azimuth_direction(config.azimuth_deg),
        config.rod_length_m,
        config.ball_radius_m,
    )
    return spec.compile()


def make_disturbance(config: TrotConfig, model: mujoco.MjModel) -> TrotDisturbance | None:
    """The disturbance of ``config`` on ``model`` (None: "none")."""
    if config.disturbance == "push":
        return PushDisturbance(config, model)
    if config.disturbance == "ball":
        return BallDisturbance(config, model)
    return None
