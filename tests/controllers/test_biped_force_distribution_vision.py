"""Paper 004's biped in the cross-robot protocol (issue 20): the swing release, the
vision-triggered variant's lean, its t_res calibration, the pairing with blind runs.

The protocol's moderate level, cut shortly after the impact (the vision run renders its
head camera: the slow part of this file).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from optobal.controllers.biped_force_distribution import calibration, lean, params
from optobal.controllers.biped_force_distribution.job import CROSS_ROBOT, JOB
from optobal.controllers.biped_force_distribution.scenario import StandConfig
from optobal.controllers.biped_force_distribution.stand import StandResult, run_stand
from optobal.controllers.biped_force_distribution.vision import VISION_CONTROLLER
from optobal.errors import ConfigError
from optobal.experiments.cross_robot.protocol import ball_for, level_severities
from optobal.robots import biped_force_distribution as facts
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.disturbance import RELEASE_PHASE_MAX_S, quarter_swing_s
from optobal.sim.robot_size import measure_size

#: Past the impact at the moderate level: release <= 0.54 s, quarter swing 0.72 s.
SHORT_DURATION_S = 1.35


def _protocol(controller: str, level: str = "moderate", **changes) -> StandConfig:
    size = measure_size(CROSS_ROBOT.robot_xml, CROSS_ROBOT.standing_key)
    ball = ball_for(size, level_severities()[level]).fields()
    fields = {**CROSS_ROBOT.fields(), **ball, "controller": controller, "seed": 3}
    return StandConfig.from_dict({**fields, "duration_s": SHORT_DURATION_S, **changes})


@pytest.fixture(scope="module")
def blind() -> StandResult:
    return run_stand(_protocol(CROSS_ROBOT.blind))


@pytest.fixture(scope="module")
def vision() -> StandResult:
    return run_stand(_protocol(CROSS_ROBOT.vision))


# ---- the protocol's scenario and the swing release -------------------------------------


def test_the_cross_robot_part_names_this_robots_controllers_and_covers_the_highest_level():
    assert JOB.cross_robot is CROSS_ROBOT
    assert (CROSS_ROBOT.blind, CROSS_ROBOT.vision, CROSS_ROBOT.baseline) == (
        "force-distribution", VISION_CONTROLLER, "force-distribution-no-admittance")  # fmt: skip
    s = CROSS_ROBOT.fields()
    size = measure_size(CROSS_ROBOT.robot_xml, CROSS_ROBOT.standing_key)
    high = ball_for(size, level_severities()["high"])
    arrival = s["onset_s"] + RELEASE_PHASE_MAX_S + quarter_swing_s(high.drop_height_m,
                                                                   high.rod_length_m)  # fmt: skip
    assert s["duration_s"] >= arrival + 1.5
    assert s["onset_s"] >= params.SWING_HOLD_S
    StandConfig.from_dict({**s, **high.fields()})  # a valid scenario of this robot


def test_a_swing_release_needs_its_hold_and_a_bottom_release_still_cannot_jitter():
    with pytest.raises(ConfigError, match="onset_s"):
        StandConfig(disturbance="ball", ball_release="swing", onset_s=0.1)
    with pytest.raises(ConfigError, match="release_jitter"):
        StandConfig(disturbance="ball", ball_release="bottom", release_jitter=True)
    assert StandConfig().ball_release == "bottom"  # the paper runs' default


def test_the_swing_reaches_the_robot_after_the_exact_quarter_swing_at_the_drop_speed(blind):
    m = blind.metrics
    onset = CROSS_ROBOT.scenario["onset_s"]
    assert onset <= m["release_time_s"] <= onset + RELEASE_PHASE_MAX_S + 1e-3  # jittered
    drop = m["release_drop_height_m"]
    assert drop != pytest.approx(blind.config.drop_height_m, abs=1e-9)  # jittered
    swing = quarter_swing_s(drop, blind.config.rod_length_m)
    assert m["impact_time_s"] - m["release_time_s"] == pytest.approx(swing, abs=0.010)
    speed = math.sqrt(2.0 * GRAVITY_M_S2 * drop)
    assert m["impact_speed_measured_m_s"] == pytest.approx(speed, rel=0.03)


# ---- vision against blind -----------------------------------------------------------------


def test_a_blind_run_has_no_trigger_and_releases_the_same_ball(blind, vision):
    assert math.isnan(blind.metrics["trigger_time_s"])
    for key in ("release_time_s", "release_drop_height_m"):
        assert vision.metrics[key] == blind.metrics[key]  # the same seeded release
    # The same ball: the vision run's lean moves the trunk toward it, so it meets the
    # trunk earlier, by the distance the struck surface moved over the ball's speed: at
    # least the CoM's move (the trunk carries the CoM forward, the legs' mass lags) and
    # less than twice it.
    early = blind.metrics["impact_time_s"] - vision.metrics["impact_time_s"]
    moved = vision.metrics["com_toward_ball_at_impact_m"]
    speed = blind.metrics["impact_speed_measured_m_s"]
    assert moved / speed - 0.002 <= early <= 2.0 * moved / speed


def test_a_vision_run_triggers_before_the_impact_and_leans_toward_the_ball(blind, vision):
    m = vision.metrics
    assert m["trigger_time_s"] > m["release_time_s"]
    assert m["impact_time_s"] - m["trigger_time_s"] > 0.0  # the trigger lead
    assert m["t_res_s"] == calibration.reaction_time_s(0.0)
    # the CoM moved toward the ball before the impact, by more than the lean's reach
    # tolerance, and the blind robot's did not
    assert m["com_toward_ball_at_impact_m"] > params.LEAN_REACHED_M
    assert abs(blind.metrics["com_toward_ball_at_impact_m"]) < 1e-3


# ---- the lean and its calibration ------------------------------------------------------


def test_eq14_saturates_at_the_clamp_for_any_realistic_ball():
    reach = lean.support_reach_m(np.array([1.0, 0.0, 0.0]))
    assert reach == pytest.approx(0.5 * facts.SOLE_LENGTH_M)
    size = measure_size(CROSS_ROBOT.robot_xml, CROSS_ROBOT.standing_key)
    low = ball_for(size, level_severities()["low"])
    speed = math.sqrt(2.0 * GRAVITY_M_S2 * low.drop_height_m)
    target = lean.lean_target(0.004, 0.004, size.com_height_m, low.ball_mass_kg, speed,
                              np.array([1.0, 0.0, 0.0]))  # fmt: skip
    assert target == pytest.approx(reach - params.LEAN_MARGIN_M)


def test_the_lean_posture_moves_the_com_as_asked_with_the_soles_in_place():
    model = mujoco.MjModel.from_xml_path(str(facts.SCENE_XML))
    q_home = model.key(facts.HOME_KEY).qpos.copy()
    q, moved = lean.lean_posture(model, q_home, np.array([0.03, 0.0, 0.0]))
    assert moved[:2] == pytest.approx([0.03, 0.0], abs=1e-4)
    data = mujoco.MjData(model)
    soles = [model.site(facts.sole_site(s)).id for s in facts.FEET]
    poses = []
    for qpos in (q_home, q):
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        poses.append([data.site_xpos[s].copy() for s in soles])
    assert np.allclose(poses[0], poses[1], atol=1e-6)


def test_the_calibrated_lean_is_reached_with_its_zmp_inside_the_support():
    c = calibration.calibrate_lean(0.0)
    assert 0.0 < c.t_res_s < params.CALIBRATION_TIMEOUT_S
    assert c.lean_m > 0.0
    half = 0.5 * facts.SOLE_LENGTH_M
    assert np.all(np.abs(c.zmp_m[np.isfinite(c.zmp_m)]) < half)
    k = int(np.searchsorted(c.time_s, c.t_res_s))
    assert abs(c.com_m[k] - c.com_m[0] - c.lean_m) <= params.LEAN_REACHED_M
