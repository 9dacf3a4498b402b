"""Paper 003's perception trigger for any robot with a head camera (the cross-robot
comparison: vision against blind on every robot).

`BallWatch` renders the robot's RGB-D camera every frame period, runs the same perception
front end as the humanoid (`PerceptionFrontEnd`: MOG2, moment centroid, the pendulum
Kalman filter) and, for each estimate delivered, predicts the time to impact t_B on the
impact plane (eq. 15, with the estimator's own motion model,
`perception.prediction.time_to_plane_model`) and tests the trigger of eq. 16-17
(READINGS.md reading, `optobal.control.trigger.trigger_condition`): the first estimate with
t_res >= gamma_M t_B fires, once, for a ball whose predicted path reaches the robot.
t_res is the robot's own, measured by each robot for its own reaction (its calibration).

What the robot does when it fires is its controller's knob (each comparison robot's
``vision`` variant); `Trigger` carries what the prediction knows then.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from perception.prediction import threat, time_to_plane_model

from .perception_frontend import FrontEndSettings, MjSource, PerceptionFrontEnd
from .trigger import trigger_condition, validate_gamma_m

#: gamma_M of eq. 17 for every robot: the humanoid scheme's (`SupervisorConfig.gamma_m`).
GAMMA_M = 0.8
#: How far ahead the path test looks [s]: the humanoid scheme's `threat_horizon_s`.
THREAT_HORIZON_S = 2.0
#: A path within this many CoM-to-ball distances at contact reaches the robot: the
#: humanoid scheme's `threat_radius_m` (0.35 m) over its ball's 0.2 m at contact.
THREAT_RADIUS_PER_CONTACT = 0.35 / 0.2


@dataclass(frozen=True)
class Trigger:
    """What the prediction knew when the trigger fired.

    time_s: when it fired [s]; t_b_s: the predicted time to impact then (eq. 15) [s];
    impact_time_s: time_s + t_b_s; impact_velocity: the ball's predicted velocity at the
    impact plane (3,) [m/s], world frame.
    """

    time_s: float
    t_b_s: float
    impact_velocity: NDArray[np.float64]

    @property
    def impact_time_s(self) -> float:
        return self.time_s + self.t_b_s


@dataclass(frozen=True)
class ImpactPlane:
    """Where the ball meets the robot: a point of the plane the ball's centre crosses at
    contact and its unit normal toward the ball (the approach direction), world frame, as
    the humanoid's `ImpactGeometry`; `radius_m`: a predicted path within this distance
    of `centre` reaches the robot."""

    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    centre: NDArray[np.float64]
    radius_m: float

    @classmethod
    def at_contact(
        cls,
        com_m: NDArray[np.float64],
        rest_centre_m: NDArray[np.float64],
        direction: NDArray[np.float64],
    ) -> ImpactPlane:
        """The plane the centre of a ball hanging at `rest_centre_m` (the bottom of its
        swing, touching the robot) crosses at contact, and the path test around the CoM
        with `THREAT_RADIUS_PER_CONTACT` times the CoM-to-ball distance at contact."""
        d = np.asarray(direction, dtype=float)
        rest = np.asarray(rest_centre_m, dtype=float)
        com = np.asarray(com_m, dtype=float)
        reach = float(np.linalg.norm((rest - com)[:2]))
        return cls(rest.copy(), d, com.copy(), THREAT_RADIUS_PER_CONTACT * reach)


class BallWatch:
    """A head camera, perception and the eq. 15-17 trigger (module docstring).

    Call `step(i)` every physics step with ``released`` (the ball is swinging); it
    returns the `Trigger` at the step it fires, else None. ``t_b_s`` holds the latest
    prediction (inf before the first), ``fired`` the trigger once it has fired.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        *,
        camera: str,
        settings: FrontEndSettings,
        plane: ImpactPlane,
        t_res_s: float,
        frame_steps: int,
        rng: np.random.Generator,
        gamma_m: float = GAMMA_M,
    ) -> None:
        validate_gamma_m(gamma_m)
        if not (math.isfinite(t_res_s) and t_res_s >= 0.0):
            raise ValueError(f"t_res_s={t_res_s!r}: must be finite and >= 0 [s]")
        if frame_steps < 1:
            raise ValueError(f"frame_steps={frame_steps!r}: must be >= 1")
        drop_rng, noise_rng = rng.spawn(2)
        self.front = PerceptionFrontEnd(
            settings, MjSource(model, data), drop_rng, noise_rng, camera=camera
        )
        self.plane, self.t_res_s, self.gamma_m = plane, t_res_s, gamma_m
        self.frame_steps = frame_steps
        self.t_b_s = math.inf
        self.fired: Trigger | None = None

    def step(self, i: int, released: bool) -> Trigger | None:
        front = self.front
        if i % self.frame_steps == 0:
            front.on_frame(released)
        now = front.world.time_s
        fired = None
        for estimate in front.due(now):
            if estimate is not None and self.fired is None:
                fired = self._consider(now, estimate)
        return fired

    def _consider(self, now: float, estimate) -> Trigger | None:
        """eq. 15 on the impact plane, then eq. 17 for a ball whose path reaches us."""
        p = self.plane
        crossing = time_to_plane_model(estimate, p.point, p.normal)
        if crossing is None:
            return None
        # from now, not from the stamp: a crossing inside the latency is an impact now
        self.t_b_s = max(0.0, crossing.time_s - (now - estimate.stamp_s))
        reaches = threat(estimate, p.centre, p.radius_m, THREAT_HORIZON_S)
        if reaches and trigger_condition(self.t_res_s, self.t_b_s, self.gamma_m):
            self.fired = Trigger(now, self.t_b_s, np.asarray(crossing.velocity, dtype=float))
            return self.fired
        return None

    def close(self) -> None:
        self.front.close()
