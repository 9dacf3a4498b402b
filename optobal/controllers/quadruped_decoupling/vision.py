"""Ours (issue 20): paper 000's RIC trot with paper 003's perception trigger
(``decoupling-ric-vision``; docs/controllers/quadruped_decoupling.md, "Vision variant").

The head camera (`facts.CAMERA`) watches the swing through `optobal.control.ball_watch`
(MOG2, the pendulum Kalman filter, t_B on the impact plane, eq. 15-17). When it fires, the
robot's own knob acts: the landing point of eq. 24 moves back by a lean Delta,

    X_footT = S V T_stance / 2 - Delta,

so that in the next stance the CMPG leads the support midpoint MP by Delta toward the
ball, and the passive force of eq. 10/13 (the inverted pendulum about the support line,
eq. 20: CMPG ahead of MP pushes forward) becomes F_x = m g Delta / z: the force
distribution shifted toward the impact. How far: paper 003's eq. 14 lean,
Delta = z a_CoM / g (`optobal.control.impact.predict_impact`, eq. 12-14), which saturates
at its limit for any realistic stiffness. A trot has no static lean (its support is a
line: the ZMP lies on it at every instant and a CMPG offset is an acceleration), so the
limit is not the support polygon's edge but the trot's validated speed range: one
stance of the lean may at most bring the speed to `MAX_SPEED_M_S` (`lean_limit_m`). At
the predicted impact (the trigger's time + t_B) the landing rule returns to eq. 24.

t_res (eq. 17) is this loop's own, measured (`reaction_time_s`): two short trots without a
ball, one leaning from the worst gait phase, until the passive force differs by the
lean's m g Delta / z within `REACTION_TOLERANCE`.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from optobal.control.ball_watch import BallWatch, ImpactPlane, Trigger
from optobal.control.episode import run_episode
from optobal.control.impact import predict_impact
from optobal.control.perception_frontend import FrontEndSettings
from optobal.robots import coman
from optobal.robots import quadruped_decoupling as facts
from optobal.runs.outcome import AFTER_FALL_S
from optobal.runs.units import GRAVITY_M_S2

from .controller import DecouplingTrotController
from .params import DIAGONALS, GaitParams
from .scenario import (
    CONTROLLER_RIC,
    CONTROLLER_VISION,
    MAX_SPEED_M_S,
    RIC_BY_CONTROLLER,
    TrotConfig,
)
from .swing import protocol_streams
from .trot import RUN_CLASSES, TrotRun

#: eq. 12's K_s: the soft contact the ball meets on the trunk box (MuJoCo's default
#: solref: time constant 0.02 s, damping ratio 1, impedance 0.95), k = m / (0.95 0.02)^2
#: for the ball-robot reduced mass m. The trot's x axis has no stiffness of its own
#: (Table II K_px = 0: x is passive); eq. 14's lean saturates for any K_s above ~30 N/m
#: at the protocol's levels, so the choice does not change the lean.
CONTACT_STIFFNESS_PER_KG = 1.0 / (0.95 * 0.02) ** 2
#: The passive force must reach this share of m g Delta / z for the reaction to count as
#: reached (t_res): the tolerance of a first-order settle within 20 %.
REACTION_TOLERANCE = 0.2
#: The calibration trots this long before leaning [s]: past the start-up (`metrics`: the
#: transient settles within ~3 s; the stride is steady from the third period on) ...
CALIBRATION_SETTLE_S = 2.0
#: ... and starts the lean at a swing's touchdown (Table III Q T_fly into the half period,
#: 0.47 s): the current swing can no longer move its landing, so the lean waits for the
#: next swing's (the slowest phase; earlier phases move the current landing).
CALIBRATION_HORIZON_S = 1.5  # how long the calibration looks for the reaction [s]


def lean_limit_m(speed_m_s: float, com_height_m: float, gait: GaitParams) -> float:
    """The largest lean [m]: one stance of it, a = g Delta / z for T_stance, brings the
    commanded speed to `MAX_SPEED_M_S` (module docstring)."""
    return (MAX_SPEED_M_S - speed_m_s) * com_height_m / (GRAVITY_M_S2 * gait.stance_s)


class LeaningTrotController(DecouplingTrotController):
    """`DecouplingTrotController` whose eq. 24 landing point lies `lean_m` further back
    (the CMPG leads the support toward +x by `lean_m` in the next stance); 0: the paper's."""

    lean_m = 0.0

    def _plan_landing(self, half: int, swing: int, feet: np.ndarray, v_now: float,
                      t_half: float) -> None:  # fmt: skip
        super()._plan_landing(half, swing, feet, v_now, t_half)
        for leg in DIAGONALS[swing]:
            self._land_x[leg] -= self.lean_m


class _LeaningRun(TrotRun):
    """A trot with `LeaningTrotController` (the vision run and the calibration)."""

    def __init__(self, config: TrotConfig) -> None:
        super().__init__(config)
        self.controller = LeaningTrotController(
            config.speed_m_s, ric=RIC_BY_CONTROLLER[config.controller]
        )
        self.controller.reset(
            self.reader.read(self.data), self.reader.home_joint_angles(self.model)
        )


class _LeanStepRun(_LeaningRun):
    """Calibration: the lean `lean_m` from `start_s` on, without a ball."""

    def __init__(self, config: TrotConfig, lean_m: float, start_s: float) -> None:
        super().__init__(config)
        self.lean_m, self.start_s = lean_m, start_s

    def tick(self, i: int) -> None:
        if float(self.data.time) >= self.start_s - 1e-9:
            self.controller.lean_m = self.lean_m
        super().tick(i)


def _realised_force_x(config: TrotConfig, lean_m: float, start_s: float) -> tuple:
    run = _LeanStepRun(config, lean_m, start_s)
    run_episode(run, dt=run.model.opt.timestep, duration_s=config.duration_s,
                after_fall_s=AFTER_FALL_S)  # fmt: skip
    trace = run.trace()
    return trace["time_s"], trace["wrench_realised"][:, 0], trace["com_m"][:, 2]


@functools.cache
def reaction_time_s(speed_m_s: float) -> float:
    """t_res of eq. 17 for this robot's lean [s], measured (module docstring): from the
    lean's start at the worst gait phase to the first instant the realised passive force
    exceeds the paper trot's by (1 - REACTION_TOLERANCE) m g Delta / z.

    Raises:
        RuntimeError: the reaction is not reached within CALIBRATION_HORIZON_S.
    """
    gait = GaitParams()
    start = CALIBRATION_SETTLE_S + gait.time_factor_q * gait.stance_s
    config = TrotConfig(controller=CONTROLLER_RIC, speed_m_s=speed_m_s,
                        duration_s=start + CALIBRATION_HORIZON_S)  # fmt: skip
    lean = lean_limit_m(speed_m_s, facts.COM_HEIGHT_M, gait)
    t, nominal, _ = _realised_force_x(config, 0.0, start)
    t_lean, leaning, z = _realised_force_x(config, lean, start)
    n = min(len(t), len(t_lean))
    need = (1.0 - REACTION_TOLERANCE) * facts.TOTAL_MASS_KG * GRAVITY_M_S2 * lean
    reached = (t[:n] >= start) & (leaning[:n] - nominal[:n] >= need / z[:n])
    if not reached.any():
        share = 1.0 - REACTION_TOLERANCE
        raise RuntimeError(
            f"the lean of {lean:.3f} m did not shift the passive force by {share:.0%} of"
            f" m g Delta / z within {CALIBRATION_HORIZON_S} s"
        )
    return float(t[int(np.argmax(reached))] - start)


def lean_for(trigger: Trigger, config: TrotConfig, com_height_m: float) -> float:
    """Eq. 12-14 for the predicted impact, clamped to `lean_limit_m` [m] (>= 0)."""
    direction = config.source_direction
    speed = max(0.0, -float(trigger.impact_velocity @ direction))  # toward the robot
    reduced = (
        config.ball_mass_kg * facts.TOTAL_MASS_KG / (config.ball_mass_kg + facts.TOTAL_MASS_KG)
    )
    limit = lean_limit_m(config.speed_m_s, com_height_m, GaitParams())
    prediction = predict_impact(
        config.ball_mass_kg, speed, 0.0, facts.TOTAL_MASS_KG,
        reduced * CONTACT_STIFFNESS_PER_KG, 0.0, com_height_m, (-limit, limit), 0.0,
    )  # fmt: skip
    return max(0.0, prediction.target.x_com)


class VisionTrotRun(_LeaningRun):
    """The ``decoupling-ric-vision`` run: the paper's RIC trot, the swing release, the head
    camera from the hang on, the lean from the trigger to the predicted impact."""

    def __init__(self, config: TrotConfig) -> None:
        super().__init__(config)
        # the camera watches a swing release only (it learns the held ball's background):
        # without one the run is the blind trot's
        self.t_res_s = reaction_time_s(config.speed_m_s) if self.swing else math.nan
        self.watch: BallWatch | None = None
        self.trigger: Trigger | None = None
        self.lean_until_s = math.inf
        self.lean_m = math.nan  # the lean the trigger chose [m]

    def _start_watch(self) -> None:
        swing, config = self.swing, self.config
        plane = ImpactPlane.at_contact(swing.com_at_arrival_m, swing.rest_centre_m,
                                       config.source_direction)  # fmt: skip
        self.watch = BallWatch(
            self.model, self.data, camera=facts.CAMERA,
            # the trotting trunk moves the camera every frame (colour-only search)
            settings=FrontEndSettings(
                config.rod_length_m, config.ball_radius_m, moving_camera=True
            ),
            plane=plane, t_res_s=self.t_res_s, frame_steps=coman.CAMERA_FRAME_STEPS,
            rng=protocol_streams(config.seed)[1],
        )  # fmt: skip

    def tick(self, i: int) -> None:
        if self.halted:
            return
        if self.watch is None and self.swing is not None and self.swing.ball.placed:
            self._start_watch()
        if self.watch is not None:
            fired = self.watch.step(i, self.swing.released)
            if fired is not None:
                self.trigger = fired
                z = float(self.data.subtree_com[self.trunk, 2])
                self.lean_m = self.controller.lean_m = lean_for(fired, self.config, z)
                self.lean_until_s = fired.impact_time_s
        if float(self.data.time) >= self.lean_until_s:
            self.controller.lean_m = 0.0  # after the impact: the paper's landing rule
        super().tick(i)

    def ball_metrics(self) -> dict[str, float]:
        out = super().ball_metrics()
        if self.trigger is not None:
            out["trigger_time_s"] = self.trigger.time_s
            out["predicted_impact_time_s"] = self.trigger.impact_time_s
            out["lean_m"] = self.lean_m
        out["t_res_s"] = self.t_res_s
        return out

    def close(self) -> None:
        if self.watch is not None:
            self.watch.close()


RUN_CLASSES[CONTROLLER_VISION] = VisionTrotRun
