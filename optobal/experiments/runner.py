"""Run one pendulum-impact scenario: world, controller, SEA control loop, outcome."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from optobal.control.sea import SEAController
from optobal.experiments.controllers import make_controller
from optobal.experiments.metrics import Metrics, Trace, compute_metrics
from optobal.experiments.outcome import OutcomeDetector, Verdict
from optobal.experiments.scenario import (
    RELEASE_HEIGHT_SIGMA_M,
    RELEASE_PHASE_MAX_S,
    Scenario,
)
from optobal.model import RobotModel
from optobal.robots import coman
from optobal.sim.scene import PendulumConfig
from optobal.sim.world import World

#: After a fall is detected the run goes on this long so the plot shows it [s].
AFTER_FALL_S = 0.2


@lru_cache(maxsize=2)
def robot_model(robot: str = "coman") -> RobotModel:
    """The Pinocchio model, built once per process."""
    return RobotModel(coman.ROBOT_XML)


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
    wall_time_s: float

    def summary(self) -> dict:
        return {
            "scenario": self.scenario.to_dict(),
            "scenario_hash": self.scenario.hash(),
            "outcome": str(self.verdict.outcome),
            "reason": self.verdict.reason,
            "outcome_time_s": self.verdict.time_s,
            "release_time_s": self.release_time_s,
            "release_drop_height_m": self.release_drop_height_m,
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


def run_impact(scenario: Scenario, progress: Callable[[float], None] | None = None) -> RunResult:
    """Simulate `scenario` to its end (or shortly after a fall); deterministic per seed."""
    wall0 = time.perf_counter()
    rng = np.random.default_rng(scenario.seed)
    drop = float(scenario.drop_height_m + RELEASE_HEIGHT_SIGMA_M * rng.standard_normal())
    drop = min(max(drop, 1e-3), scenario.rod_length_m)
    release_time = scenario.hold_s + float(rng.uniform(0.0, RELEASE_PHASE_MAX_S))
    pendulum = dataclasses.replace(scenario.pendulum, drop_height_m=drop)
    assert isinstance(pendulum, PendulumConfig)
    world = World.pendulum_impact(pendulum, scenario.scene_path)
    model = robot_model(scenario.robot)
    controller = make_controller(scenario.controller)
    preload = controller.reset(world.state(), model)
    world.reset(spring_preload=preload)
    k_spring = np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS])
    tau_max = np.array([coman.torque_limit(j) for j in coman.SEA_JOINTS])
    sea = SEAController(k_spring, tau_max)

    n_steps = int(round(scenario.duration_s / world.dt))
    rows_t = np.zeros(n_steps)
    rows_cop = np.zeros((n_steps, 3))
    rows_com = np.zeros((n_steps, 3))
    rows_ball = np.zeros((n_steps, 3))
    rows_speed = np.zeros(n_steps)
    rows_contact = np.zeros(n_steps, dtype=bool)
    rows_tau = np.zeros((n_steps, 12))
    rows_sat = np.zeros(n_steps, dtype=bool)
    rows_kp = np.zeros(n_steps)

    detector: OutcomeDetector | None = None
    polygon = np.zeros((0, 2))
    stop_at = n_steps
    n = 0
    for i in range(n_steps):
        state = world.state()
        if world.ball_held and state.time_s >= release_time:
            world.release_ball()
            detector = OutcomeDetector(float(state.base_position[2]))
            polygon = np.array(state.support_polygon)
        ref = controller.reference(state)
        saturated_before = sea.saturated_steps
        tau = sea.command(ref, state.theta, state.dtheta)
        ball = world.ball()
        rows_t[i] = state.time_s
        rows_cop[i] = state.cop
        rows_com[i] = state.com
        rows_ball[i] = ball.position
        rows_speed[i] = np.linalg.norm(ball.velocity)
        rows_contact[i] = ball.in_contact_with_robot
        rows_tau[i] = tau
        rows_sat[i] = sea.saturated_steps > saturated_before
        rows_kp[i] = float(np.mean(ref.k_p))
        n = i + 1
        world.step(tau)
        if detector is not None:
            verdict = detector.diverged(world.time_s, world.warnings(), world.is_finite())
            if verdict is None:
                verdict = detector.check(state)
            if verdict is not None and stop_at == n_steps:
                stop_at = min(n_steps, i + 1 + int(AFTER_FALL_S / world.dt))
        elif not world.is_finite() or world.warnings():
            detector = OutcomeDetector(float(state.base_position[2]))
            detector.diverged(world.time_s, world.warnings(), world.is_finite())
            stop_at = i + 1
        if progress is not None and i % 100 == 0:
            progress(state.time_s / scenario.duration_s)
        if i + 1 >= stop_at:
            break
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
    )
    if polygon.size == 0:
        polygon = np.array(world.state().support_polygon)
    direction = world.pendulum.approach_direction
    center, half = _polygon_extent(polygon, direction)
    metrics = compute_metrics(trace, release_time, center, half, direction, world.dt)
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
        wall_time_s=time.perf_counter() - wall0,
    )
