"""Paper 004: the standing scenario (config, disturbances, outcome, metrics, summary, CLI)."""

from __future__ import annotations

import json
import math

import mujoco
import numpy as np
import pytest

from optobal.cli import build_parser, main
from optobal.controllers.biped_force_distribution import (
    command,
    metrics,
    paper,
    params,
    stand,
    world,
)
from optobal.controllers.biped_force_distribution.controller import CONTROLLERS
from optobal.controllers.biped_force_distribution.scenario import (
    DEFAULT_DROP_HEIGHT_M,
    PAPER_PUSH_IMPULSE_N_S,
    StandConfig,
)
from optobal.controllers.biped_force_distribution.stand import StandResult, run_job, run_stand
from optobal.errors import ConfigError
from optobal.robots import biped_force_distribution as facts
from optobal.runs.identity import scenario_hash
from optobal.sim.scene import ball_mass_scaled_to

SUMMARY_KEYS = {
    "robot", "controller", "scenario", "scenario_hash", "outcome", "reason", "metrics",
    "wall_time_s", "sim_time_s",
}  # fmt: skip


#: A push at 0.5 s, watched 1.5 s: the peak errors come ~0.3 s after the push.
PUSH_ONSET_S, PUSH_RUN_S = 0.5, 2.0


def _push(azimuth_deg: float, impulse_n_s: float) -> StandResult:
    return run_stand(StandConfig(disturbance="push", azimuth_deg=azimuth_deg,
                                 push_impulse_n_s=impulse_n_s, onset_s=PUSH_ONSET_S,
                                 duration_s=PUSH_RUN_S))  # fmt: skip


@pytest.fixture(scope="module")
def front_push() -> StandResult:
    """The paper's push as we read it (the default) from the front."""
    return run_stand(StandConfig(disturbance="push", onset_s=PUSH_ONSET_S, duration_s=PUSH_RUN_S))


@pytest.fixture(scope="module")
def back_push() -> StandResult:
    return _push(180.0, PAPER_PUSH_IMPULSE_N_S)


def _short(seed: int) -> StandResult:
    return run_stand(
        StandConfig(disturbance="push", azimuth_deg=180.0, onset_s=0.1, duration_s=0.4, seed=seed)
    )


# ---- configuration --------------------------------------------------------------------


def test_an_unknown_disturbance_is_rejected_with_the_allowed_names():
    with pytest.raises(ConfigError, match=r"disturbance='front'.*none, push, ball"):
        StandConfig(disturbance="front")


def test_a_push_takes_an_impulse_or_a_force_but_not_both():
    with pytest.raises(ConfigError, match=r"push_impulse_n_s.*exactly one"):
        StandConfig(disturbance="push", push_impulse_n_s=1.0, push_force_n=10.0)
    assert StandConfig(disturbance="push", push_force_n=10.0).push_force_profile_n == 10.0


def test_the_ball_is_not_released_so_it_cannot_jitter():
    with pytest.raises(ConfigError, match="release_jitter"):
        StandConfig(disturbance="ball", release_jitter=True)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("push_impulse_n_s", -1.0),
        ("duration_s", 0.0),
        ("push_duration_s", 0.0),
        ("push_duration_s", 2.0),
        ("seed", -1),
        ("joint_noise_rad", 0.1),
        ("ball_mass_kg", 0.0),
        ("drop_height_m", -0.1),
        ("azimuth_deg", math.inf),
        ("controller", "mpc"),
        ("robot", "coman"),
    ],
)
def test_out_of_range_values_are_rejected_with_their_name(field, value):
    with pytest.raises(ConfigError, match=field):
        StandConfig(disturbance="push", **{field: value})


def test_a_ball_dropped_from_above_its_pivot_is_rejected():
    with pytest.raises(ConfigError, match=r"drop_height_m=1.5.*rod length"):
        StandConfig(disturbance="ball", drop_height_m=1.5)


def test_a_disturbance_after_the_end_of_the_run_is_rejected():
    with pytest.raises(ConfigError, match="onset_s"):
        StandConfig(disturbance="push", onset_s=9.0, duration_s=8.0)
    StandConfig(onset_s=9.0, duration_s=8.0)  # quiet standing: no onset to come


def test_non_positive_distribution_weights_are_rejected_by_name():
    weights = list(params.TABLE1_WEIGHTS)
    weights[4] = 0.0
    with pytest.raises(ConfigError, match="w5"):
        params.ForceDistributionParams(weights=tuple(weights))


def test_defaults_resolve_per_kind_and_the_hash_is_the_jobs_hash():
    push = StandConfig(disturbance="push")
    ball = StandConfig(disturbance="ball")
    assert push.push_impulse_n_s == PAPER_PUSH_IMPULSE_N_S and push.push_force_n is None
    assert ball.drop_height_m == DEFAULT_DROP_HEIGHT_M and ball.push_impulse_n_s is None
    assert StandConfig().disturbance == "none"
    assert push.hash() == scenario_hash(push.to_dict())
    assert push.hash() != ball.hash()
    same = StandConfig(disturbance="push", push_impulse_n_s=PAPER_PUSH_IMPULSE_N_S)
    assert same.hash() == push.hash()
    assert StandConfig(duration_s=2).to_dict()["duration_s"] == 2.0  # a float, same hash


def test_ball_mass_is_the_humanoids_six_kilograms_scaled_to_body_mass():
    assert StandConfig().ball_mass_kg == ball_mass_scaled_to(facts.TOTAL_MASS_KG)
    assert StandConfig().ball_mass_kg == pytest.approx(6.0 * 21.446 / 31.2)


def test_azimuths_name_the_papers_front_back_and_side_exactly():
    for azimuth, direction in ((0.0, [1, 0, 0]), (180.0, [-1, 0, 0]), (90.0, [0, 1, 0])):
        assert StandConfig(azimuth_deg=azimuth).source_direction.tolist() == direction


def test_from_dict_coerces_text_completes_a_partial_dict_and_refuses_unknown_keys():
    values = {"disturbance": "push", "seed": "3", "push_impulse_n_s": "1.5", "azimuth_deg": "90"}
    full = StandConfig.from_dict(values, coerce=True).to_dict()
    assert full["seed"] == 3 and full["push_impulse_n_s"] == 1.5 and full["azimuth_deg"] == 90.0
    assert set(full) == set(StandConfig.defaults())
    assert StandConfig.from_dict(full).to_dict() == full
    with pytest.raises(ConfigError, match="level"):
        StandConfig.from_dict({"level": "low"})


# ---- pure metrics and geometry ----------------------------------------------------------


def test_zmp_samples_off_the_ground_or_outside_count_as_outside():
    domain = metrics.support_rectangle(0.09, 0.05, 0.105)
    np.testing.assert_allclose(domain, [[-0.09, 0.09], [-0.155, 0.155]])
    zmp = np.array([[0.0, 0.0], [0.045, 0.0], [np.nan, np.nan], [0.1, 0.0]])
    m = metrics.zmp_metrics(zmp, domain)
    assert m["zmp_inside_fraction"] == 0.5
    assert m["zmp_peak_x_m"] == pytest.approx(0.1)
    assert m["zmp_peak_excursion_fraction"] == pytest.approx(0.1 / 0.09)


def test_settling_time_is_when_the_error_last_leaves_the_band():
    t = np.arange(10) * 0.1
    err = np.array([0, 0, 0.01, 0.02, 0.01, 0.004, 0.002, 0.001, 0, 0])
    assert metrics.settling_time(t, err, 0.2, 0.003) == pytest.approx(0.4)
    assert metrics.settling_time(t, np.zeros(10), 0.2, 0.003) == 0.0
    assert math.isnan(metrics.settling_time(t, np.full(10, 0.01), 0.2, 0.003))


def test_the_strike_point_is_on_the_trunk_front_face_at_com_height():
    model = mujoco.MjModel.from_xml_path(str(facts.SCENE_XML))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(facts.HOME_KEY).id)
    mujoco.mj_forward(model, data)
    trunk = model.body(facts.TRUNK_BODY).id
    com = data.subtree_com[trunk].copy()
    body, point = world.strike_point(model, data, com, np.array([1.0, 0.0, 0.0]))
    assert body == trunk
    assert point[0] == pytest.approx(data.xpos[trunk, 0] + 0.075, abs=1e-6)  # box half-depth
    assert point[1:] == pytest.approx(com[1:], abs=1e-9)


def test_the_pendulum_model_takes_the_scenarios_ball_and_rod():
    config = StandConfig(disturbance="ball", ball_mass_kg=3.0, ball_radius_m=0.08, rod_length_m=0.8)
    model = world.load_model(config)
    ball = model.geom("ball")
    assert model.body_mass[ball.bodyid[0]] == pytest.approx(3.0 + 0.001)  # ball + rod
    assert ball.size[0] == pytest.approx(0.08) and ball.pos[2] == pytest.approx(-0.8)


# ---- runs -------------------------------------------------------------------------------


def test_same_seed_gives_an_identical_run_and_another_seed_a_different_start():
    a, b, c = _short(1), _short(1), _short(2)
    assert a.summary()["metrics"] == pytest.approx(b.summary()["metrics"], nan_ok=True)
    for key in a.trace:
        np.testing.assert_array_equal(a.trace[key], b.trace[key])
    assert not np.array_equal(a.trace["com_error_m"], c.trace["com_error_m"])


def _within_bound(result: StandResult) -> bool:
    m = result.metrics
    return (m["com_error_max_m"] <= metrics.PAPER_COM_BOUND_M
            and m["angle_error_max_rad"] <= metrics.PAPER_ANGLE_BOUND_RAD)  # fmt: skip


def test_the_bound_holds_at_the_papers_push_from_the_front_and_the_back(front_push, back_push):
    """Paper sec. 4: CoM within +-0.03 m, body angles within +-0.04 rad, under the front
    (Fig. 7a) and back (Fig. 7b) disturbances; the push is the default, delivered whole."""
    for result in (front_push, back_push):
        assert result.outcome == "survived"
        assert result.metrics["delivered_impulse_n_s"] == pytest.approx(PAPER_PUSH_IMPULSE_N_S)
        assert _within_bound(result)
    # pushed from the front the CoM goes back (-x) first, from the back forward (+x)
    peak_x = front_push.metrics["com_error_max_x_m"]
    assert front_push.trace["com_error_m"][:, 0].min() == pytest.approx(-peak_x)
    assert back_push.trace["com_error_m"][:, 0].max() == back_push.metrics["com_error_max_x_m"]


@pytest.mark.parametrize("azimuth_deg", [0.0, 180.0])
def test_ten_percent_above_the_papers_push_the_bound_is_exceeded(azimuth_deg):
    """The stated push is the bound's limit, not a fraction of it: the peak errors grow
    with the push, so 10 % more breaks the bound (the robot still stands)."""
    result = _push(azimuth_deg, 1.1 * PAPER_PUSH_IMPULSE_N_S)
    assert result.outcome == "survived"
    assert not _within_bound(result)


def test_below_the_sole_edge_the_peak_errors_grow_in_proportion_to_the_push(back_push):
    """A linear closed loop while the ZMP stays on the soles: half the push, half the peak
    CoM and body-angle errors; at the paper's push, no less than twice the half push's."""
    quarter, half = (_push(180.0, f * PAPER_PUSH_IMPULSE_N_S) for f in (0.25, 0.5))
    for result in (quarter, half):
        assert result.metrics["zmp_inside_fraction"] == 1.0
    for key in ("com_error_max_x_m", "pitch_error_max_rad"):
        assert half.metrics[key] == pytest.approx(2.0 * quarter.metrics[key], rel=0.05)
        assert back_push.metrics[key] >= 2.0 * half.metrics[key] * 0.98  # no less than linear


def test_the_com_recovers_at_least_as_fast_as_the_papers_designed_loop():
    """Fig. 7: "The COMs recovered". The reduced model (eq. 28) under eq. 38 with Table 1's
    K11 = 1, K12 = 2 keeps T e^(1-T) of its peak after T; the back push of Fig. 7b at 4 s
    leaves 4 s of the paper's 8 s window."""
    config = StandConfig(disturbance="push", azimuth_deg=180.0, onset_s=1.0, duration_s=5.0)
    row = paper.recovery_row("back", run_stand(config).metrics, 4.0)
    assert row.reproduced and 0.0 < row.ours


def test_the_designed_loop_keeps_t_e_to_the_one_minus_t_of_its_peak():
    for t in (1.0, 3.0, 4.0):
        assert paper.designed_recovery_fraction(1.0, 2.0, t) == pytest.approx(
            t * math.exp(1.0 - t), rel=1e-6
        )
    # an underdamped loop of the same stiffness swings back sooner, an overdamped one later
    assert paper.designed_recovery_fraction(1.0, 1.0, 3.0) < paper.designed_recovery_fraction(
        1.0, 2.0, 3.0) < paper.designed_recovery_fraction(1.0, 4.0, 3.0)  # fmt: skip


def test_a_row_is_reproduced_exactly_up_to_the_papers_bound():
    at = {"com_error_max_m": metrics.PAPER_COM_BOUND_M,
          "angle_error_max_rad": metrics.PAPER_ANGLE_BOUND_RAD}  # fmt: skip
    assert all(row.reproduced for row in paper.bound_rows("run", at))
    over = {**at, "angle_error_max_rad": 1.01 * metrics.PAPER_ANGLE_BOUND_RAD}
    assert [row.reproduced for row in paper.bound_rows("run", over)] == [True, False]
    assert paper.zmp_row("run", {"zmp_inside_fraction": 1.0}).reproduced
    assert not paper.zmp_row("run", {"zmp_inside_fraction": 0.999}).reproduced


def test_the_stated_push_is_the_limit_only_within_one_rounding_step():
    assert paper.at_limit(6.9, 6.914, 6.953, 0.1)
    assert not paper.at_limit(6.9, 7.2, 7.3, 0.1)  # the limit moved up: no longer the limit
    assert not paper.at_limit(6.9, 6.5, 6.6, 0.1)  # the bound breaks below the stated push


def test_the_summary_has_the_runners_shape(front_push):
    s = front_push.summary()
    assert set(s) == SUMMARY_KEYS
    assert s["robot"] == facts.ROBOT and s["controller"] in CONTROLLERS
    assert s["outcome"] == front_push.outcome and s["reason"] == front_push.reason
    assert all(isinstance(v, (str, int, float, bool, type(None))) for v in s["scenario"].values())
    assert s["scenario_hash"] == scenario_hash(s["scenario"])
    assert s["metrics"] and all(type(v) is float for v in s["metrics"].values())
    assert s["sim_time_s"] == pytest.approx(PUSH_RUN_S) and s["wall_time_s"] > 0.0


def test_a_hard_push_fells_it_and_the_run_goes_on_a_while_after_the_fall():
    result = run_stand(
        StandConfig(disturbance="push", push_impulse_n_s=15.0, onset_s=0.2, duration_s=2.0)
    )
    assert result.outcome == "fell" and "foot tipped" in result.reason
    assert result.trace["time_s"][-1] == pytest.approx(result.outcome_time_s + 0.2 - 0.001)
    assert result.sim_time_s < 2.0


def test_after_a_diverged_step_no_hook_acts_any_more():
    run = stand._StandRun(StandConfig(duration_s=0.05))
    mujoco.mj_step1(run.model, run.data)
    run.tick(0)
    run.record(0)
    run.actuate(0)
    run.data.qvel[0] = np.nan
    run.physics()
    assert run.judged is not None and run.judged.outcome == "diverged" and run.halted
    assert run.verdict(1) is run.judged
    time_s, rows = run.data.time, len(run.rows["time_s"])
    for hook in (run.disturbance, run.tick, run.record, run.actuate):
        hook(1)
    run.physics()
    assert run.data.time == time_s and len(run.rows["time_s"]) == rows == 1
    assert len(run.rows["disturbance_force_n"]) == rows


def test_the_ball_arrives_at_the_pendulum_speed_and_hands_over_about_its_momentum():
    config = StandConfig(disturbance="ball", drop_height_m=0.05, onset_s=0.1, duration_s=0.4)
    result = run_stand(config)
    speed = math.sqrt(2 * 9.81 * 0.05)
    momentum = config.ball_mass_kg * speed
    reduced = config.ball_mass_kg * 21.446 / (config.ball_mass_kg + 21.446)
    m = result.metrics
    assert m["impact_speed_m_s"] == pytest.approx(speed)
    # between a perfectly inelastic hit (reduced mass) and a full stop plus rebound
    assert reduced * speed * 0.9 < m["delivered_impulse_n_s"] < 2.0 * momentum
    force = result.trace["disturbance_force_n"]
    assert force[:, 0].min() < -100.0 and force[:, 0].max() <= 1e-9  # pushes toward -x only


def test_the_balls_force_is_the_solved_contact_force_whatever_ran_before():
    """Read after mj_step2, the ball's force is this step's solution: it does not depend on
    what earlier runs left in MuJoCo's memory (read before mj_step2 it did)."""
    config = StandConfig(disturbance="ball", drop_height_m=0.3, onset_s=0.05, duration_s=0.1)
    first = run_stand(config)
    run_stand(
        StandConfig(disturbance="ball", azimuth_deg=90.0, drop_height_m=0.6, onset_s=0.05,
                    duration_s=0.1)
    )  # fmt: skip
    again = run_stand(config)
    force = first.trace["disturbance_force_n"]
    np.testing.assert_array_equal(force, again.trace["disturbance_force_n"])
    assert np.linalg.norm(force, axis=1).max() < 2000.0  # no stray constraint forces


def test_run_job_returns_the_summary_of_the_completed_scenario():
    s = run_job(StandConfig(duration_s=0.05).to_dict())
    assert set(s) == SUMMARY_KEYS
    assert s["scenario"] == StandConfig.from_dict({"duration_s": 0.05}).to_dict()


# ---- the command ------------------------------------------------------------------------


def test_the_command_line_offers_stand_for_this_robot():
    parser = build_parser()
    args = parser.parse_args(["stand", "--disturbance", "push"])
    assert args.func is command.cmd_stand and args.disturbance == "push"
    assert args.joint_noise is None  # every default is the scenario's
    with pytest.raises(SystemExit):  # one robot stands: no single-choice --robot option
        parser.parse_args(["stand", "--robot", facts.ROBOT])


def test_stand_writes_its_result_and_refuses_to_overwrite_it_without_force(tmp_path, capsys):
    out = tmp_path / "run"
    argv = ["stand", "--disturbance", "push", "--azimuth", "90", "--onset", "0.05",
            "--duration", "0.15", "--joint-noise", "0", "--out", str(out), "--json"]  # fmt: skip
    assert main(argv) == 0
    printed = json.loads(capsys.readouterr().out)
    saved = json.loads((out / "result.json").read_text())
    assert saved == printed and (out / "stand.png").is_file()
    assert saved["scenario"]["azimuth_deg"] == 90.0 and saved["scenario"]["joint_noise_rad"] == 0.0
    assert main(argv) == 2  # result.json exists
    assert "--force" in capsys.readouterr().err
    assert main([*argv, "--force"]) == 0


def test_stand_refuses_an_unknown_disturbance_by_name_and_leaves_no_folder(tmp_path, capsys):
    out = tmp_path / "never"
    assert main(["stand", "--disturbance", "left", "--out", str(out)]) == 2
    assert "disturbance='left'" in capsys.readouterr().err
    assert not out.exists()
