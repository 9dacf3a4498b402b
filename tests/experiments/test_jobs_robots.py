"""Every robot's job is registered with the common runner and speaks the row schema."""

from __future__ import annotations

import pytest

from optobal.errors import ConfigError
from optobal.experiments.jobs import JOBS

BASE = {"coman": {"level": "low"}}


@pytest.mark.parametrize(
    "robot",
    ["coman", "quadruped_decoupling", "quadruped_zmp3d", "biped_efsm", "biped_force_distribution"],
)
def test_each_robot_job_lists_controllers_and_refuses_an_unknown_one(robot):
    job = JOBS[robot]
    assert job.controllers() and "controller" in job.parameters()
    for controller in job.controllers():
        full = job.scenario({**BASE.get(robot, {}), "controller": controller})
        assert full["controller"] == controller
    with pytest.raises(ConfigError, match="controller"):
        job.scenario({**BASE.get(robot, {}), "controller": "no-such-controller"})


def test_a_quadruped_zmp3d_run_through_the_common_job_gives_a_schema_row():
    job = JOBS["quadruped_zmp3d"]
    full = job.scenario({"controller": "zmp3d", "terrain": "flat", "n_steps": 4})
    assert full["method"] == "zmp3d" and full["robot"] == "quadruped_zmp3d"
    row = job(full)
    assert row["robot"] == "quadruped_zmp3d" and row["controller"] == "zmp3d"
    assert row["outcome"] in ("survived", "fell", "diverged")
    assert any(k.startswith("metric.") for k in row)
    again = job(full)
    stable = {
        k: v
        for k, v in row.items()
        if k not in ("wall_time_s", "finished_at_utc", "host") and "wall" not in k
    }
    assert stable == {k: v for k, v in again.items() if k in stable}
