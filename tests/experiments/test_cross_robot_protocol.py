"""The cross-robot impact protocol: severity, its inverse and dynamic similarity."""

from __future__ import annotations

import math

import numpy as np
import pytest

from optobal.errors import ConfigError
from optobal.experiments.cross_robot.protocol import (
    ball_for,
    level_severities,
    proportions,
    reference_size,
    severity,
    velocity_kick,
)
from optobal.experiments.scenario import LEVELS, PENDULUM_PRESETS
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.disturbance import quarter_swing_s
from optobal.sim.robot_size import RobotSize


def test_the_humanoid_protocol_ball_is_paper_003s_scenario_at_every_level():
    paper = PENDULUM_PRESETS["paper"]
    for name, s in level_severities().items():
        ball = ball_for(reference_size(), s)
        assert ball.ball_mass_kg == pytest.approx(paper.ball_mass_kg, rel=1e-12)
        assert ball.rod_length_m == pytest.approx(paper.rod_length_m, rel=1e-12)
        assert ball.ball_radius_m == pytest.approx(paper.ball_radius_m, rel=1e-12)
        assert ball.drop_height_m == pytest.approx(LEVELS[name], rel=1e-12)


def test_severity_is_momentum_over_robot_momentum_at_its_froude_speed():
    size = RobotSize(mass_kg=40.0, com_height_m=0.9)
    v = math.sqrt(2 * GRAVITY_M_S2 * 0.2)
    assert severity(8.0, 0.2, size) == pytest.approx(
        8.0 * v / (40.0 * math.sqrt(GRAVITY_M_S2 * 0.9))
    )


def _random_sizes(n: int):
    rng = np.random.default_rng(7)
    for _ in range(n):
        yield (
            RobotSize(float(rng.uniform(2.0, 150.0)), float(rng.uniform(0.2, 1.5))),
            float(rng.uniform(0.05, 0.5)),
        )


def test_ball_for_inverts_severity_for_any_robot_size():
    for size, s in _random_sizes(200):
        ball = ball_for(size, s)
        assert severity(ball.ball_mass_kg, ball.drop_height_m, size) == pytest.approx(s, rel=1e-12)
        assert ball.ball_mass_kg / size.mass_kg == pytest.approx(proportions().mass_ratio)


def test_equal_severity_is_dynamically_similar_across_sizes():
    """The same s: the same CoM velocity kick over sqrt(g l) (elastic impact), the same
    swing time over sqrt(l / g), the same release geometry over l."""
    rho = proportions().mass_ratio
    for size, s in _random_sizes(100):
        ball = ball_for(size, s)
        l, m, big_m = size.com_height_m, ball.ball_mass_kg, size.mass_kg
        v = math.sqrt(2 * GRAVITY_M_S2 * ball.drop_height_m)
        kick = 2 * m * v / (m + big_m) / math.sqrt(GRAVITY_M_S2 * l)
        assert kick == pytest.approx(velocity_kick(s, rho), rel=1e-12)
        ref = ball_for(reference_size(), s)
        ref_l = reference_size().com_height_m
        swing = quarter_swing_s(ball.drop_height_m, ball.rod_length_m) / math.sqrt(l / GRAVITY_M_S2)
        ref_swing = quarter_swing_s(ref.drop_height_m, ref.rod_length_m) / math.sqrt(
            ref_l / GRAVITY_M_S2
        )
        assert swing == pytest.approx(ref_swing, rel=1e-12)
        assert ball.drop_height_m / l == pytest.approx(ref.drop_height_m / ref_l, rel=1e-12)


def test_severity_grows_with_the_drop_height_and_the_levels_are_ordered():
    size = RobotSize(20.0, 0.5)
    heights = np.linspace(0.01, 0.5, 20)
    values = [severity(5.0, h, size) for h in heights]
    assert all(b > a for a, b in zip(values, values[1:], strict=False))
    levels = list(level_severities().values())
    assert all(b > a for a, b in zip(levels, levels[1:], strict=False))


def test_quarter_swing_tends_to_the_small_angle_period_and_grows_with_amplitude():
    small = quarter_swing_s(1e-8, 2.0)
    assert small == pytest.approx(math.pi / 2 * math.sqrt(2.0 / GRAVITY_M_S2), rel=1e-6)
    assert quarter_swing_s(1.0, 2.0) > quarter_swing_s(0.5, 2.0) > small


@pytest.mark.parametrize("s", [0.0, -0.1, math.inf, math.nan, 10.0])
def test_a_severity_out_of_range_is_refused_by_name(s):
    with pytest.raises(ConfigError, match="severity"):
        ball_for(RobotSize(30.0, 0.5), s)


def test_every_robot_takes_part_with_the_protocol_ball_swinging_in():
    """All five jobs declare their part; each protocol run is the robot's own valid
    scenario with the protocol's ball, released from its drop height with jitter."""
    from optobal.experiments.cross_robot.runs import (
        ROLES,
        cross_robots,
        protocol_scenario,
        size_of,
    )
    from optobal.experiments.jobs import jobs

    assert set(cross_robots()) == set(jobs())
    s = level_severities()["moderate"]
    for robot, cross in cross_robots().items():
        ball = ball_for(size_of(robot), s)
        for role in ROLES:
            scenario = protocol_scenario(robot, role, s, seed=3)
            assert scenario["controller"] == cross.controllers()[role]
            assert scenario["ball_release"] == "swing" and scenario["release_jitter"] is True
            for name, value in ball.fields().items():
                assert scenario[name] == pytest.approx(value, rel=1e-12), (robot, name)
