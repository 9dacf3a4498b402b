"""The swing release of the cross-robot protocol in the biped's world (issue 20).

``ball_release="swing"`` (``world.StandDisturbance`` hands the ball to `SwingBall`):
before the first physics step the pendulum is hung as `optobal.experiments.cross_robot.scene`'s
``release_scene`` hangs it (the bottom of its swing has the ball's centre at the CoM
height, ``BALL_GAP_M`` from the surface a ray along the approach meets), with the ball at
its release angle on the side it comes from; the hinge is held there, at rest, until the
release time, then let go (`optobal.sim.disturbance.PendulumBall`, ``release="swing"``):
the ball reaches the bottom of its swing the exact quarter swing later, at sqrt(2 g dh).
The frames of the hold show the ball at its release point: a head camera learns its
background on them (``HOLD_S``). It is withdrawn ``withdraw_after_s`` after the release.

The release time is ``onset_s`` and the drop height the scenario's, jittered by
`optobal.sim.disturbance.jittered_release` with ``release_jitter`` (a hand release), on
its own seeded stream (`release_rng`): the joint-noise draws of the start posture do not
change, so ``bottom`` runs stay bit-identical.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from optobal.sim.disturbance import PendulumBall, jittered_release

from .scenario import StandConfig

#: The shortest hold before the release [s]: five frames of the 25 fps head camera with
#: the ball at its release point, for the background model (`BallWatch`).
HOLD_S = 0.2


def seeded_streams(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """The release jitter's stream and the head camera's (lost frames, noise): children
    of the seed, so the start posture's joint noise (the seed's own generator) draws as
    before, and blind and vision runs of a seed release the same ball."""
    release, camera = np.random.default_rng(seed).spawn(2)
    return release, camera


class SwingBall:
    """The swinging ball of one run: hung at step 0, held, released, withdrawn.

    ``release_step``: the first free step; ``release_time_s`` its time; ``drop_height_m``
    the realised (jittered) drop height; ``rest_centre_m``: the ball's centre at the
    bottom of its swing (world, once hung); ``contact_speed_m_s``: its speed at the first
    step it touches the robot (NaN before).
    """

    def __init__(
        self, model: mujoco.MjModel, config: StandConfig, direction: np.ndarray, gap_m: float
    ) -> None:
        drop, release = jittered_release(
            config.drop_height_m,
            config.onset_s,
            config.rod_length_m,
            config.release_jitter,
            seeded_streams(config.seed)[0],
        )
        self.model = model
        self.dt = float(model.opt.timestep)
        self.drop_height_m = drop
        self.release_step = int(math.ceil(release / self.dt - 1e-9))
        self.release_time_s = self.release_step * self.dt
        self.rest_centre_m = np.full(3, np.nan)  # the bottom of the swing, once hung
        self.contact_speed_m_s = math.nan  # the ball's speed at its first contact
        self.ball = PendulumBall(
            model,
            drop,
            direction,
            config.rod_length_m,
            config.ball_radius_m,
            gap_m,
            release="swing",
        )

    def released(self, i: int) -> bool:
        return i >= self.release_step

    def hang(self, data: mujoco.MjData, rest_centre_m: np.ndarray) -> None:
        """Hang the ball at its release point, the bottom of its swing at `rest_centre_m`
        (before the first step, so that every camera frame of the hold shows it; call
        ``mj_forward`` afterwards)."""
        self.rest_centre_m = np.array(rest_centre_m, dtype=float)
        self.ball.place(data, self.rest_centre_m)

    def __call__(self, i: int, data: mujoco.MjData) -> bool:
        """Step `i`: hold or withdraw the ball. Returns True when the world changed so
        that it needs ``mj_forward``."""
        ball = self.ball
        if not self.released(i):  # held at its release angle, at rest
            data.qpos[ball.q_adr], data.qvel[ball.v_adr] = ball.release_angle_rad, 0.0
            return False
        if math.isnan(self.contact_speed_m_s) and ball.touched_bodies(self.model, data):
            self.contact_speed_m_s = abs(float(data.qvel[ball.v_adr])) * ball.rod_length_m
        if ball.due_for_withdrawal(i * self.dt - self.release_time_s):
            ball.withdraw(data)
            return True
        return False


def first_contact_time(time_s: np.ndarray, force_n: np.ndarray) -> float:
    """The time of the first step with a ball force on the robot [s] (NaN: none)."""
    touching = np.flatnonzero(np.linalg.norm(np.asarray(force_n), axis=1) > 0.0)
    return float(time_s[touching[0]]) if touching.size else math.nan
