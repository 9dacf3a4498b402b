"""Run one pendulum-impact scenario: world, controller, SEA control loop, outcome."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from optobal.balance.scheme import ImpactGeometry, ObjectModel, OpticalImpedanceController
from optobal.control.sea import SEAController
from optobal.experiments.controllers import NEEDS_CAMERA, NEEDS_ESTIMATES, make_controller
from optobal.experiments.frontend import PerceptionFrontEnd
from optobal.experiments.metrics import Metrics, Trace, compute_metrics
from optobal.experiments.scenario import (
    RELEASE_HEIGHT_SIGMA_M,
    RELEASE_PHASE_MAX_S,
    Scenario,
    preset_of,
)
from optobal.model.shared import robot_model
from optobal.robots import coman
from optobal.runs.outcome import OutcomeDetector, Verdict
from optobal.sim.world import World

#: After a fall is detected the run goes on this long so the plot shows it [s].
AFTER_FALL_S = 0.2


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
            "metrics": self.metrics.to_dict(),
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
#: Camera frame period in physics steps: 25 fps (ASUS Xtion PRO Live in paper 003).
FRAME_STEPS = 40


def run_impact(
    scenario: Scenario,
    progress: Callable[[float], None] | None = None,
    auto_calibrate: bool = True,
    recorder=None,
    overlap_render: bool = True,
) -> RunResult:
    """Simulate `scenario` to its end (or shortly after a fall); deterministic per seed.

    recorder: an optional `optobal.viz.rerun_run.RunRecorder` fed during the run.
    overlap_render: render and process camera frames on a second thread while the
    physics runs (same result either way; see `optobal.experiments.frontend`).
    """
    wall0 = time.perf_counter()
    rng = np.random.default_rng(scenario.seed)
    jitter = 1.0 if scenario.release_jitter else 0.0
    drop = float(scenario.drop_height_m + jitter * RELEASE_HEIGHT_SIGMA_M * rng.standard_normal())
    drop = min(max(drop, 1e-3), scenario.rod_length_m)
    release_time = scenario.onset_s + jitter * float(rng.uniform(0.0, RELEASE_PHASE_MAX_S))
    pendulum = dataclasses.replace(scenario.pendulum, drop_height_m=drop)
    world = World.pendulum_impact(pendulum, scenario.scene_path, scenario.robot_stance)
    model = robot_model(scenario.robot)
    controller = make_controller(
        scenario.controller, scenario.scene_path, auto_calibrate, scenario.robot_stance
    )
    if isinstance(controller, OpticalImpedanceController):
        g = world.pendulum
        controller.configure(
            ImpactGeometry(g.approach_direction, g.rest_ball_center_world),
            ObjectModel(scenario.ball_mass_kg, scenario.ball_radius_m),
        )
    preload = controller.reset(world.state(), model)
    world.reset(spring_preload=preload)
    k_spring = np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS])
    tau_max = np.array([coman.torque_limit(j) for j in coman.SEA_JOINTS])
    sea = SEAController(k_spring, tau_max)
    perception = None
    if scenario.controller in NEEDS_ESTIMATES:
        perception = PerceptionFrontEnd(
            scenario,
            world,
            rng,
            camera=scenario.controller in NEEDS_CAMERA,
            recorder=recorder,
            overlap=overlap_render,
        )
    pc_center, _ = _polygon_extent(
        np.array(world.state().support_polygon), world.pendulum.approach_direction
    )

    n_steps = int(round(scenario.duration_s / world.dt))
    n_rows = n_steps // TICK_STEPS + 1
    rows_t = np.zeros(n_rows)
    rows_cop = np.zeros((n_rows, 3))
    rows_com = np.zeros((n_rows, 3))
    rows_ball = np.zeros((n_rows, 3))
    rows_speed = np.zeros(n_rows)
    rows_contact = np.zeros(n_rows, dtype=bool)
    rows_tau = np.zeros((n_rows, 12))
    rows_sat = np.zeros(n_rows, dtype=bool)
    rows_kp = np.zeros(n_rows)
    rows_tilt = np.zeros(n_rows)

    detector: OutcomeDetector | None = None
    polygon = np.zeros((0, 2))
    stop_at = n_steps
    n = 0
    ref = None
    mean_ref, k_p_mean = None, 0.0  # mean K_P of `mean_ref` (a reference is immutable)
    tau = np.zeros(12)
    saturated_since_tick = False
    try:
        for i in range(n_steps):
            if perception is not None and i % FRAME_STEPS == 0:
                perception.on_frame(released=not world.ball_held)
            if i % TICK_STEPS == 0:
                state = world.state()
                if world.ball_held and state.time_s >= release_time:
                    world.release_ball()
                    detector = OutcomeDetector(float(state.base_position[2]))
                    polygon = np.array(state.support_polygon)
                if perception is not None and isinstance(controller, OpticalImpedanceController):
                    for estimate in perception.due(state.time_s):
                        controller.observe(state.time_s, estimate, state)
                ref = controller.reference(state)
                ball = world.ball()
                rows_t[n] = state.time_s
                rows_cop[n] = state.cop
                rows_com[n] = state.com
                rows_ball[n] = ball.position
                v = ball.velocity
                rows_speed[n] = math.sqrt(v.dot(v))  # np.linalg.norm's arithmetic, no dispatch
                rows_contact[n] = ball.in_contact_with_robot
                rows_tau[n] = tau
                rows_sat[n] = saturated_since_tick
                if ref is not mean_ref:
                    mean_ref, k_p_mean = ref, float(np.mean(ref.k_p))
                rows_kp[n] = k_p_mean
                rows_tilt[n] = max(state.foot_tilt_rad.values())
                n += 1
                if recorder is not None:
                    recorder.on_tick(
                        state, ball, pc_center, world.pendulum.approach_direction, controller
                    )
                saturated_since_tick = False
                if detector is not None:
                    verdict = detector.diverged(world.time_s, world.warnings(), world.is_finite())
                    if verdict is None:
                        verdict = detector.check(state)
                    if verdict is not None and stop_at == n_steps:
                        stop_at = min(n_steps, i + int(AFTER_FALL_S / world.dt))
                elif not world.is_finite() or world.warnings():
                    detector = OutcomeDetector(float(state.base_position[2]))
                    detector.diverged(world.time_s, world.warnings(), world.is_finite())
                    stop_at = i
                if progress is not None and i % 100 == 0:
                    progress(state.time_s / scenario.duration_s)
            theta, dtheta = world.motor_state()
            before = sea.saturated_steps
            tau = sea.command(ref, theta, dtheta)
            saturated_since_tick |= sea.saturated_steps > before
            world.step(tau)
            if i + 1 >= stop_at:
                break
    finally:
        if perception is not None:
            perception.close()
        if recorder is not None:
            recorder.close()
    if detector is None:  # the run ended before the release
        detector = OutcomeDetector(float(world.state().base_position[2]))
    trace = Trace(
        time_s=rows_t[:n],
        cop=rows_cop[:n],
        com=rows_com[:n],
        ball=rows_ball[:n],
        ball_speed=rows_speed[:n],
        ball_contact=rows_contact[:n],
        motor_torque=rows_tau[:n],
        saturated=rows_sat[:n],
        k_p_mean=rows_kp[:n],
        sole_tilt=rows_tilt[:n],
    )
    if polygon.size == 0:
        polygon = np.array(world.state().support_polygon)
    direction = world.pendulum.approach_direction
    center, half = _polygon_extent(polygon, direction)
    metrics = compute_metrics(trace, release_time, center, half, direction, world.dt * TICK_STEPS)
    return RunResult(
        scenario=scenario,
        verdict=detector.final(float(trace.time_s[-1]) if n else 0.0),
        metrics=metrics,
        trace=trace,
        release_time_s=release_time,
        release_drop_height_m=drop,
        polygon=polygon,
        polygon_center=center,
        polygon_half_length_m=half,
        approach_direction=direction,
        pivot_height_m=float(world.pendulum.pivot_world[2]),
        wall_time_s=time.perf_counter() - wall0,
        controller=controller,
        perception=perception,
    )
