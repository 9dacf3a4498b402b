"""The E-FSM biped's vision-triggered variant and its protocol release (issue 20).

Short runs of the protocol's moderate level (onset 0.3 s instead of 1 s: the camera still
sees the held ball for 0.3 s), each stopped a little after the first contact. The vision
run renders (~30 frames); the others are blind.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from optobal.controllers.biped_efsm import calibration, walk
from optobal.controllers.biped_efsm.job import JOB
from optobal.controllers.biped_efsm.lean import (
    LEAN_MARGIN_M,
    lean_distance,
    lean_profile,
    return_profile,
)
from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.controllers.biped_efsm.walk import run_walk
from optobal.controllers.biped_efsm.world import WalkWorld
from optobal.errors import ConfigError
from optobal.experiments.cross_robot.protocol import ball_for, level_severities
from optobal.robots import biped_efsm as facts
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.disturbance import RELEASE_PHASE_MAX_S, quarter_swing_s
from optobal.sim.robot_size import measure_size
from optobal.sim.scene import BALL_PARK_M

VISION, BLIND = "efsm-oswbc-vision", "efsm-oswbc"
ONSET_S = 0.3
OMEGA = math.sqrt(GRAVITY_M_S2 / facts.STANDING_COM_HEIGHT_M)


def _ball(level: str) -> dict:
    size = measure_size(str(facts.ROBOT_XML), facts.HOME_KEY)
    return ball_for(size, level_severities()[level]).fields()


def _scenario(controller: str, level: str = "moderate", **extra) -> WalkScenario:
    ball = _ball(level)
    arrival = quarter_swing_s(ball["drop_height_m"], ball["rod_length_m"])
    values = {**JOB.cross_robot.fields(), **ball, "onset_s": ONSET_S, "seed": 3,
              "duration_s": ONSET_S + RELEASE_PHASE_MAX_S + arrival + 0.05,
              "controller": controller, **extra}  # fmt: skip
    return WalkScenario(**JOB.scenario(values))


@pytest.fixture(scope="module")
def runs() -> dict:
    """The moderate level's vision and blind runs (same scenario but the controller)."""
    return {c: run_walk(_scenario(c)) for c in (VISION, BLIND)}


# --- the lean's arithmetic --------------------------------------------------------------
def test_the_lean_profile_is_a_linear_inverted_pendulum_with_its_cop_at_the_planned_places():
    d, push = 0.11, 0.09
    t1 = math.log(1.0 + d / push) / OMEGA
    for t in np.linspace(0.01, 1.5, 60):
        x, v, a = lean_profile(t, d, OMEGA, push)
        cop = x - a / OMEGA**2  # x'' = omega^2 (x - p)
        assert cop == pytest.approx(-push if t <= t1 else d, abs=1e-12)
        if t > t1:  # phase 2: the capture point stays on the target
            assert x + v / OMEGA == pytest.approx(d, abs=1e-12)
    before, after = lean_profile(t1 - 1e-9, d, OMEGA, push), lean_profile(t1 + 1e-9, d, OMEGA, push)
    assert before[0] == pytest.approx(after[0], abs=1e-9)
    assert before[1] == pytest.approx(after[1], abs=1e-7)
    assert lean_profile(0.0, d, OMEGA, push) == (0.0, 0.0, 0.0)


def test_the_return_is_at_rest_at_both_ends_and_its_cop_stays_inside_the_lean_margin():
    d, dur = 0.11, 2.0
    assert return_profile(0.0, d, dur) == (d, 0.0, 0.0)
    assert return_profile(dur, d, dur) == (0.0, 0.0, 0.0)
    acc = [abs(return_profile(t, d, dur)[2]) for t in np.linspace(0.0, dur, 401)]
    assert max(acc) / OMEGA**2 < LEAN_MARGIN_M


def test_the_lean_keeps_the_post_impact_capture_point_at_the_back_margin_within_the_polygon():
    back, front = -0.15, 0.15
    # a small kick: the capture point after it lands at back + margin
    d = lean_distance(0.0, (back, front), dv_m_s=0.5, omega=OMEGA)
    assert 0.0 - 0.5 / OMEGA + d == pytest.approx(back + LEAN_MARGIN_M)
    # a large one: the static CoP under the CoM stops at the front margin; none: no lean
    assert lean_distance(0.0, (back, front), 5.0, OMEGA) == pytest.approx(front - LEAN_MARGIN_M)
    assert lean_distance(0.0, (back, front), 0.0, OMEGA) == 0.0


def test_t_res_is_the_measured_time_of_the_closed_loop_to_put_its_capture_point_on_the_lean():
    t_res = calibration.t_res_s(0.0)
    # the plan's phase 1 lasts ln(1 + D / push) / omega (0.22 s for D = push); the closed
    # loop, within 1 cm, cannot be much faster nor slower
    assert 0.1 < t_res < 0.4
    assert calibration.t_res_s(0.0) is t_res  # measured once per process


# --- the protocol's release -------------------------------------------------------------
def test_the_jitter_draws_a_stream_of_its_own_and_leaves_the_joint_perturbation_alone():
    exact, jittered = WalkWorld(_scenario(BLIND, release_jitter=False)), WalkWorld(_scenario(BLIND))
    np.testing.assert_array_equal(
        exact.data.qpos[exact.joint_q], jittered.data.qpos[jittered.joint_q]
    )
    assert exact.release.release_s == ONSET_S
    assert ONSET_S < jittered.release.release_s < ONSET_S + RELEASE_PHASE_MAX_S
    assert jittered.release.drop_height_m != exact.release.drop_height_m
    assert WalkWorld(_scenario(BLIND)).release == jittered.release  # seeded


class _Recording(WalkWorld):
    """The run's own world, watched at the first ball contact (`contact`: time, speed)."""

    seen: list[WalkWorld] = []

    def __init__(self, scenario: WalkScenario) -> None:
        super().__init__(scenario)
        self.rod_m, self.contact, self.before = scenario.rod_length_m, {}, math.nan
        _Recording.seen.append(self)

    def contact_forces_n(self) -> tuple[float, float]:
        """(Called once per period, after its physics step.) The speed is the one of the
        period before the contact: within its step a stiff contact has slowed the ball."""
        forces = super().contact_forces_n()
        speed = abs(float(self.data.qvel[self.ball_v])) * self.rod_m
        if forces[1] > 0.0 and not self.contact:
            self.contact["t"], self.contact["speed"] = float(self.data.time), self.before
        self.before = speed
        return forces


def _recorded_run(monkeypatch: pytest.MonkeyPatch, scenario: WalkScenario):
    _Recording.seen = []
    monkeypatch.setattr(walk, "WalkWorld", _Recording)
    return run_walk(scenario), _Recording.seen[0]


def test_the_swing_release_reaches_the_robot_after_the_exact_quarter_swing_at_sqrt_2_g_dh(
    monkeypatch: pytest.MonkeyPatch,
):
    result, world = _recorded_run(monkeypatch, _scenario(BLIND))
    release, contact = world.release, world.contact
    assert contact["t"] - release.release_s == pytest.approx(release.arrival_s, abs=0.010)
    assert result.metrics["impact_time_s"] == pytest.approx(contact["t"], abs=0.0015)
    v = math.sqrt(2.0 * GRAVITY_M_S2 * release.drop_height_m)
    assert contact["speed"] == pytest.approx(v, rel=0.03)


def test_the_protocol_catches_the_ball_after_its_arrival(monkeypatch: pytest.MonkeyPatch):
    # a light ball, which the robot survives, watched past the catch
    light = _scenario(BLIND, ball_mass_kg=2.0, duration_s=ONSET_S + 0.04 + 1.0 + 0.6)
    result, world = _recorded_run(monkeypatch, light)
    assert result.outcome.value == "survived" and world.contact
    assert world.ball_parked and world.release.withdraw_s < light.duration_s
    ball = world.data.xpos[world.model.body(facts.PENDULUM_BODY).id]
    assert np.linalg.norm(ball[:2] - np.array(BALL_PARK_M[:2])) < 5.0
    # paper 001's runs let it swing on
    assert math.isinf(WalkWorld(_scenario(BLIND, catch_ball=False)).release.withdraw_s)


def test_a_vision_run_needs_the_ball_held_long_enough_for_the_background():
    with pytest.raises(ConfigError, match="onset_s"):
        run_walk(_scenario(VISION, onset_s=0.1))


# --- vision against blind -----------------------------------------------------------------
def test_a_vision_run_reacts_before_the_impact_and_moves_its_capture_point_to_the_lean(runs):
    m = runs[VISION].metrics
    lead = m["impact_time_s"] - m["trigger_time_s"]
    assert lead > 0.0
    # the lean moved the CoM toward the ball (+x) before the contact; blind's did not
    assert m["com_advance_at_impact_m"] > 0.01
    s = runs[VISION].series
    t, x = s["t"], s["com"][:, 0]
    cp = x + np.gradient(x, t) / OMEGA
    i_trig, i_hit = np.searchsorted(t, [m["trigger_time_s"], m["impact_time_s"]])
    if lead > m["t_res_s"]:  # reached by the impact: the capture point on the lean's target
        target = x[i_trig] + m["lean_planned_m"]
        assert abs(cp[i_hit - 1] - target) <= calibration.T_RES_TOLERANCE_M
    b = runs[BLIND].series
    j_trig, j_hit = np.searchsorted(
        b["t"], [m["trigger_time_s"], runs[BLIND].metrics["impact_time_s"]]
    )
    assert abs(b["com"][j_hit, 0] - b["com"][j_trig, 0]) < 0.002


def test_a_blind_run_of_the_same_scenario_has_no_trigger_and_the_same_ball(runs):
    vision, blind = runs[VISION].metrics, runs[BLIND].metrics
    assert math.isnan(blind["trigger_time_s"]) and not math.isnan(vision["trigger_time_s"])
    # the same ball: the same realised release, hence the same swing until a contact
    assert WalkWorld(_scenario(VISION)).release == WalkWorld(_scenario(BLIND)).release
    # the vision robot's chest met it earlier by how far the lean moved it toward the
    # ball, at the ball's speed (~2.1 m/s): within two physics steps
    v = math.sqrt(2.0 * GRAVITY_M_S2 * WalkWorld(_scenario(BLIND)).release.drop_height_m)
    early = blind["impact_time_s"] - vision["impact_time_s"]
    assert early == pytest.approx(vision["chest_advance_at_impact_m"] / v, abs=0.002)


def test_the_cross_robot_scenario_covers_the_high_swing_and_1_5_s_after_the_impact():
    cross = JOB.cross_robot
    assert cross.controllers() == {"blind": BLIND, "vision": VISION,
                                   "baseline": "efsm-oswbc-no-epsilon"}  # fmt: skip
    high = _ball("high")
    worst = quarter_swing_s(high["drop_height_m"] + 0.006, high["rod_length_m"])  # +3 sigma
    s = WalkScenario(**JOB.scenario({**cross.fields(), **high}))
    assert s.duration_s >= s.onset_s + RELEASE_PHASE_MAX_S + worst + 1.5
    assert s.release_jitter and s.catch_ball and s.ball_release == "swing"
