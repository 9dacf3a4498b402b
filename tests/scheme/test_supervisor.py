"""The supervisor state machine on synthetic inputs (no simulation)."""

from __future__ import annotations

import math

import pytest

from optobal.balance.supervisor import (
    Mode,
    Posture,
    Stiffness,
    Supervisor,
    SupervisorConfig,
    Threat,
)
from optobal.control.trigger import reaches_in_time, time_to_impact
from optobal.errors import ConfigError

QUIET = dict(lean_error_m=math.inf, com_speed_mps=0.0, stiffness_restored=True)


def _coming(t_b: float, t_res: float = 0.3) -> Threat:
    return Threat(time_to_impact_s=t_b, t_res_s=t_res, reaches_robot=True)


@pytest.mark.parametrize("gamma", [0.0, 1.0, -0.5, 1.5, math.nan])
def test_gamma_m_outside_the_open_unit_interval_is_refused(gamma):
    with pytest.raises(ConfigError, match="gamma"):
        SupervisorConfig(gamma_m=gamma)


def test_the_lean_triggers_at_the_first_estimate_where_t_res_reaches_gamma_times_t_b():
    sup = Supervisor(SupervisorConfig(gamma_m=0.8))
    sup.on_threat(0.10, _coming(0.60))  # 0.3 < 0.48: not yet
    assert sup.mode is Mode.TRACKING and sup.posture is Posture.BALANCED
    sup.on_threat(0.14, _coming(0.45))  # 0.3 < 0.36
    assert sup.mode is Mode.TRACKING
    sup.on_threat(0.18, _coming(0.37))  # 0.3 >= 0.296: trigger
    assert sup.mode is Mode.LEANING and sup.posture is Posture.LEAN
    assert sup.trigger_time_s == pytest.approx(0.18)
    assert "trigger" in sup.transitions[-1].cause


def test_an_impact_that_needs_no_lean_never_triggers_one_even_when_it_is_due():
    sup = Supervisor(SupervisorConfig(gamma_m=0.8))
    for i, t_b in enumerate((0.3, 0.1, 0.0)):  # t_res 0: the balanced posture absorbs it
        sup.on_threat(0.04 * i, _coming(t_b, t_res=0.0))
    assert sup.mode is Mode.TRACKING and sup.posture is Posture.BALANCED
    assert math.isnan(sup.trigger_time_s)


def test_a_ball_that_never_moves_never_triggers_a_lean():
    sup = Supervisor()
    for i in range(100):
        t = 0.04 * i
        sup.on_threat(t, Threat(math.inf, 0.3, reaches_robot=True))
        sup.on_tick(t, 0, **QUIET)
    assert sup.posture is Posture.BALANCED and sup.mode is not Mode.LEANING
    assert math.isnan(sup.trigger_time_s)


def test_a_ball_whose_path_passes_beside_the_robot_causes_no_lean():
    sup = Supervisor()
    for i in range(30):
        sup.on_threat(0.04 * i, Threat(0.5 - 0.04 * i, 0.3, reaches_robot=False))
    assert sup.mode is Mode.IDLE and sup.posture is Posture.BALANCED


def test_a_track_lost_before_the_impact_falls_back_to_blind_and_is_logged():
    sup = Supervisor(SupervisorConfig(track_timeout_s=0.2))
    sup.on_threat(0.10, _coming(0.60))
    sup.on_tick(0.15, 0, **QUIET)
    assert sup.mode is Mode.TRACKING
    sup.on_tick(0.40, 0, **QUIET)  # 0.3 s without an estimate
    assert sup.blind_fallback and sup.mode is Mode.IDLE and sup.posture is Posture.BALANCED
    assert "blind" in sup.transitions[-1].cause
    sup.on_threat(0.45, _coming(0.1))  # estimates after the fallback are ignored
    assert sup.mode is Mode.IDLE


def test_the_full_cycle_lean_brace_absorb_recover_settle_sets_posture_and_stiffness():
    sup = Supervisor(SupervisorConfig(converging_samples=2))
    sup.on_threat(0.0, _coming(0.3))
    assert sup.mode is Mode.LEANING and sup.stiffness is Stiffness.NOMINAL
    sup.on_tick(0.01, 0, lean_error_m=0.05, com_speed_mps=0.2, stiffness_restored=True)
    assert sup.mode is Mode.LEANING
    sup.on_tick(0.02, 0, lean_error_m=0.005, com_speed_mps=0.0, stiffness_restored=True)
    assert sup.mode is Mode.BRACED and sup.stiffness is Stiffness.LOW
    sup.on_tick(0.03, +1, **QUIET)
    assert sup.mode is Mode.ABSORBING and sup.stiffness is Stiffness.LOW
    sup.on_tick(0.04, -1, **QUIET)
    assert sup.mode is Mode.ABSORBING  # one converging sample is not enough
    sup.on_tick(0.05, -1, lean_error_m=1.0, com_speed_mps=0.3, stiffness_restored=False)
    assert sup.mode is Mode.RECOVERING and sup.posture is Posture.BALANCED
    assert sup.stiffness is Stiffness.RISING
    sup.on_tick(0.06, -1, lean_error_m=1.0, com_speed_mps=0.3, stiffness_restored=True)
    assert sup.mode is Mode.RECOVERING  # still moving
    sup.on_tick(0.07, 0, lean_error_m=1.0, com_speed_mps=0.001, stiffness_restored=True)
    assert sup.mode is Mode.SETTLED
    modes = [(t.source, t.target) for t in sup.transitions]
    assert modes == [
        (Mode.IDLE, Mode.TRACKING),
        (Mode.TRACKING, Mode.LEANING),
        (Mode.LEANING, Mode.BRACED),
        (Mode.BRACED, Mode.ABSORBING),
        (Mode.ABSORBING, Mode.RECOVERING),
        (Mode.RECOVERING, Mode.SETTLED),
    ]
    assert all(t.cause for t in sup.transitions)


def test_blind_balancing_ignores_ball_estimates_and_reacts_to_energy_only():
    sup = Supervisor(vision=False)
    sup.on_threat(0.0, _coming(0.1))
    assert sup.mode is Mode.IDLE
    sup.on_tick(0.01, +1, **QUIET)
    assert sup.mode is Mode.ABSORBING and sup.posture is Posture.BALANCED


@pytest.mark.parametrize(("gamma", "t_res"), [(0.8, 0.4), (0.5, 0.45), (0.9, 0.9)])
def test_eq_16_holds_when_the_supervisor_triggers(gamma, t_res):
    """The supervisor triggers on eq. 17; eq. 16 (`reaches_in_time`, reference
    implementation) then holds, the lean reached before the impact, wherever successive
    estimates' t_B are closer than the margin (1 / gamma_M - 1) t_res (here 0.08 s apart)."""
    sup = Supervisor(SupervisorConfig(gamma_m=gamma))
    t_b = math.inf
    for k in range(100):
        t = 0.04 * k
        t_b = time_to_impact(max(3.0 - 2.0 * t, 0.0), 2.0)
        sup.on_threat(t, _coming(t_b, t_res))
        if sup.mode is Mode.LEANING:
            break
    assert sup.mode is Mode.LEANING and reaches_in_time(t_res, t_b)
