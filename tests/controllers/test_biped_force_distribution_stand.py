"""Paper 004: the standing scenario (config, disturbances, outcome, metrics, summary, CLI)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from optobal.cli import build_parser
from optobal.controllers.biped_force_distribution import controller as bfd
from optobal.controllers.biped_force_distribution import stand
from optobal.errors import ConfigError
from optobal.runs.identity import scenario_hash

SUMMARY_KEYS = {
    "robot", "controller", "scenario", "scenario_hash", "outcome", "reason", "metrics",
    "wall_time_s", "sim_time_s",
}  # fmt: skip


@pytest.fixture(scope="module")
def front_push() -> stand.StandResult:
    """The default front impulse (2.5 N s) at 0.5 s, watched for 2 s."""
    config = stand.StandConfig(disturbance="front", disturbance_time_s=0.5, duration_s=2.0)
    return stand.run_stand(config)


def _short(seed: int) -> stand.StandResult:
    return stand.run_stand(
        stand.StandConfig(disturbance="back", disturbance_time_s=0.1, duration_s=0.4, seed=seed)
    )


# ---- configuration --------------------------------------------------------------------


def test_an_unknown_disturbance_is_rejected_with_the_allowed_names():
    with pytest.raises(ConfigError, match=r"disturbance='left'.*none, front, back, side"):
        stand.StandConfig(disturbance="left")


def test_an_unknown_kind_is_rejected_with_the_allowed_names():
    with pytest.raises(ValueError, match=r"kind='hammer'.*impulse, ball"):
        stand.StandConfig(disturbance="front", kind="hammer")


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("magnitude", -1.0),
        ("duration_s", 0.0),
        ("push_duration_s", 0.0),
        ("seed", -1),
        ("joint_noise_rad", 0.1),
        ("ball_mass_kg", 0.0),
        ("controller", "mpc"),
    ],
)
def test_out_of_range_values_are_rejected_with_their_name(field, value):
    with pytest.raises(ConfigError, match=field):
        stand.StandConfig(disturbance="front", **{field: value})


def test_a_ball_dropped_from_above_its_pivot_is_rejected():
    with pytest.raises(ConfigError, match=r"magnitude=1.5.*rod length"):
        stand.StandConfig(disturbance="front", kind="ball", magnitude=1.5)


def test_a_disturbance_after_the_end_of_the_run_is_rejected():
    with pytest.raises(ConfigError, match="disturbance_time_s"):
        stand.StandConfig(disturbance="back", disturbance_time_s=9.0, duration_s=8.0)


def test_non_positive_distribution_weights_are_rejected_by_name():
    weights = list(bfd.TABLE1_WEIGHTS)
    weights[4] = 0.0
    with pytest.raises(ValueError, match="w5"):
        bfd.ForceDistributionParams(weights=tuple(weights))


def test_defaults_resolve_per_kind_and_the_hash_is_the_jobs_hash():
    impulse = stand.StandConfig(disturbance="front")
    ball = stand.StandConfig(disturbance="front", kind="ball")
    assert impulse.magnitude == stand.DEFAULT_IMPULSE_N_S
    assert ball.magnitude == stand.DEFAULT_DROP_HEIGHT_M
    assert stand.StandConfig().magnitude == 0.0
    assert impulse.hash() == scenario_hash(impulse.to_dict())
    assert impulse.hash() != ball.hash()
    assert stand.StandConfig(disturbance="front").hash() == impulse.hash()


def test_ball_mass_is_the_humanoids_six_kilograms_scaled_to_body_mass():
    assert stand.BALL_MASS_KG == pytest.approx(6.0 * 21.446 / 31.2)


def test_scenario_from_dict_completes_a_partial_dict_and_refuses_unknown_keys():
    full = stand.scenario_from_dict({"disturbance": "side", "seed": "3", "magnitude": "1.5"})
    assert full["seed"] == 3 and full["magnitude"] == 1.5
    assert set(full) == set(stand.PARAMETERS)
    assert stand.scenario_from_dict(full) == full
    with pytest.raises(ConfigError, match="level"):
        stand.scenario_from_dict({"level": "low"})


# ---- pure metrics and geometry ----------------------------------------------------------


def test_zmp_samples_off_the_ground_or_outside_count_as_outside():
    domain = stand.support_rectangle(0.09, 0.05, 0.105)
    np.testing.assert_allclose(domain, [[-0.09, 0.09], [-0.155, 0.155]])
    zmp = np.array([[0.0, 0.0], [0.045, 0.0], [np.nan, np.nan], [0.1, 0.0]])
    m = stand.zmp_metrics(zmp, domain)
    assert m["zmp_inside_fraction"] == 0.5
    assert m["zmp_peak_x_m"] == pytest.approx(0.1)
    assert m["zmp_peak_excursion_fraction"] == pytest.approx(0.1 / 0.09)


def test_settling_time_is_when_the_error_last_leaves_the_band():
    t = np.arange(10) * 0.1
    err = np.array([0, 0, 0.01, 0.02, 0.01, 0.004, 0.002, 0.001, 0, 0])
    assert stand.settling_time(t, err, 0.2, 0.003) == pytest.approx(0.4)
    assert stand.settling_time(t, np.zeros(10), 0.2, 0.003) == 0.0
    assert math.isnan(stand.settling_time(t, np.full(10, 0.01), 0.2, 0.003))


def test_the_strike_point_is_on_the_trunk_front_face_at_com_height():
    model = mujoco.MjModel.from_xml_path(str(stand.SCENE_XML))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(bfd.HOME_KEY).id)
    mujoco.mj_forward(model, data)
    trunk = model.body(bfd.TRUNK_BODY).id
    com = data.subtree_com[trunk].copy()
    body, point = stand.strike_point(model, data, com, np.array([1.0, 0.0, 0.0]))
    assert body == trunk
    assert point[0] == pytest.approx(data.xpos[trunk, 0] + 0.075, abs=1e-6)  # box half-depth
    assert point[1:] == pytest.approx(com[1:], abs=1e-9)


# ---- runs -------------------------------------------------------------------------------


def test_same_seed_gives_an_identical_run_and_another_seed_a_different_start():
    a, b, c = _short(1), _short(1), _short(2)
    assert a.summary()["metrics"] == pytest.approx(b.summary()["metrics"], nan_ok=True)
    for key in a.trace:
        np.testing.assert_array_equal(a.trace[key], b.trace[key])
    assert not np.array_equal(a.trace["com_error_m"], c.trace["com_error_m"])


def test_a_front_impulse_of_the_default_size_is_survived_within_the_papers_bounds(front_push):
    m = front_push.metrics
    assert front_push.outcome == "survived"
    assert m["delivered_impulse_n_s"] == pytest.approx(stand.DEFAULT_IMPULSE_N_S)
    assert 0.003 < m["com_error_max_x_m"] < stand.PAPER_COM_BOUND_M  # felt, and bounded
    assert m["angle_error_max_rad"] < stand.PAPER_ANGLE_BOUND_RAD
    assert m["zmp_inside_fraction"] == 1.0
    # pushed from the front, the CoM goes back (-x) before it comes back
    assert front_push.trace["com_error_m"][:, 0].min() < -0.003


def test_the_summary_has_the_runners_shape(front_push):
    s = front_push.summary()
    assert set(s) == SUMMARY_KEYS
    assert s["robot"] == stand.ROBOT and s["controller"] in stand.CONTROLLERS
    assert s["outcome"] in ("survived", "fell", "diverged") and isinstance(s["reason"], str)
    assert all(isinstance(v, (str, int, float, bool)) for v in s["scenario"].values())
    assert s["scenario_hash"] == scenario_hash(s["scenario"])
    assert s["metrics"] and all(type(v) is float for v in s["metrics"].values())
    assert s["sim_time_s"] == pytest.approx(2.0) and s["wall_time_s"] > 0.0


def test_the_ball_arrives_at_the_pendulum_speed_and_hands_over_about_its_momentum():
    config = stand.StandConfig(
        disturbance="front", kind="ball", magnitude=0.05, disturbance_time_s=0.1, duration_s=0.4
    )
    result = stand.run_stand(config)
    speed = math.sqrt(2 * 9.81 * 0.05)
    momentum = config.ball_mass_kg * speed
    reduced = config.ball_mass_kg * 21.446 / (config.ball_mass_kg + 21.446)
    m = result.metrics
    assert m["impact_speed_m_s"] == pytest.approx(speed)
    # between a perfectly inelastic hit (reduced mass) and a full stop plus rebound
    assert reduced * speed * 0.9 < m["delivered_impulse_n_s"] < 2.0 * momentum
    force = result.trace["disturbance_force_n"]
    assert force[:, 0].min() < -100.0 and force[:, 0].max() <= 1e-9  # pushes toward -x only


def test_run_job_returns_the_summary_of_the_completed_scenario():
    s = stand.run_job({"duration_s": 0.05})
    assert set(s) == SUMMARY_KEYS
    assert s["scenario"] == stand.scenario_from_dict({"duration_s": 0.05})


def test_the_command_line_offers_stand_for_this_robot_and_refuses_unknown_disturbances():
    parser = build_parser()
    args = parser.parse_args(["stand", "--robot", stand.ROBOT, "--disturbance", "back"])
    assert args.func is stand.cmd_stand and args.disturbance == "back"
    with pytest.raises(SystemExit):
        parser.parse_args(["stand", "--disturbance", "left"])
