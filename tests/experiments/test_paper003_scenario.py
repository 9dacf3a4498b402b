"""Paper 003's own scenario: the readings of its heights, the stances, the pendulum presets,
scenario validation, and the pattern of sec. V-A in closed loop."""

from __future__ import annotations

import math

import pytest

from optobal.balance.fixed_gain import fixed_high
from optobal.balance.supervisor import Mode, Supervisor, SupervisorConfig
from optobal.errors import ConfigError
from optobal.experiments.controllers import CONTROLLERS
from optobal.experiments.impact import scheme_summary
from optobal.experiments.runner import robot_model, run_impact
from optobal.experiments.scenario import (
    LEVELS_BY_READING,
    PAPER_BALL_MASS_KG,
    PAPER_CEILING_HEIGHT_M,
    PAPER_STANCE,
    PENDULUM_PRESETS,
    Scenario,
    preset_of,
)
from optobal.runs.outcome import FALL_FOOT_TILT_RAD, Outcome
from optobal.sim.scene import PendulumConfig, stance_com
from optobal.sim.world import World


def test_reading_a_drops_are_the_releases_above_68_cm_and_b_above_the_model_com():
    # sec. V-A: releases at 73, 77, 81, 85, 89 cm; A: impact at 68 cm; B: at our CoM
    assert list(LEVELS_BY_READING["A"].values()) == pytest.approx([0.05, 0.09, 0.13, 0.17, 0.21])
    assert list(LEVELS_BY_READING["B"].values()) == pytest.approx([0.19, 0.23, 0.27, 0.31, 0.35])
    world = World.pendulum_impact(PendulumConfig(0.1), stance="centred")
    com_height = stance_com(world.model, "centred")[2]
    assert 0.73 - com_height == pytest.approx(LEVELS_BY_READING["B"]["low"], abs=0.005)


def test_the_paper_stances_put_the_fixed_gains_and_the_scheme_at_zero_and_blind_centred():
    assert set(PAPER_STANCE) == set(CONTROLLERS)
    assert {c for c, s in PAPER_STANCE.items() if s == "zero"} == {
        "fixed-high", "fixed-low", "vision", "oracle"}
    assert PAPER_STANCE["blind"] == "centred"
    assert Scenario.at_level("fixed-low", "low").robot_stance == "zero"
    assert Scenario.at_level("fixed-low", "low", stance="centred").robot_stance == "centred"


def test_the_paper_preset_hangs_its_rod_from_a_ceiling_at_the_stated_height():
    paper = PENDULUM_PRESETS["paper"]
    assert paper.ball_mass_kg == PAPER_BALL_MASS_KG
    assert 2.5 <= PAPER_CEILING_HEIGHT_M <= 2.6  # a lab's clear height
    for stance in ("zero", "centred"):
        world = World.pendulum_impact(PendulumConfig(0.05, rod_length_m=paper.rod_length_m),
                                      stance=stance)
        assert world.pendulum.pivot_world[2] == pytest.approx(PAPER_CEILING_HEIGHT_M, abs=0.01)
    # the quarter swing (pi/2) sqrt(L/g) gives the lean 0.71 s instead of a 1 m rod's 0.50 s
    assert math.pi / 2 * math.sqrt(paper.rod_length_m / 9.81) == pytest.approx(0.71, abs=0.005)


def test_the_other_presets_are_the_dysturbance_impactor_and_the_first_default():
    assert PENDULUM_PRESETS["dysturbance"].fields() == {
        "rod_length_m": 1.0, "ball_mass_kg": 3.5, "ball_radius_m": 0.1}
    assert PENDULUM_PRESETS["rod1m-6kg"].fields() == {
        "rod_length_m": 1.0, "ball_mass_kg": 6.0, "ball_radius_m": 0.1}
    assert preset_of(Scenario.at_level("vision", "low")) == "paper"
    assert preset_of(Scenario.at_level("vision", "low", ball_mass_kg=3.5, rod_length_m=1.0)) == (
        "dysturbance")
    assert preset_of(Scenario.at_level("vision", "low", ball_mass_kg=7.0)) is None


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(controller="nope", drop_height_m=0.1), "controller='nope'"),
        (dict(controller="blind", drop_height_m=0.1, level="low"), "level='low'"),
        (dict(controller="blind", drop_height_m=0.05, level="low", reading="B"), "level='low'"),
        (dict(controller="blind", drop_height_m=0.1, seed=True), "seed=True"),
        (dict(controller="blind", drop_height_m=0.1, seed=1.0), "seed=1.0"),
        (dict(controller="blind", drop_height_m=0.1, stance="tiptoe"), "stance='tiptoe'"),
        (dict(controller="blind", drop_height_m=0.1, reading="C"), "reading='C'"),
    ],
)
def test_a_scenario_refuses_bad_fields_at_construction_naming_them(kwargs, field):
    with pytest.raises(ConfigError, match=field.replace("(", r"\(")):
        Scenario(**kwargs)


def test_a_world_stands_in_the_stance_it_was_given_and_fixed_gains_hold_it_still():
    world = World.pendulum_impact(PendulumConfig(0.05), stance="zero")
    controller = fixed_high()
    world.reset(spring_preload=controller.reset(world.state(), robot_model()))
    assert all(abs(q) < 1e-12 for q in world.state().q)
    with pytest.raises(ConfigError, match="stance='tiptoe'"):
        World.pendulum_impact(PendulumConfig(0.05), stance="tiptoe")


def test_fixed_high_at_zero_falls_at_the_low_level_of_the_paper_preset_rocking_on_its_soles():
    # sec. V-A, Fig. 6: fixed gains fall "even at low magnitude impacts"
    result = run_impact(Scenario.at_level("fixed-high", "low"))
    assert result.verdict.outcome is Outcome.FELL
    assert result.verdict.time_s > result.metrics.impact_time_s  # the impact felled it
    assert result.metrics.peak_sole_tilt_rad > FALL_FOOT_TILT_RAD or "torso" in (
        result.verdict.reason)
    assert result.metrics.peak_cop_excursion >= 0.95  # the CoP ran to the polygon edge


def test_vision_survives_the_high_level_of_the_paper_preset_leaning_before_the_impact():
    # sec. V-A, Fig. 8: the scheme survives the high level
    result = run_impact(Scenario.at_level("vision", "high"))
    assert result.verdict.outcome is Outcome.SURVIVED
    scheme = scheme_summary(result)
    assert 0.0 < scheme["lead_before_impact_s"] < 1.0
    assert scheme["lean_target_offset_m"] > 0.05
    if scheme["lean_reached_before_impact"]:  # the brace follows the lean (sec. IV-B)
        assert scheme["k_p_min_before_impact_s"] > 0.0


def test_k_p_min_is_first_reached_when_the_supervisor_first_lowers_the_stiffness():
    # eq. 24-25: k_P,min comes with the brace (lean reached) or the absorption (E_SGN > 0)
    result = run_impact(Scenario.at_level("oracle", "low", duration_s=1.6))
    ctl = result.controller
    lowered = [t.time_s for t in ctl.supervisor.transitions
               if t.target in (Mode.BRACED, Mode.ABSORBING)]
    assert lowered and ctl.k_min_reached_s == pytest.approx(lowered[0], abs=0.006)
    assert ctl.k_min_reached_s >= ctl.supervisor.trigger_time_s
    scheme = scheme_summary(result)
    assert scheme["k_p_min_before_impact_s"] == pytest.approx(
        result.metrics.impact_time_s - ctl.k_min_reached_s)


def test_the_supervisor_stops_asking_for_predictions_once_the_impact_has_begun():
    sup = Supervisor(SupervisorConfig(), vision=True)
    for mode in (Mode.IDLE, Mode.TRACKING, Mode.LEANING, Mode.BRACED):
        sup.mode = mode
        assert sup.predicts, mode
    for mode in (Mode.ABSORBING, Mode.RECOVERING, Mode.SETTLED):
        sup.mode = mode
        assert not sup.predicts, mode
