"""Paper 003's scheme in closed loop: oracle, vision, blind; gain bounds; calibration cache."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from optobal.balance.scheme import OpticalImpedanceController
from optobal.balance.supervisor import Stiffness
from optobal.control.sea import spring_equilibrium_theta
from optobal.experiments.calibration import CalibrationError, TresTable, cache_dir
from optobal.experiments.runner import robot_model, run_impact
from optobal.experiments.scenario import PREVIOUS_DEFAULT, Scenario
from optobal.model.reduction import DRIVE_INDEX
from optobal.robots import coman
from optobal.runs.outcome import Outcome
from optobal.sim.scene import PendulumConfig
from optobal.sim.world import World


def test_oracle_survives_a_9_kg_high_impact_that_fells_blind_and_fixed_high_all_centred():
    nine_kg = {**PREVIOUS_DEFAULT, "ball_mass_kg": 9.0}  # rod 1 m, every controller centred
    outcomes = {
        c: run_impact(Scenario.at_level(c, "high", **nine_kg)).verdict.outcome
        for c in ("fixed-high", "blind", "oracle")
    }
    assert outcomes == {
        "fixed-high": Outcome.FELL,
        "blind": Outcome.FELL,
        "oracle": Outcome.SURVIVED,
    }


def test_oracle_leans_toward_the_ball_and_carries_its_capture_point_there_by_the_impact():
    result = run_impact(Scenario.at_level("oracle", "moderate", duration_s=1.3))
    ctl = result.controller
    sup = ctl.supervisor
    impact = result.metrics.impact_time_s
    assert math.isfinite(sup.trigger_time_s) and sup.trigger_time_s < impact - 0.3
    lean = ctl.lean_target_xy - ctl.ds.home.com[:2]
    assert lean[0] > 0.05 and abs(lean[1]) < 1e-3  # toward the ball (+x)
    tr = result.trace
    i = int(np.searchsorted(tr.time_s, impact))
    velocity = np.gradient(tr.com[:, 0], tr.time_s)
    omega = math.sqrt(9.81 / ctl.ds.home.com[2])
    capture = tr.com[i, 0] + velocity[i] / omega - ctl.ds.home.com[0]
    assert capture > 0.6 * lean[0]  # the momentum toward the ball is what meets the impact
    assert [t["to"] for t in sup.log()][:3] == ["tracking", "leaning", "absorbing"]


def test_a_weak_impact_asks_for_a_smaller_lean_than_a_strong_one():
    low = run_impact(Scenario.at_level("oracle", "low", duration_s=1.3)).controller
    high = run_impact(Scenario.at_level("oracle", "high", duration_s=1.3)).controller
    lean = [float(c.lean_target_xy[0] - c.ds.home.com[0]) for c in (low, high)]
    assert 0.0 <= lean[0] < lean[1] - 0.02


def test_vision_sees_the_ball_and_triggers_the_lean_before_the_impact():
    result = run_impact(Scenario.at_level("vision", "moderate", duration_s=1.25))
    sup = result.controller.supervisor
    assert result.perception.frames > 20 and len(result.perception.estimates) > 3
    assert math.isfinite(sup.trigger_time_s)
    assert sup.trigger_time_s < result.metrics.impact_time_s
    assert not sup.blind_fallback


def test_rendering_on_the_second_thread_gives_the_same_run_as_rendering_inline():
    # 100 ms latency (> one frame period) and dropped frames: the frame-drop draws of
    # the main thread and the camera-noise draws of the worker share one generator.
    scenario = Scenario.at_level(
        "vision", "moderate", duration_s=1.2, latency_s=0.1, frame_drop=0.2, seed=3
    )
    inline = run_impact(scenario, overlap_render=False)
    overlapped = run_impact(scenario, overlap_render=True)
    assert overlapped.perception.dropped > 0 and len(overlapped.perception.estimates) > 3
    assert [s for s, _ in overlapped.perception.estimates] == [
        s for s, _ in inline.perception.estimates
    ]
    for field in ("cop", "com", "k_p_mean"):
        assert np.array_equal(
            getattr(overlapped.trace, field), getattr(inline.trace, field), equal_nan=True
        )
    assert overlapped.controller.supervisor.log() == inline.controller.supervisor.log()


def test_vision_tracks_with_the_pendulum_filter_of_the_scenario_rod_by_default():
    from optobal.control.perception_frontend import PerceptionFrontEnd

    scenario = Scenario.at_level("vision", "moderate", rod_length_m=0.8)
    world = World.pendulum_impact(scenario.pendulum, scenario.scene_path)
    front = PerceptionFrontEnd(
        scenario, world, np.random.default_rng(0), np.random.default_rng(1), camera=coman.CAMERA
    )
    try:
        assert front.pipeline.config.estimator == "pendulum"
        assert front.pipeline.config.pendulum.rod_length_m == 0.8
        assert front.pipeline.config.pendulum.start.confirm_hits == 2  # VISION_CONFIRM_HITS
    finally:
        front.close()


def test_oracle_with_100_ms_latency_and_dropped_frames_still_triggers_in_time():
    result = run_impact(
        Scenario.at_level(
            "oracle", "moderate", duration_s=1.3, latency_s=0.1, frame_drop=0.3, seed=5
        )
    )
    assert result.perception.dropped > 0
    sup = result.controller.supervisor
    assert math.isfinite(sup.trigger_time_s) and sup.trigger_time_s < result.metrics.impact_time_s


def test_blind_lowers_its_stiffness_at_the_impact_and_restores_it_afterwards():
    # the first default (rod 1 m, 6 kg, centred): blind survives it and settles
    result = run_impact(Scenario.at_level("blind", "moderate", duration_s=3.5, **PREVIOUS_DEFAULT))
    log = result.controller.gain_log
    modes = [m for _, m, _ in log]
    assert modes[0] == "idle" and "absorbing" in modes and "settled" in modes
    k = {m: k for _, m, k in log}
    assert k["absorbing"] < 0.6 * k["idle"]
    schedule = result.controller.schedule
    assert schedule.k_scalar == pytest.approx(schedule.k_scalar_nominal)


@pytest.fixture(scope="module")
def scheme():
    world = World.pendulum_impact(PendulumConfig(0.13))
    ctl = OpticalImpedanceController("blind", vision=False)
    world.reset(spring_preload=ctl.reset(world.state(), robot_model()))
    return ctl, world.state()


def test_gains_stay_positive_within_the_band_and_no_rise_breaks_eq_10(scheme):
    ctl, state = scheme
    rng = np.random.default_rng(11)
    idx = DRIVE_INDEX
    schedule = ctl.schedule
    w = schedule.w_k
    q_sea = state.q[: len(coman.SEA_JOINTS)]
    tau_hold = ctl.planner.home_hold
    theta_d = spring_equilibrium_theta(q_sea, tau_hold, schedule.k_spring)
    damping = coman.ROTOR_DAMPING
    for _ in range(400):
        stiffness = rng.choice(list(Stiffness))
        last_e_sgn = int(rng.choice([-1, 1]))
        theta = theta_d + rng.normal(0, rng.choice([0.001, 0.01, 0.05]), 12)
        dtheta = rng.normal(0, rng.choice([0.0, 0.1, 2.0]), 12)
        s = dataclasses.replace(state, theta=theta, dtheta=dtheta)
        k_before = schedule.gains.k_p.copy()
        k_d = schedule.gains.k_d
        schedule.update(stiffness, False, s, theta_d, tau_hold, last_e_sgn)
        k = schedule.gains.k_p
        assert np.all(k > 0) and np.all(np.isfinite(k))
        sag = k[idx]
        assert np.all(sag >= schedule.k_scalar_min * w * (1 - 1e-9))
        assert np.all(sag <= schedule.k_scalar_ceiling * w * (1 + 1e-9))
        rise = np.maximum(sag - k_before[idx], 0.0)
        e = theta[idx] - theta_d[idx]
        injected = 0.5 * float(rise @ (e * e))
        budget = ctl.config.tick_s * float(dtheta[idx] @ ((damping + k_d[idx]) * dtheta[idx]))
        assert injected <= budget + schedule.rise_allowance_j + 1e-12


def test_an_unattainable_saturation_bound_clamps_k_p_max_without_crashing(scheme):
    ctl, _ = scheme
    hold = np.full(6, 500.0)  # gravity compensation beyond the motor limits
    target = ctl.schedule.rise_target(np.full(6, -0.05), np.zeros(6), hold)
    assert target == pytest.approx(ctl.schedule.k_scalar_min)


def test_a_missing_calibration_is_reported_with_the_command_that_makes_it(tmp_path, monkeypatch):
    monkeypatch.setenv("OPTOBAL_CACHE_DIR", str(tmp_path))
    table = TresTable(auto=False)
    with pytest.raises(CalibrationError, match="missing.*run_experiment.py calibrate"):
        table(np.array([0.05, 0.0]))


def test_a_calibration_for_another_scene_or_gains_is_reported_stale(tmp_path, monkeypatch):
    monkeypatch.setenv("OPTOBAL_CACHE_DIR", str(tmp_path))
    (cache_dir() / "tres-coman-0123456789abcdef.json").write_text(json.dumps({"directions": {}}))
    with pytest.raises(CalibrationError, match="stale"):
        TresTable(auto=False)(np.array([0.05, 0.0]))


def test_calibrated_t_res_grows_with_the_lean_distance_and_is_cached():
    from optobal.experiments.calibration import TIMEOUT_S

    table = TresTable()
    near, far = table(np.array([0.01, 0.0])), table(np.array([0.03, 0.0]))
    assert 0.0 < near < far <= TIMEOUT_S
    again = TresTable(auto=False)  # read back from the cache, no simulation
    assert again(np.array([0.03, 0.0])) == pytest.approx(far)


def _estimate(position, velocity, stamp=1.0):
    from perception.tracker import BallEstimate

    return BallEstimate(
        np.asarray(position, float),
        np.asarray(velocity, float),
        np.zeros(3),
        np.eye(9) * 1e-6,
        stamp,
        5,
    )


def test_the_scheme_tracks_a_ball_coming_at_it_but_not_one_passing_beside_it():
    from optobal.balance.scheme import ImpactGeometry, ObjectModel
    from optobal.balance.supervisor import Mode

    world = World.pendulum_impact(PendulumConfig(0.13))
    g = world.pendulum

    def fresh():
        ctl = OpticalImpedanceController("vision", vision=True, t_res=lambda d: 0.3)
        ctl.configure(
            ImpactGeometry(g.approach_direction, g.rest_ball_center_world), ObjectModel(6.0, 0.1)
        )
        state = world.state()
        ctl.reset(state, robot_model())
        ctl.step(state)
        return ctl

    z = g.rest_ball_center_world[2]
    beside = fresh()
    state = world.state()
    beside.observe(1.0, _estimate([1.0, 0.7, z], [-1.5, 0.0, 0.0]), state)  # 0.7 m to the side
    assert beside.supervisor.mode is Mode.IDLE
    coming = fresh()
    coming.observe(1.0, _estimate([1.0, 0.0, z], [-1.5, 0.0, 0.0]), state)  # t_B ~ 0.53 s
    assert coming.supervisor.mode is Mode.TRACKING
    coming.observe(
        1.2, _estimate([0.6, 0.0, z], [-1.5, 0.0, 0.0], stamp=1.2), state
    )  # t_B ~ 0.27 s
    assert coming.supervisor.mode is Mode.LEANING
    # an estimate delivered after the impact it predicts (crossing inside the latency):
    # the impact is now, t_B = 0, and the scheme leans at once instead of failing
    late = fresh()
    x_plane = g.rest_ball_center_world[0]
    late.observe(1.1, _estimate([x_plane + 0.02, 0.0, z], [-1.5, 0.0, 0.0], stamp=1.04), state)
    assert late.telemetry_now.t_b_s == 0.0
    assert late.supervisor.mode is Mode.LEANING
