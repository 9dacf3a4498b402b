"""The ZMP quadruped's swing release and vision-triggered variant (issue 20): one blind and
one vision run of the cross-robot protocol at its moderate level (~30 s together, the
vision run renders ~0.7 s of camera frames), and the knob's planning without simulation.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from optobal.controllers.quadruped_zmp3d import lean as lean_mod
from optobal.controllers.quadruped_zmp3d.job import CROSS_ROBOT, JOB
from optobal.controllers.quadruped_zmp3d.scenario import TrotConfig, make_plan
from optobal.controllers.quadruped_zmp3d.vision import VisionTrot, calibrate, t_res_s
from optobal.errors import ConfigError
from optobal.experiments.cross_robot.protocol import ball_for, level_severities
from optobal.robots import quadruped_zmp3d as facts
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.disturbance import RELEASE_PHASE_MAX_S, quarter_swing_s
from optobal.sim.robot_size import measure_size

DT = 0.001  # robot.xml's timestep [s]
AHEAD = np.array([1.0, 0.0, 0.0])  # azimuth 0: the ball comes from +x


def protocol(level: str, controller: str) -> dict:
    size = measure_size(CROSS_ROBOT.robot_xml, CROSS_ROBOT.standing_key)
    ball = ball_for(size, level_severities()[level])
    return {**CROSS_ROBOT.fields(), **ball.fields(), "seed": 0, "controller": controller}


@pytest.fixture(scope="module")
def blind() -> dict:
    return JOB.run(protocol("moderate", CROSS_ROBOT.blind))["metrics"]


@pytest.fixture(scope="module")
def vision() -> dict:
    return JOB.run(protocol("moderate", CROSS_ROBOT.vision))["metrics"]


def standing_config() -> TrotConfig:
    return TrotConfig.from_dict(protocol("moderate", CROSS_ROBOT.blind))


# --- the runs ---------------------------------------------------------------------------


def test_a_vision_run_leans_toward_the_ball_before_the_impact(vision, blind):
    lead = vision["impact_time_s"] - vision["trigger_time_s"]
    assert lead > 0.0
    assert vision["lean_m"] > 0.0
    # the CoM moved toward the ball between the release and the contact, by more than the
    # lean's own tolerance; the blind robot's stayed within it
    assert vision["com_advance_at_impact_m"] > facts.LEAN_REACHED_M
    assert abs(blind["com_advance_at_impact_m"]) < facts.LEAN_REACHED_M


def test_a_blind_run_has_no_trigger_and_meets_the_same_ball(vision, blind):
    assert math.isnan(blind["trigger_time_s"]) and math.isnan(blind["t_res_s"])
    # paired: the same seeded release for both controllers
    assert blind["ball_release_time_s"] == vision["ball_release_time_s"]
    assert blind["ball_drop_height_m"] == vision["ball_drop_height_m"]
    # the blind robot meets it at the bottom of its swing within two physics steps (the
    # 2 mm gap at the impact speed is ~1 ms); the leaning robot meets it earlier
    arrival = blind["ball_release_time_s"] + blind["ball_arrival_s"]
    assert abs(blind["impact_time_s"] - arrival) <= 2 * DT + 1e-9
    assert vision["impact_time_s"] < blind["impact_time_s"]


def test_the_swing_release_arrives_after_the_exact_quarter_swing_at_the_drop_speed(blind):
    drop = blind["ball_drop_height_m"]
    swing = quarter_swing_s(drop, protocol("moderate", "zmp3d")["rod_length_m"])
    assert blind["ball_arrival_s"] == pytest.approx(swing, abs=1e-12)
    assert blind["impact_time_s"] - blind["ball_release_time_s"] == pytest.approx(swing, abs=0.010)
    assert blind["ball_contact_speed_m_s"] == pytest.approx(
        math.sqrt(2.0 * GRAVITY_M_S2 * drop), rel=0.03
    )


# --- the knob, without simulation --------------------------------------------------------


def test_a_zero_shift_re_tracks_the_plans_own_path():
    plan = make_plan(standing_config())
    # a lean that ends before it starts: x is re-solved from 0.8 s on the same reference
    lean = lean_mod.Lean(0.8, 0.0, np.array([0.1, 0.0, 0.0]), math.nan, True)
    cog = lean_mod.shifted_cog(plan, lean)
    np.testing.assert_array_equal(cog.zmp_reference_m, plan.cog.zmp_reference_m)
    np.testing.assert_allclose(cog.position_m, plan.cog.position_m, atol=1e-6)


def test_the_lean_is_eq14_clamped_inside_the_support_and_its_dip_stays_inside():
    config = standing_config()
    plan = make_plan(config)
    start = config.onset_s + facts.BALL_HOLD_S
    lean = lean_mod.lean_for(plan, start, start + 0.8, AHEAD, config.ball_mass_kg, 1.8)
    back, front = lean_mod.support_extent_m(plan, start, AHEAD)
    ref = plan.cog.zmp_reference_m[lean_mod.sample_index(plan, start)] @ AHEAD
    assert lean.clamped and lean.x_com_unclamped_m > front  # eq. 14 saturates
    assert ref + lean.distance_m == pytest.approx(front - facts.LEAN_MARGIN_M)
    cog = lean_mod.shifted_cog(plan, lean)
    dwell = cog.t_s < plan.timeline.dwell_s
    # the new path's planned ZMP, its non-minimum-phase dip back at the start included,
    # stays inside the stance the dwell stands on (with the margin behind)
    zmp = cog.zmp_m[dwell] @ AHEAD
    assert zmp.min() >= back + facts.LEAN_MARGIN_M and zmp.max() <= front
    # the CoG moves most of the way toward the ball and never past the static target
    com = cog.position_m[dwell] @ AHEAD
    assert 0.5 * lean.distance_m < com.max() - ref <= lean.distance_m
    # and after the lean the path is the plan's again (within a millimetre)
    np.testing.assert_allclose(cog.position_m[~dwell], plan.cog.position_m[~dwell], atol=1e-3)


def test_no_lean_outside_a_four_support_dwell():
    plan = make_plan(standing_config())
    ctrl = VisionTrot(plan, "zmp3d-vision", 3.5, AHEAD, 0.5)
    from optobal.control.ball_watch import Trigger

    in_trot = plan.timeline.dwell_s + 0.1
    assert ctrl.react(Trigger(in_trot, 0.3, -1.8 * AHEAD)) is None
    assert ctrl.plan is plan


def test_t_res_is_measured_once_per_lean_and_is_a_time_the_window_holds():
    config = TrotConfig.from_dict(protocol("moderate", "zmp3d-vision"))
    t_res = t_res_s(config)
    hits = calibrate.cache_info().hits
    assert 0.0 < t_res < facts.LEAN_CALIBRATION_WINDOW_S
    assert t_res_s(dataclasses.replace(config, seed=3)) == t_res
    assert calibrate.cache_info().hits == hits + 1


# --- the scenario -------------------------------------------------------------------------


def test_the_protocol_scenario_stands_through_the_highest_level_and_after():
    config = TrotConfig.from_dict(protocol("high", CROSS_ROBOT.vision))
    latest = (
        config.onset_s + facts.BALL_HOLD_S + RELEASE_PHASE_MAX_S
        + quarter_swing_s(config.drop_height_m + 0.01, config.rod_length_m)
    )  # fmt: skip
    assert latest + 1.5 <= config.dwell_s  # standing 1.5 s after the impact
    assert config.ball_release == "swing" and config.release_jitter


def test_bad_swing_scenarios_are_refused_by_name():
    with pytest.raises(ConfigError, match="release_jitter"):
        TrotConfig(disturbance="ball", ball_release="bottom", release_jitter=True)
    with pytest.raises(ConfigError, match="dwell_s"):
        TrotConfig(dwell_s=0.005)
    assert TrotConfig().dwell_s == 1.0  # the paper runs' dwell is unchanged
