"""Paper 001 Experiment #3 on its own scenario, short: a human blocks the walking robot's
upper body (a stiff horizontal spring-damper, `WalkWorld.blocking_force`), and the joint
torque loop that the epsilon ablation runs through (`actuator.TorqueLoop`)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from optobal.controllers.biped_efsm.actuator import TorqueLoop, step_overshoot
from optobal.controllers.biped_efsm.params import BLOCK_STIFFNESS_N_M
from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.controllers.biped_efsm.walk import run_walk
from optobal.errors import ConfigError

#: The hand engages at the first right-foot SSA (the second footstep) and blocks for the
#: paper's ~2 s; the cap leaves time for two footsteps after the release.
SHORT_BLOCK = WalkScenario(task="block", steps=5, onset_s=0.0, duration_s=5.5, seed=1)


@pytest.fixture(scope="module")
def blocked():
    return run_walk(SHORT_BLOCK)


def test_while_blocked_the_ssa_holds_and_the_com_stands_still(blocked) -> None:
    """Sec. VI-C: "the CoM's velocity reduces to approximately zero" and "the SSA-state
    cannot be terminated because it cannot satisfy the termination criterion"."""
    m = blocked.metrics
    assert str(blocked.outcome) == "survived", blocked.reason
    assert m["block_engaged_s"] == pytest.approx(SHORT_BLOCK.push_duration_s, abs=0.01)
    assert m["block_ssa_fraction"] == 1.0
    assert m["block_com_speed_max_m_s"] < 0.01


def test_the_blocking_force_is_the_lipm_equilibrium_of_the_ssa_cop(blocked) -> None:
    """The hand balances the CoM force the SSA generates: with the CoM at rest eq. 1
    gives m g (x_m - x_p^des) / z. A human only pushes: the hand never pulls."""
    m = blocked.metrics
    assert m["block_force_median_n"] > 10.0  # it does hold the robot back
    assert m["block_force_median_n"] == pytest.approx(m["block_force_lipm_median_n"], rel=0.15)
    assert m["block_pull_max_n"] < 1.0
    # stiff: the trunk gives way by a few millimetres only
    assert m["block_force_max_n"] / BLOCK_STIFFNESS_N_M < 0.003


def test_after_the_release_walking_resumes(blocked) -> None:
    """Sec. VI-C: "after the release, the robot resumes walking": the blocked SSA ends
    with a landing, and the next footsteps follow."""
    s, m = blocked.series, blocked.metrics
    release = s["t"][s["hold"] > 0.0][-1]
    after = s["state"][s["t"] > release]
    assert "DS" in after and "SSD" in after
    assert m["steps_after_release"] >= 2


def test_the_torque_loop_settles_on_the_reference_with_the_second_order_overshoot() -> None:
    dt, zeta, f = 0.001, 0.3, 20.0
    loop = TorqueLoop(2, f, zeta, delay_s=0.003, period_s=dt)
    loop.reset(np.zeros(2))
    ref = np.array([10.0, -4.0])
    out = np.array([loop.step(ref) for _ in range(2000)])  # (T, 2)
    assert np.all(out[:3] == 0.0)  # three periods of delay
    assert np.any(out[3] != 0.0)
    assert out[-1] == pytest.approx(ref, rel=1e-6)
    peak = out[:, 0].max() / ref[0] - 1.0
    assert peak == pytest.approx(step_overshoot(zeta), abs=0.01)
    # it rings at the damped natural frequency: the first peak at pi / omega_d
    t_peak = (np.argmax(out[:, 0]) - 3 + 1) * dt
    assert t_peak == pytest.approx(math.pi / (2 * math.pi * f * math.sqrt(1 - zeta**2)), abs=dt)


def test_the_torque_loop_starts_at_rest_on_its_first_reference() -> None:
    """`WalkWorld` resets the loop with the first reference: no start-up step."""
    scenario = WalkScenario(task="stand", duration_s=0.3, torque_bandwidth_hz=30.0)
    r = run_walk(scenario)
    assert str(r.outcome) == "survived", r.reason
    ref, applied = r.series["torque"], r.series["torque_applied"]
    assert np.abs(ref[0]).max() < 150.0  # inside every joint's limit: applied unclipped
    assert np.allclose(applied[0], ref[0], atol=1e-6)
    assert not np.allclose(applied[-1], ref[-1], atol=1e-6)  # later it lags the reference


@pytest.mark.parametrize(
    ("values", "field"),
    [({"torque_bandwidth_hz": 0.0}, "torque_bandwidth_hz"),
     ({"torque_damping_ratio": -1.0}, "torque_damping_ratio"),
     ({"torque_delay_s": 0.5}, "torque_delay_s"),
     ({"task": "obstacle", "disturbance": "block"}, "disturbance")],
)  # fmt: skip
def test_bad_block_and_torque_loop_fields_raise_naming_the_field(values, field) -> None:
    with pytest.raises(ConfigError, match=field):
        WalkScenario(**values)
