"""The swing release of this robot's world (``ball_release="swing"``, the cross-robot
impact protocol): the ball hung at its release point, held, released at rest, arriving at
the bottom of its swing where the trotting trunk then is.

Paper 000's controller only trots (it has no standing task, and it does not trot in place:
commanded 0 m/s, the RIC trot falls within 1 s of the paper's start and within 6 s of the
balanced ``home`` posture, and the trot without RIC runs off at 0.7 m/s), so the ball
meets a robot moving toward it at about the commanded 0.5 m/s. The geometry of
`optobal.experiments.cross_robot.scene.release_scene` is kept at the contact: the bottom
of the swing touches the trunk's front face at the whole robot's CoM height, along the
approach, where the trunk will be when the ball gets there:

- at ``onset_s`` the pendulum is hung (`PendulumBall.place`, ``swing``) with its bottom at
  the trunk face's point predicted for the arrival: the present face point plus the
  trunk's mean horizontal velocity over the last gait period times the lead (hang to
  arrival). The hold is chosen so that the lead is a whole number of gait periods
  (`hold_s`): the trunk is then at the same phase of its trot at the hang and at the
  arrival, and its within-step speed swing (0.56-0.97 m/s at 0.5 m/s commanded) cancels
  out of the prediction;
- it is held at its release angle (hinge at rest every step, as the humanoid's world holds
  its ball), so a head camera sees it still for `MIN_HOLD_S` or more and learns the
  background, then released at rest at the realised release time: the onset plus the
  hold plus, with ``release_jitter``, the seeded phase of
  `optobal.sim.disturbance.jittered_release` (which also jitters the drop height), drawn
  on a stream of its own so that the start posture's draws do not change;
- it is withdrawn `PendulumBall.withdraw_after_s` after the release.

The pendulum stays fixed in the world (a real one): the impact speed relative to the
trunk is the ball's sqrt(2 g dh) plus the trot's speed (the protocol's severity counts the
ball's speed only; docs/controllers/quadruped_decoupling.md, "Vision variant").
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from optobal.sim.disturbance import PendulumBall, jittered_release, quarter_swing_s

#: The shortest hold [s]: the background the head camera's front end learns is the frames
#: of the hold (`optobal.control.perception_frontend`), at least 5 at 25 fps.
MIN_HOLD_S = 0.2


def hold_s(drop_height_m: float, rod_length_m: float, gait_period_s: float) -> float:
    """The hold [s] that makes hold + quarter swing the fewest whole gait periods that
    leave at least `MIN_HOLD_S` of hold (module docstring)."""
    quarter = quarter_swing_s(drop_height_m, rod_length_m)
    periods = math.ceil((MIN_HOLD_S + quarter) / gait_period_s - 1e-9)
    return periods * gait_period_s - quarter


def protocol_streams(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """The release's and the perception's streams, spawned from the seed: the run's older
    draws (the start posture's, from ``default_rng(seed)`` itself) stay those of a run
    without them, and a blind run draws its release as the vision run does."""
    release, perception = np.random.default_rng(seed).spawn(2)
    return release, perception


def swing_release(model: mujoco.MjModel, config, trunk: int, face_m: float,
                  gait_period_s: float) -> SwingRelease | None:  # fmt: skip
    """The run's `SwingRelease`, or None unless its ball is released in a swing."""
    if config.disturbance != "ball" or config.ball_release != "swing":
        return None
    return SwingRelease(model, config, trunk, face_m, gait_period_s)


class SwingRelease:
    """Hang, hold, release and withdraw the ball of one run (module docstring).

    Call `step(data, time_s)` every physics step after MuJoCo's first stage, from the
    start of the run (it keeps the trunk's track for the velocity estimate). `ball` is the
    `PendulumBall` at the realised drop height; `release_time_s` the realised release;
    `rest_centre_m` the bottom of the swing once hung (None before).
    """

    def __init__(self, model: mujoco.MjModel, config, trunk: int, face_m: float,
                 gait_period_s: float) -> None:  # fmt: skip
        """config: the run's `TrotConfig`; trunk: the trunk's body id; face_m: from the
        trunk origin to its face along the approach [m]; gait_period_s: the trot's."""
        self.onset_s = float(config.onset_s)
        self.hold_s = hold_s(config.drop_height_m, config.rod_length_m, gait_period_s)
        drop, self.release_time_s = jittered_release(
            config.drop_height_m, self.onset_s + self.hold_s, config.rod_length_m,
            config.release_jitter, protocol_streams(config.seed)[0],
        )  # fmt: skip
        self.drop_height_m = drop  # the realised drop height [m]
        self.ball = PendulumBall(
            model, drop, config.source_direction, rod_length_m=config.rod_length_m,
            radius_m=config.ball_radius_m, release="swing",
        )  # fmt: skip
        self.trunk, self.face_m, self.period_s = trunk, face_m, gait_period_s
        self.track: list[tuple[float, np.ndarray]] = []  # (time, trunk xy), last period
        self.rest_centre_m: np.ndarray | None = None
        self.com_at_arrival_m: np.ndarray | None = None  # predicted CoM at the arrival
        self.released = False  # the hinge moves freely (from the release on)

    def lead_s(self) -> float:
        """From the hang to the ball's arrival at the bottom of its swing [s]."""
        return self.release_time_s - self.onset_s + self.ball.arrival_s

    def step(self, model: mujoco.MjModel, data: mujoco.MjData, time_s: float) -> None:
        ball = self.ball
        if not ball.placed:
            self.track.append((time_s, data.xpos[self.trunk, :2].copy()))
            while self.track[0][0] < time_s - self.period_s - 1e-9:
                self.track.pop(0)
            if time_s >= self.onset_s:
                self._hang(model, data)
            return
        if not self.released:
            if time_s >= self.release_time_s:
                self.released = True  # from now on the hinge moves: released at rest
            else:
                data.qpos[ball.q_adr], data.qvel[ball.v_adr] = ball.release_angle_rad, 0.0
            return
        if ball.due_for_withdrawal(time_s - self.release_time_s):
            ball.withdraw(data)

    def _hang(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """The pendulum over the face point predicted for the arrival, at the CoM height."""
        (t0, p0), (t1, p1) = self.track[0], self.track[-1]
        velocity = np.zeros(3)
        if t1 > t0:
            velocity[:2] = (p1 - p0) / (t1 - t0)
        travel = velocity * self.lead_s()
        d = self.ball.direction
        com = data.subtree_com[self.trunk]  # the trunk is the root: the whole robot's CoM
        face = data.xpos[self.trunk] + self.face_m * d + travel
        face[2] = com[2]
        self.rest_centre_m = self.ball.rest_centre(face)
        self.com_at_arrival_m = com + travel
        self.ball.place(data, self.rest_centre_m)
        mujoco.mj_forward(model, data)
