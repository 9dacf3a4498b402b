"""The swing release of the cross-robot protocol in the paper-002 quadruped's world
(``ball_release="swing"``, issue 20; ours, the paper has no disturbance experiment).

At ``onset_s`` the ball is hung beside the robot so that the bottom of its swing touches
the trunk at the robot's CoM height along the approach (the protocol's geometry, as
`optobal.experiments.cross_robot.scene.release_scene`), held at its release angle for
`BALL_HOLD_S` (the head camera's background model learns the scene with the held ball
in it, as the humanoid's ball is held before its release), then released at rest from
its drop height; it arrives a quarter swing later (`PendulumBall.arrival_s`) and is
withdrawn `BALL_WITHDRAW_S` after that. With ``release_jitter`` the drop height and the
release phase are drawn by `optobal.sim.disturbance.jittered_release` from this run's
release stream (`run_streams`), the same for every controller of a seed (pairing).

`SwingBallDisturbance` extends `disturbances.BallDisturbance` (the contact force and
first-contact measurements, the metrics) with the hold, the release and the readings
the swing test and the cross-robot document need: the realised drop height and release
time, the ball's speed at first contact, the CoM's advance toward the ball before the
contact and the feet's CoP over `COP_WINDOW_S` after it (its least distance to the
support's back edge, the hind feet for a head-on ball: 0 when the robot pivots there).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from optobal.robots.quadruped_zmp3d import BALL_HOLD_S, COP_WINDOW_S, foot_site_name
from optobal.runs.disturbance import azimuth_direction
from optobal.sim.disturbance import PendulumBall, jittered_release

from .disturbances import BallDisturbance
from .scenario import TrotConfig


def run_streams(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """The run's seeded streams: (the ball's release, the perception's frames). The trot
    itself draws nothing, so these are the only draws of a seed; both exist for every
    controller, so a blind and a vision run of a seed release the same ball."""
    release, perception = np.random.default_rng(seed).spawn(2)
    return release, perception


class SwingBallDisturbance(BallDisturbance):
    """The ball hung at ``onset_s``, held `BALL_HOLD_S`, released at rest (module
    docstring). ``released``: the hinge is free; ``rest_centre_m``: the ball's centre at
    the bottom of its swing (set at the placement)."""

    def __init__(self, config: TrotConfig, model: mujoco.MjModel) -> None:
        super().__init__(config, model)
        release_rng, _ = run_streams(config.seed)
        self.drop_m, self.release_s = jittered_release(
            config.drop_height_m, config.onset_s + BALL_HOLD_S, config.rod_length_m,
            config.release_jitter, release_rng,
        )  # fmt: skip
        self.ball = PendulumBall(
            model, self.drop_m, azimuth_direction(config.azimuth_deg), config.rod_length_m,
            config.ball_radius_m, release="swing",
        )  # fmt: skip
        self.released = False
        self.rest_centre_m = np.full(3, np.nan)
        self.feet = np.array([model.site(foot_site_name(leg)).id for leg in range(4)])
        self.feet_bodies = {int(model.site_bodyid[s]) for s in self.feet}
        self.com_at_release = math.nan
        self.com_advance_m = math.nan
        self.contact_speed_m_s = math.nan
        self.cop_min_after_m = math.inf
        self.speed_m_s = 0.0  # the ball's speed after the last physics step

    def along(self, point: np.ndarray) -> float:
        """A world point's coordinate along the approach (toward the ball) [m]."""
        return float(np.dot(point, self.ball.direction))

    def act(self, data: mujoco.MjData) -> None:
        t = float(data.time)
        if t >= self.onset_s and not self.ball.placed:
            com = data.subtree_com[self.base]
            surface = data.xpos[self.base] + self.half * self.ball.direction
            surface[2] = com[2]  # the protocol's strike at the CoM height
            self.rest_centre_m = self.ball.rest_centre(surface)
            self.ball.place(data, self.rest_centre_m)
        if self.ball.placed and not self.released:
            if t < self.release_s:  # held at its release angle
                data.qpos[self.ball.q_adr] = self.ball.release_angle_rad
                data.qvel[self.ball.v_adr] = 0.0
            else:
                self.released = True
                self.com_at_release = self.along(data.subtree_com[self.base])
        if self.released and self.ball.due_for_withdrawal(t - self.release_s):
            self.ball.withdraw(data)

    def measure(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        first = math.isnan(self.impact_time_s)
        super().measure(model, data)
        if first and not math.isnan(self.impact_time_s):
            # the speed it arrived with: the contact's damping acts from its first step
            self.contact_speed_m_s = self.speed_m_s
            self.com_advance_m = self.along(data.subtree_com[self.base]) - self.com_at_release
        self.speed_m_s = abs(float(data.qvel[self.ball.v_adr])) * self.ball.rod_length_m
        if 0.0 <= float(data.time) - self.impact_time_s <= COP_WINDOW_S:  # False before
            margin = self.cop_back_margin_m(model, data)
            if margin is not None:
                self.cop_min_after_m = min(self.cop_min_after_m, margin)

    def cop_back_margin_m(self, model: mujoco.MjModel, data: mujoco.MjData) -> float | None:
        """How far the feet's centre of pressure (normal forces of the foot contacts) lies
        ahead of the hindmost foot contact along the approach [m]; None without any."""
        f6 = np.zeros(6)
        total, moment, back = 0.0, 0.0, math.inf
        for i in range(data.ncon):
            c = data.contact[i]
            bodies = {int(model.geom_bodyid[c.geom1]), int(model.geom_bodyid[c.geom2])}
            if not bodies & self.feet_bodies or self.ball.geom in (c.geom1, c.geom2):
                continue
            mujoco.mj_contactForce(model, data, i, f6)
            x = self.along(c.pos)
            total, moment, back = total + f6[0], moment + f6[0] * x, min(back, x)
        return moment / total - back if total > 0.0 else None

    def metrics(self) -> dict[str, float]:
        return {
            **super().metrics(),
            "ball_drop_height_m": self.drop_m,
            "ball_release_time_s": self.release_s,
            "ball_arrival_s": self.ball.arrival_s,
            "ball_contact_speed_m_s": self.contact_speed_m_s,
            "com_advance_at_impact_m": self.com_advance_m,
            "cop_back_margin_min_m": (
                self.cop_min_after_m if math.isfinite(self.cop_min_after_m) else math.nan
            ),
        }
