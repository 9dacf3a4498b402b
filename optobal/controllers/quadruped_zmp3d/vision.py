"""The vision-triggered variant of paper 002's trot (``zmp3d-vision``, ours, issue 20).

The paper's feed-forward plan (`controller.FeedForwardTrot`) plus paper 003's perception
trigger: the head camera (`CAMERA`) watches the swing ball from the moment it is hung
(`ball_release.SwingBallDisturbance`), `optobal.control.ball_watch.BallWatch` runs the
shared front end and fires eq. 17 (t_res >= gamma_M t_B) once, and the controller then
shifts the ZMP reference toward the ball (`lean`: eq. 14's lean, clamped to the support)
and plays the CoG path re-tracked on it (eq. 25-28). Only in a four-support dwell: in a
diagonal stance the support of point feet is a line, and a ZMP off it is a tumbling
moment (eq. 37), so a trigger there changes nothing.

t_res is this robot's own: `calibrate` simulates the standing robot without a ball,
leaning by the same `lean.shifted_cog` at the release time, and measures the time the
base (the planner's point mass) takes to come within `LEAN_REACHED_M` of its target;
cached per scenario and lean (one calibration per worker and lean).

`make_world` builds a run's disturbance, controller and runner for every controller of
this robot; `event_metrics` gives the cross-robot metrics every controller reports
(``impact_time_s``, ``trigger_time_s``: NaN without) and the variant's own.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import mujoco
import numpy as np

from optobal.control.ball_watch import BallWatch, ImpactPlane, Trigger
from optobal.control.episode import run_episode
from optobal.control.perception_frontend import FrontEndSettings
from optobal.robots import coman
from optobal.robots.quadruped_zmp3d import (
    BALL_HOLD_S,
    CAMERA,
    LEAN_CALIBRATION_WINDOW_S,
    LEAN_REACHED_M,
)
from optobal.runs.disturbance import azimuth_direction
from optobal.runs.units import GRAVITY_M_S2

from .ball_release import SwingBallDisturbance, run_streams
from .controller import FeedForwardTrot
from .disturbances import TrotDisturbance, load_model, make_disturbance
from .lean import Lean, four_support_throughout, lean_for, shifted_cog
from .scenario import VISION_OF, TrotConfig, make_plan
from .simulate import AFTER_VERDICT_S, TrotRunner
from .trot import TrotPlan


class VisionTrot(FeedForwardTrot):
    """`FeedForwardTrot` whose plan a trigger re-tracks on a shifted ZMP reference.

    name: the variant's controller name; ball_mass_kg: the ball's mass (known to the
    robot, as the humanoid's object model); direction: unit vector toward where the ball
    comes from; t_res_s: its calibration; eye: the camera's watch (None: none, the
    calibration). `react(trigger)` is called by the runner at the step the trigger
    fires; the next tick plays the new plan.
    """

    def __init__(
        self,
        plan: TrotPlan,
        name: str,
        ball_mass_kg: float,
        direction: np.ndarray,
        t_res_s: float,
        eye: Eye | None = None,
        body_feedback_gain: float = 0.0,
        sag_compensation: bool = False,
    ) -> None:
        super().__init__(plan, body_feedback_gain, sag_compensation)
        self.name = name
        self.nominal = plan
        self.ball_mass_kg = ball_mass_kg
        self.direction = np.asarray(direction, dtype=float)
        self.t_res_s = t_res_s
        self.eye = eye
        self.trigger: Trigger | None = None
        self.lean: Lean | None = None

    def react(self, trigger: Trigger) -> Lean | None:
        """Lean toward the ball predicted by `trigger` (module docstring); None, and the
        plan unchanged, outside a four-support dwell."""
        self.trigger = trigger
        speed = max(0.0, -float(np.dot(trigger.impact_velocity, self.direction)))
        lean = lean_for(
            self.nominal, trigger.time_s, trigger.impact_time_s, self.direction,
            self.ball_mass_kg, speed,
        )  # fmt: skip
        return self.apply(lean)

    def apply(self, lean: Lean) -> Lean | None:
        """Play the plan re-tracked on `lean` (None, and no change, outside a dwell)."""
        if not four_support_throughout(self.nominal, lean.start_s, lean.until_s):
            return None
        self.lean = lean
        self.plan = dataclasses.replace(self.nominal, cog=shifted_cog(self.nominal, lean))
        return lean

    def telemetry(self) -> dict[str, float]:
        return {**super().telemetry(), "lean_m": self.lean.distance_m if self.lean else 0.0}


class Eye:
    """The head camera's `BallWatch` over a swing ball: started when the ball is hung
    (its impact plane from the ball's rest centre and the CoM then), stepped until it
    fires or the ball is withdrawn; `close` always (the run's finally)."""

    def __init__(self, settings: FrontEndSettings, t_res_s: float, rng: np.random.Generator):
        self.settings, self.t_res_s, self.rng = settings, t_res_s, rng
        self.watch: BallWatch | None = None
        self.done = False

    def look(
        self, i: int, model: mujoco.MjModel, data: mujoco.MjData, ball: SwingBallDisturbance,
        base: int,
    ) -> Trigger | None:  # fmt: skip
        """Physics step i's sensing: the trigger if it fires now, else None."""
        if self.done or not ball.ball.placed:
            return None
        if ball.ball.withdrawn:
            self.done = True
            return None
        if self.watch is None:
            plane = ImpactPlane.at_contact(
                data.subtree_com[base], ball.rest_centre_m, ball.ball.direction
            )
            self.watch = BallWatch(
                model, data, camera=CAMERA, settings=self.settings, plane=plane,
                t_res_s=self.t_res_s, frame_steps=coman.CAMERA_FRAME_STEPS, rng=self.rng,
            )  # fmt: skip
        fired = self.watch.step(i, ball.released)
        self.done = fired is not None
        return fired

    def close(self) -> None:
        if self.watch is not None:
            self.watch.close()


class WatchedTrotRunner(TrotRunner):
    """`TrotRunner` with the episode's ``sense`` hook: the vision controller's eye looks
    at every physics step (before the disturbance acts, `optobal.control.episode`) and
    a trigger goes to the controller at once. The verdict's planned height and attitude
    are the same on the leaning plan (the lean is horizontal)."""

    def sense(self, i: int) -> None:
        ctrl, ball = self.controller, self.external
        if self.seen is not None or not isinstance(ball, SwingBallDisturbance):
            return
        if isinstance(ctrl, VisionTrot) and ctrl.eye is not None:
            fired = ctrl.eye.look(i, self.model, self.data, ball, self.base)
            if fired is not None and ctrl.react(fired) is not None:
                self.plan = ctrl.plan  # the trace's planned pose is the leaning plan's


def nominal_speed_m_s(config: TrotConfig) -> float:
    """The ball's speed at the bottom of its swing, sqrt(2 g dh) [m/s]."""
    return math.sqrt(2.0 * GRAVITY_M_S2 * config.drop_height_m)


def calibration_key(config: TrotConfig) -> TrotConfig:
    """The scenario of a calibration: the paper controller's plan, no ball, seed 0."""
    base = VISION_OF.get(config.controller, config.controller)
    defaults = TrotConfig()
    ball_fields = ("drop_height_m", "ball_mass_kg", "ball_radius_m", "rod_length_m")
    return dataclasses.replace(
        config, controller=base, disturbance="none", seed=0, release_jitter=False,
        ball_release="bottom", **{f: getattr(defaults, f) for f in ball_fields},
    )  # fmt: skip


def t_res_s(config: TrotConfig) -> float:
    """This robot's t_res for the lean `config`'s ball asks at the release [s]."""
    key = calibration_key(config)
    start = config.onset_s + BALL_HOLD_S
    direction = azimuth_direction(config.azimuth_deg)
    lean = lean_for(make_plan(key), start, math.inf, direction, config.ball_mass_kg,
                    nominal_speed_m_s(config))  # fmt: skip
    return calibrate(key, tuple(np.round(lean.shift_m, 9)))


@functools.cache
def calibrate(key: TrotConfig, shift_m: tuple[float, float, float]) -> float:
    """Time from the lean's start (the release time, at rest) to the base within
    `LEAN_REACHED_M` of its target along the lean [s]: the plan re-tracked on the shifted
    reference held over the whole window, simulated without a ball. Raises RuntimeError
    when it is not reached within `LEAN_CALIBRATION_WINDOW_S` or the robot falls."""
    plan = make_plan(key)
    shift = np.array(shift_m)
    distance = float(np.linalg.norm(shift))
    if distance == 0.0:
        return 0.0
    direction = shift / distance
    start = key.onset_s + BALL_HOLD_S
    end = start + LEAN_CALIBRATION_WINDOW_S
    ctrl = VisionTrot(plan, key.controller, key.ball_mass_kg, direction, 0.0)
    if ctrl.apply(Lean(start, end, shift, math.nan, True)) is None:
        raise RuntimeError(f"t_res calibration: no four-support dwell over [{start}, {end}] s")
    model = load_model(key, plan.terrain)
    runner = TrotRunner(plan, model, ctrl, None, record_every=1)
    ended = run_episode(runner, dt=runner.dt, duration_s=end, after_fall_s=AFTER_VERDICT_S)
    run = runner.finish(ended.steps)
    if run.fell:
        raise RuntimeError(f"t_res calibration: the lean fell the robot ({run.reason})")
    along = run.base_pos_m @ direction
    i0 = int(np.searchsorted(run.t_s, start))
    error = np.abs(along[i0:] - (along[i0] + distance))
    reached = np.flatnonzero(error <= LEAN_REACHED_M)
    if reached.size == 0:
        raise RuntimeError(
            f"t_res calibration: a {distance:.3f} m lean not reached within "
            f"{LEAN_CALIBRATION_WINDOW_S} s (closest {error.min():.3f} m)"
        )
    return float(run.t_s[i0 + reached[0]] - run.t_s[i0])


def make_world(
    config: TrotConfig, plan: TrotPlan, model: mujoco.MjModel
) -> tuple[TrotDisturbance | None, FeedForwardTrot, type[TrotRunner]]:
    """A run's disturbance (the swing release for ``ball_release="swing"``), controller
    and runner type, for every controller of this robot. The vision variant watches only
    a swing ball released in a four-support dwell that holds the calibration's window;
    otherwise it plays the paper's plan (t_res NaN)."""
    swing = config.disturbance == "ball" and config.ball_release == "swing"
    disturbance = SwingBallDisturbance(config, model) if swing else make_disturbance(config, model)
    gains = (config.body_feedback_gain, config.sag_compensation)
    if config.controller not in VISION_OF:
        return disturbance, FeedForwardTrot(plan, *gains), TrotRunner
    direction = azimuth_direction(config.azimuth_deg)
    start = config.onset_s + BALL_HOLD_S
    can_lean = four_support_throughout(plan, start, start + LEAN_CALIBRATION_WINDOW_S)
    t_res, eye = math.nan, None  # no swing ball to see, or no dwell to lean in: blind
    if swing and can_lean:
        t_res = t_res_s(config)
        _, perception = run_streams(config.seed)
        eye = Eye(FrontEndSettings(config.rod_length_m, config.ball_radius_m), t_res, perception)
    controller = VisionTrot(
        plan, config.controller, config.ball_mass_kg, direction, t_res, eye, *gains
    )
    return disturbance, controller, WatchedTrotRunner


def close_world(controller: FeedForwardTrot) -> None:
    """Release what a run's controller holds (the vision variant's camera)."""
    if isinstance(controller, VisionTrot) and controller.eye is not None:
        controller.eye.close()


def event_metrics(
    disturbance: TrotDisturbance | None, controller: FeedForwardTrot
) -> dict[str, float]:
    """The cross-robot metrics of every controller: ``impact_time_s`` (first ball
    contact), ``trigger_time_s`` (the trigger), and the vision variant's ``t_res_s``,
    ``trigger_t_b_s`` (the predicted time to impact then), ``lean_m`` (the reference's
    shift) and ``lean_unclamped_m`` (eq. 14's target before the clamp, from the support's
    origin); NaN where there is none."""
    nan = math.nan
    trigger = getattr(controller, "trigger", None)
    lean = getattr(controller, "lean", None)
    return {
        "impact_time_s": getattr(disturbance, "impact_time_s", nan),
        "trigger_time_s": trigger.time_s if trigger is not None else nan,
        "trigger_t_b_s": trigger.t_b_s if trigger is not None else nan,
        "t_res_s": getattr(controller, "t_res_s", nan),
        "lean_m": lean.distance_m if lean is not None else nan,
        "lean_unclamped_m": lean.x_com_unclamped_m if lean is not None else nan,
    }
