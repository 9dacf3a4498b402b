"""Every registered robot job, each controller: a short run gives a valid row of the
schema, reports the job's headline metric, and the same seed gives the same row."""

from __future__ import annotations

import json
import math

import pytest

from optobal.experiments.jobs import execute, jobs
from optobal.runs.row import is_volatile

#: Short versions of each robot's default scenario (the battery's only per-robot facts):
#: the humanoid needs its 0.5 s hold before the release, the ZMP quadruped's run lasts
#: its plan (two steps on flat ground).
SHORT = {
    "coman": {"level": "low", "duration_s": 0.7},
    "quadruped_decoupling": {"duration_s": 0.2},
    "quadruped_zmp3d": {"n_steps": 2, "terrain": "flat"},
    "biped_efsm": {"duration_s": 0.2},
    "biped_force_distribution": {"duration_s": 0.2},
}
CASES = [(robot, c) for robot, job in sorted(jobs().items()) for c in job.controllers
         if robot in SHORT]  # fmt: skip


def _short(robot: str, controller: str) -> dict:
    return jobs()[robot].scenario({**SHORT[robot], "controller": controller})


def test_every_registered_robot_has_a_short_scenario_in_the_battery():
    assert set(jobs()) - {"fake"} <= set(SHORT)


@pytest.mark.parametrize("robot,controller", CASES)
def test_a_short_run_gives_a_valid_row_with_the_headline_metric(robot, controller):
    job, scenario = jobs()[robot], _short(robot, controller)
    row = execute(job.run, scenario)
    assert row["outcome"] in ("survived", "fell", "diverged"), row.get("reason")
    assert (row["robot"], row["controller"]) == (robot, controller)
    assert json.loads(row["scenario_json"]) == json.loads(json.dumps(scenario))
    assert row["sim_time_s"] > 0.0
    if "duration_s" in scenario:
        assert row["sim_time_s"] <= scenario["duration_s"] + 1e-9
    assert math.isfinite(row[f"metric.{job.headline_metric}"])


@pytest.mark.parametrize("robot", sorted(SHORT))
def test_the_same_seed_gives_the_same_row(robot):
    job = jobs()[robot]
    scenario = _short(robot, next(iter(job.controllers)))
    first, again = execute(job.run, scenario), execute(job.run, scenario)
    differ = [k for k, v in first.items() if not is_volatile(k) and not _same(v, again[k])]
    assert not differ


def _same(a, b) -> bool:
    """Equal, NaN equal to NaN (an undefined metric is NaN in both runs)."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b
