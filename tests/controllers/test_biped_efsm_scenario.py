"""Paper 001's scenario on the E-FSM biped: the job, validation, defaults per task and
disturbance kind, the push profile, and the ball placed from the scenario."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from optobal.controllers.biped_efsm.job import JOB
from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.controllers.biped_efsm.walk import run_walk
from optobal.controllers.biped_efsm.world import WalkWorld
from optobal.errors import ConfigError
from optobal.robots import biped_efsm as facts

NO_EPSILON = "efsm-oswbc-no-epsilon"


def test_the_job_completes_a_scenario_flat_and_runs_it() -> None:
    assert tuple(JOB.controllers) == (
        "efsm-oswbc", "efsm-oswbc-vision", NO_EPSILON, "efsm-oswbc-hold-swing"
    )
    full = JOB.scenario({"controller": NO_EPSILON, "task": "push"})
    assert full["disturbance"] == "push" and full["steps"] == 14 and full["robot"] == "biped_efsm"
    assert full["push_force_n"] == 75.0 and full["onset_s"] == 2.5 and full["azimuth_deg"] == 90
    assert "epsilon" not in full and "scenario" not in full
    assert JOB.scenario(full) == full
    # "none" given as text is the kind none, not the task's default (the push)
    assert JOB.scenario({"task": "push", "disturbance": "none"})["disturbance"] == "none"
    assert JOB.describe()["parameters"]["disturbance"] == "task"
    with pytest.raises(ConfigError, match="controller"):
        JOB.scenario({"controller": "mpc"})
    with pytest.raises(ConfigError, match="epsilon"):  # the controller decides it
        JOB.scenario({"epsilon": False})
    with pytest.raises(ConfigError, match="speed"):
        JOB.scenario({"speed": 1.0})
    text = JOB.scenario({"steps": "2", "duration_s": "0.3", "drop_height_m": "0.05"})
    assert text["steps"] == 2 and text["duration_s"] == 0.3 and text["drop_height_m"] == 0.05
    row = JOB.run(JOB.scenario({"task": "stand", "duration_s": 0.05}))
    assert row["controller"] == "efsm-oswbc" and row["scenario"]["task"] == "stand"
    assert row["outcome"] == "survived"


@pytest.mark.parametrize(
    ("values", "field"),
    [({"task": "moonwalk"}, "task"), ({"disturbance": "earthquake"}, "disturbance"),
     ({"disturbance": "pendulum"}, "disturbance"), ({"steps": -1}, "steps"),
     ({"seed": -3}, "seed"), ({"duration_s": 0.0}, "duration_s"),
     ({"drop_height_m": 2.0}, "drop_height_m"), ({"r_m": 0.0}, "r_m"),
     ({"controller": "efsm_oswbc"}, "controller"), ({"robot": "coman"}, "robot"),
     ({"ball_mass_kg": 0.0}, "ball_mass_kg"), ({"catch_ball": "yes"}, "catch_ball"),
     ({"task": "obstacle", "disturbance": "ball"}, "disturbance"),
     ({"task": "push", "push_force_n": 600.0}, "push_force_n"),
     ({"task": "push", "push_force_n": 75.0, "push_impulse_n_s": 30.0}, "push_impulse_n_s"),
     ({"task": "push", "push_duration_s": 0.0}, "push_duration_s")],
)  # fmt: skip
def test_bad_scenario_raises_config_error_naming_the_field(values: dict, field: str) -> None:
    with pytest.raises(ConfigError, match=field):
        WalkScenario(**values)


def test_defaults_resolve_per_task_and_kind_and_the_hash_is_stable() -> None:
    push = WalkScenario(task="push")
    assert push.disturbance == "push" and push.steps == 14 and push.push_force_n == 75.0
    assert push.onset_s == 2.5 and push.azimuth_deg == 90.0 and push.push_duration_s == 2.0
    ball = WalkScenario(task="stand", disturbance="ball")
    assert ball.onset_s == 1.0 and ball.azimuth_deg == 0.0 and ball.steps == 0
    assert ball.ball_mass_kg == 17.2 and ball.ball_radius_m == 0.15 and ball.rod_length_m == 1.0
    assert ball.scene == "pendulum" and WalkScenario(task="obstacle").scene == "obstacle"
    assert WalkScenario().disturbance == "none" and WalkScenario().scene == "flat"
    assert WalkScenario().hash() == WalkScenario(task="forward", disturbance="none").hash()
    assert WalkScenario(task="push", disturbance="none").disturbance == "none"
    block = WalkScenario(task="block")
    assert block.disturbance == "block" and block.held and block.onset_s == 2.5
    assert block.steps == 14 and block.step_length_m == 0.0 and block.scene == "flat"
    with pytest.raises(ConfigError, match=r"unknown parameter\(s\) \[.speed.\]"):
        WalkScenario.from_dict({"speed": 1.0})


def test_a_push_impulse_sets_the_peak_of_the_ramped_profile() -> None:
    """The push (ours: 0.2 s up, hold, 0.4 s down) integrates to the impulse given."""
    for duration in (2.0, 0.6, 0.3):
        s = WalkScenario(task="push", push_impulse_n_s=30.0, push_duration_s=duration)
        t = np.arange(0.0, duration + 0.1, 1e-4)
        force = np.array([s.push_profile_n(x, 0.0) for x in t])
        assert force.max() == pytest.approx(s.peak_push_force_n, rel=1e-3)
        assert np.sum(force) * 1e-4 == pytest.approx(30.0, rel=2e-3)
    assert WalkScenario(task="push").peak_push_force_n == 75.0
    assert WalkScenario(task="push").push_profile_n(1.0, None) == 0.0


@pytest.mark.parametrize("azimuth", [0.0, 90.0, -90.0, 180.0, 30.0])
def test_the_ball_rests_touching_the_upper_body_on_the_side_it_comes_from(azimuth) -> None:
    for radius, rod in ((0.15, 1.0), (0.1, 1.5)):
        s = WalkScenario(task="stand", disturbance="ball", azimuth_deg=azimuth,
                         ball_radius_m=radius, rod_length_m=rod, ball_mass_kg=5.0)  # fmt: skip
        w = WalkWorld(dataclasses.replace(s, drop_height_m=0.0))
        data, model = w.data, w.model
        centre = data.site_xpos[model.site(facts.BALL_SITE).id]
        box = model.geom("upper_body_collision").id
        gap = mujoco.mj_geomDistance(model, data, model.geom(facts.BALL_GEOM).id, box, 1.0, None)
        assert gap == pytest.approx(0.0, abs=1e-9)
        assert centre[2] == pytest.approx(facts.STANDING_COM_HEIGHT_M)
        d = np.array([math.cos(math.radians(azimuth)), math.sin(math.radians(azimuth))])
        assert centre[:2] @ d > 0.1  # on the side it comes from
        pivot = data.xpos[model.body(facts.PENDULUM_PIVOT_BODY).id]
        assert np.linalg.norm(pivot - centre) == pytest.approx(rod)
        # released at the drop height, on the side it comes from
        w = WalkWorld(dataclasses.replace(s, drop_height_m=0.1))
        centre_up = w.data.site_xpos[w.model.site(facts.BALL_SITE).id]
        assert centre_up[2] - centre[2] == pytest.approx(0.1)
        assert (centre_up[:2] - centre[:2]) @ d > 0.0


def test_a_ball_run_records_the_impact() -> None:
    r = run_walk(WalkScenario(task="stand", disturbance="ball", drop_height_m=0.05,
                              onset_s=0.2, duration_s=0.9))  # fmt: skip
    assert r.metrics["ball_force_max_n"] > 100.0
    assert str(r.outcome) == "survived", r.reason
