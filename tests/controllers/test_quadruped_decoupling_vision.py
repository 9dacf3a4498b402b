"""The decoupling quadruped's swing release and vision variant (issue 20), short runs at the
cross-robot protocol's moderate level (its job's `CrossRobot` scenario, cut short after
the impact)."""

from __future__ import annotations

import math

import pytest

from optobal.controllers.quadruped_decoupling import TrotConfig, run_trot
from optobal.controllers.quadruped_decoupling.job import JOB
from optobal.controllers.quadruped_decoupling.params import GaitParams
from optobal.controllers.quadruped_decoupling.swing import MIN_HOLD_S, hold_s
from optobal.controllers.quadruped_decoupling.vision import reaction_time_s
from optobal.errors import ConfigError
from optobal.experiments.cross_robot.protocol import ball_for, level_severities
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.disturbance import RELEASE_PHASE_MAX_S, quarter_swing_s
from optobal.sim.robot_size import measure_size

CROSS = JOB.cross_robot
#: Past the moderate level's impact (onset 3 s + one gait period + the release phase).
SHORT_DURATION_S = 4.1


def _ball(level: str):
    return ball_for(measure_size(CROSS.robot_xml, CROSS.standing_key), level_severities()[level])


#: How far from the bottom of its swing the ball may meet the trotting trunk [s] (above).
ARRIVAL_TOLERANCE_S = 0.05


def _config(controller: str, level: str = "moderate", **over) -> TrotConfig:
    fields = {**CROSS.fields(), **_ball(level).fields(), "seed": 0, "controller": controller}
    fields.update(duration_s=SHORT_DURATION_S, **over)
    return TrotConfig(**fields)


@pytest.fixture(scope="module")
def blind():
    return run_trot(_config(CROSS.blind))


@pytest.fixture(scope="module")
def vision():
    return run_trot(_config(CROSS.vision))


def test_swing_release_arrives_at_the_quarter_swing_at_its_speed(blind) -> None:
    m = blind.metrics
    drop, rod = m["release_drop_height_m"], blind.config.rod_length_m
    assert m["release_time_s"] - blind.config.onset_s >= MIN_HOLD_S  # held, in view
    arrival = m["release_time_s"] + quarter_swing_s(drop, rod)
    # The trunk's arrival is predicted from its mean velocity over a gait period (the
    # trot's speed swings within a stride): the ball meets it near the bottom of its
    # swing, not at it. 50 ms from the bottom the ball is ~0.04 rad up its swing (v t / L),
    # where its speed is within 1 % of sqrt(2 g dh) at these drops: checked next.
    assert abs(m["impact_time_s"] - arrival) < ARRIVAL_TOLERANCE_S
    assert m["impact_ball_speed_m_s"] == pytest.approx(math.sqrt(2 * GRAVITY_M_S2 * drop), rel=0.03)
    assert math.isnan(m["trigger_time_s"])  # blind: no camera, no trigger


def test_blind_and_vision_share_the_release(blind, vision) -> None:
    """Pairing: the same seeded release (its own stream) and so the same ball swing."""
    for key in ("release_time_s", "release_drop_height_m"):
        assert vision.metrics[key] == blind.metrics[key]
    assert abs(vision.metrics["impact_time_s"] - blind.metrics["impact_time_s"]) <= 0.002


def test_vision_triggers_before_the_impact_and_leans(blind, vision) -> None:
    m = vision.metrics
    assert m["impact_time_s"] - m["trigger_time_s"] > 0.0
    assert m["lean_m"] > 0.0


def test_reaction_time_is_within_one_gait_period() -> None:
    """A lean reaches the support at the next touchdown at the latest (eq. 24)."""
    t_res = reaction_time_s(0.5)
    assert 0.0 < t_res < GaitParams().period_s


def test_cross_robot_duration_covers_the_highest_level() -> None:
    ball = _ball("high")
    lead = hold_s(ball.drop_height_m, ball.rod_length_m, GaitParams().period_s) + quarter_swing_s(
        ball.drop_height_m, ball.rod_length_m
    )
    impact = CROSS.scenario["onset_s"] + lead + RELEASE_PHASE_MAX_S
    assert CROSS.scenario["duration_s"] - impact >= 1.5


def test_jitter_needs_the_swing_release() -> None:
    with pytest.raises(ConfigError, match="release_jitter"):
        TrotConfig(disturbance="ball", release_jitter=True)
