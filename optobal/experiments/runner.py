"""Run one pendulum-impact scenario: world, controller, SEA control loop, outcome."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from optobal.control.base import BallAwareController, ImpactGeometry, ObjectModel
from optobal.control.episode import run_episode
from optobal.control.perception_frontend import PerceptionFrontEnd
from optobal.control.sea import SEAController
from optobal.experiments.controllers import NEEDS_CAMERA, NEEDS_ESTIMATES, make_controller
from optobal.experiments.metrics import Metrics, Trace, compute_metrics
from optobal.experiments.scenario import (
    Scenario,
    preset_of,
)
from optobal.model.shared import robot_model
from optobal.robots import coman
from optobal.runs.outcome import OutcomeDetector, Verdict
from optobal.sim.disturbance import jittered_release
from optobal.sim.world import World


@dataclass
class RunResult:
    scenario: Scenario
    verdict: Verdict
    metrics: Metrics
    trace: Trace
    release_time_s: float
    release_drop_height_m: float  # the seeded, realised release height
    polygon: NDArray[np.float64]  # (k, 2) support polygon at release
    polygon_center: NDArray[np.float64]  # (2,)
    polygon_half_length_m: float
    approach_direction: NDArray[np.float64]  # (3,)
    pivot_height_m: float  # the pendulum's pivot above the floor (its ceiling) [m]
    wall_time_s: float
    controller: object = None  # the BalanceController after the run (logs, telemetry)
    perception: object = None  # the perception front end (vision/oracle), else None

    @property
    def trigger_time_s(self) -> float:
        """When the scheme's lean was triggered (eq. 17) [s]; NaN without a trigger or a
        supervisor (the cross-robot metric every robot reports)."""
        supervisor = getattr(self.controller, "supervisor", None)
        return float(getattr(supervisor, "trigger_time_s", math.nan))

    def summary(self) -> dict:
        return {
            "scenario": self.scenario.to_dict(),
            "scenario_hash": self.scenario.hash(),
            "outcome": str(self.verdict.outcome),
            "reason": self.verdict.reason,
            "outcome_time_s": self.verdict.time_s,
            "release_time_s": self.release_time_s,
            "release_drop_height_m": self.release_drop_height_m,
            "stance": self.scenario.robot_stance,
            "preset": preset_of(self.scenario),
            "pivot_height_m": self.pivot_height_m,
            "metrics": {**self.metrics.to_dict(), "trigger_time_s": self.trigger_time_s},
            "wall_time_s": self.wall_time_s,
            "sim_time_s": float(self.trace.time_s[-1]) if len(self.trace.time_s) else 0.0,
        }


def _polygon_extent(polygon: NDArray, direction: NDArray) -> tuple[NDArray, float]:
    """Centre (2,) and half-length of the polygon along `direction` (horizontal unit)."""
    d = direction[:2] / np.linalg.norm(direction[:2])
    s = polygon @ d
    perp = polygon @ np.array([-d[1], d[0]])
    lo, hi = s.min(), s.max()
    center = d * (lo + hi) / 2 + np.array([-d[1], d[0]]) * (perp.min() + perp.max()) / 2
    return center, float((hi - lo) / 2)


#: The supervisor, the trace and the outcome detector run every TICK_STEPS physics steps
#: (5 ms, 200 Hz); the SEA law of eq. 5 runs every step (1 kHz) on fresh rotor readings.
TICK_STEPS = 5


class _TraceRows:
    """Preallocated rows of the trace, one per tick (`Trace`)."""

    def __init__(self, n_rows: int) -> None:
        self.n = 0
        self.t = np.zeros(n_rows)
        self.cop = np.zeros((n_rows, 3))
        self.com = np.zeros((n_rows, 3))
        self.ball = np.zeros((n_rows, 3))
        self.speed = np.zeros(n_rows)
        self.contact = np.zeros(n_rows, dtype=bool)
        self.tau = np.zeros((n_rows, 12))
        self.sat = np.zeros(n_rows, dtype=bool)
        self.kp = np.zeros(n_rows)
        self.tilt = np.zeros(n_rows)

    def trace(self) -> Trace:
        n = self.n
        return Trace(
            time_s=self.t[:n], cop=self.cop[:n], com=self.com[:n], ball=self.ball[:n],
            ball_speed=self.speed[:n], ball_contact=self.contact[:n],
            motor_torque=self.tau[:n], saturated=self.sat[:n], k_p_mean=self.kp[:n],
            sole_tilt=self.tilt[:n],
        )  # fmt: skip


class _ImpactEpisode:
    """One pendulum impact's world, controller and hooks for `run_episode`."""

    def __init__(self, scenario: Scenario, recorder, overlap_render: bool,
                 progress: Callable[[float], None] | None) -> None:  # fmt: skip
        self.scenario, self.recorder, self.progress = scenario, recorder, progress
        # Seeded streams (DESIGN.md "Conventions"): the release, lost frames, camera noise
        rng, drop_rng, noise_rng = np.random.default_rng(scenario.seed).spawn(3)
        self.drop, self.release_time = jittered_release(
            scenario.drop_height_m, scenario.onset_s, scenario.rod_length_m,
            scenario.release_jitter, rng,
        )  # fmt: skip
        pendulum = dataclasses.replace(scenario.pendulum, drop_height_m=self.drop)
        self.world = world = World.pendulum_impact(
            pendulum, scenario.scene_path, scenario.robot_stance
        )
        self.controller = make_controller(
            scenario.controller, scenario.scene_path, scenario.robot_stance
        )
        self.ball_aware = isinstance(self.controller, BallAwareController)
        if self.ball_aware:
            g = world.pendulum
            self.controller.configure(
                ImpactGeometry(g.approach_direction, g.rest_ball_center_world),
                ObjectModel(scenario.ball_mass_kg, scenario.ball_radius_m),
            )
        world.reset(spring_preload=self.controller.reset(world.state(), robot_model()))
        k_spring = np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS])
        tau_max = np.array([coman.torque_limit(j) for j in coman.SEA_JOINTS])
        self.sea = SEAController(k_spring, tau_max)
        self.perception = None
        if scenario.controller in NEEDS_ESTIMATES:
            self.perception = PerceptionFrontEnd(
                scenario, world, drop_rng, noise_rng,
                camera=coman.CAMERA if scenario.controller in NEEDS_CAMERA else None,
                recorder=recorder, overlap=overlap_render,
            )  # fmt: skip
        self.pc_center, _ = _polygon_extent(
            np.array(world.state().support_polygon), world.pendulum.approach_direction
        )
        n_steps = int(round(scenario.duration_s / world.dt))
        self.rows = _TraceRows(n_steps // TICK_STEPS + 1)
        self.detector: OutcomeDetector | None = None
        self.polygon = np.zeros((0, 2))
        self.just_released = False
        self.state = None
        self.ref = None
        self.mean_ref, self.k_p_mean = None, 0.0  # mean K_P of `mean_ref` (immutable)
        self.tau = np.zeros(12)
        self.saturated_since_tick = False

    # --- the hooks of run_episode, in the order it calls them -----------------------
    def sense(self, i: int) -> None:
        """A camera frame every `coman.CAMERA_FRAME_STEPS` steps (vision, oracle)."""
        if self.perception is not None and i % coman.CAMERA_FRAME_STEPS == 0:
            self.perception.on_frame(released=not self.world.ball_held)

    def disturbance(self, i: int) -> None:
        """Release the ball at the seeded release time (checked on ticks)."""
        world = self.world
        if i % TICK_STEPS == 0 and world.ball_held and world.time_s >= self.release_time:
            world.release_ball()
            self.just_released = True

    def tick(self, i: int) -> None:
        """Read the state; the outcome detector starts at the release; estimates due by
        now reach the scheme; the controller's reference for the next TICK_STEPS."""
        self.state = state = self.world.state()
        if self.just_released:
            self.just_released = False
            self.detector = OutcomeDetector(float(state.base_position[2]))
            self.polygon = np.array(state.support_polygon)
        if self.perception is not None and self.ball_aware:
            for estimate in self.perception.due(state.time_s):
                self.controller.observe(state.time_s, estimate, state)
        self.ref = self.controller.step(state)

    def record(self, i: int) -> None:
        state, rows, ball = self.state, self.rows, self.world.ball()
        n = rows.n
        rows.t[n] = state.time_s
        rows.cop[n] = state.cop
        rows.com[n] = state.com
        rows.ball[n] = ball.position
        v = ball.velocity
        rows.speed[n] = math.sqrt(v.dot(v))
        rows.contact[n] = ball.in_contact_with_robot
        rows.tau[n] = self.tau
        rows.sat[n] = self.saturated_since_tick
        if self.ref is not self.mean_ref:
            self.mean_ref, self.k_p_mean = self.ref, float(np.mean(self.ref.k_p))
        rows.kp[n] = self.k_p_mean
        rows.tilt[n] = max(state.foot_tilt_rad.values())
        rows.n = n + 1
        if self.recorder is not None:
            self.recorder.on_tick(
                state, ball, self.pc_center, self.world.pendulum.approach_direction,
                self.controller,
            )  # fmt: skip
        self.saturated_since_tick = False
        if self.progress is not None and i % 100 == 0:
            self.progress(state.time_s / self.scenario.duration_s)

    def verdict(self, i: int) -> Verdict | None:
        """After the release: a divergence or a fall (`OutcomeDetector`); before it, a
        divergence only (the robot settling is not judged)."""
        world, state = self.world, self.state
        if self.detector is None:
            if world.is_finite() and not world.warnings():
                return None
            self.detector = OutcomeDetector(float(state.base_position[2]))
        found = self.detector.diverged(world.time_s, world.warnings(), world.is_finite())
        return found if found is not None else self.detector.check(state)

    def actuate(self, i: int) -> None:
        theta, dtheta = self.world.motor_state()
        before = self.sea.saturated_steps
        self.tau = self.sea.command(self.ref, theta, dtheta)
        self.saturated_since_tick |= self.sea.saturated_steps > before

    def physics(self) -> None:
        self.world.step(self.tau)

    def close(self) -> None:
        if self.perception is not None:
            self.perception.close()
        if self.recorder is not None:
            self.recorder.close()

    def result(self, wall0: float) -> RunResult:
        world, trace = self.world, self.rows.trace()
        if self.detector is None:  # the run ended before the release
            self.detector = OutcomeDetector(float(world.state().base_position[2]))
        polygon = self.polygon if self.polygon.size else np.array(world.state().support_polygon)
        direction = world.pendulum.approach_direction
        center, half = _polygon_extent(polygon, direction)
        metrics = compute_metrics(
            trace, self.release_time, center, half, direction, world.dt * TICK_STEPS
        )
        n = len(trace.time_s)
        return RunResult(
            scenario=self.scenario,
            verdict=self.detector.final(float(trace.time_s[-1]) if n else 0.0),
            metrics=metrics,
            trace=trace,
            release_time_s=self.release_time,
            release_drop_height_m=self.drop,
            polygon=polygon,
            polygon_center=center,
            polygon_half_length_m=half,
            approach_direction=direction,
            pivot_height_m=float(world.pendulum.pivot_world[2]),
            wall_time_s=time.perf_counter() - wall0,
            controller=self.controller,
            perception=self.perception,
        )


def run_impact(
    scenario: Scenario,
    progress: Callable[[float], None] | None = None,
    recorder=None,
    overlap_render: bool = True,
) -> RunResult:
    """Simulate `scenario` to its end (or shortly after a fall); deterministic per seed.

    recorder: an optional `optobal.viz.rerun_run.RunRecorder` fed during the run.
    overlap_render: render and process camera frames on a second thread while the
    physics runs (same result either way; see `optobal.control.perception_frontend`).
    """
    wall0 = time.perf_counter()
    run = _ImpactEpisode(scenario, recorder, overlap_render, progress)
    try:
        run_episode(run, dt=run.world.dt, duration_s=scenario.duration_s, tick_steps=TICK_STEPS)
    finally:
        run.close()
    return run.result(wall0)
