"""Every robot's job is discovered, describes itself, and refuses what it cannot run."""

from __future__ import annotations

import pickle

import pytest

from optobal.errors import ConfigError
from optobal.experiments.jobs import get_job, jobs

ROBOTS = ("coman", "quadruped_decoupling", "quadruped_zmp3d", "biped_efsm",
          "biped_force_distribution")  # fmt: skip
BASE = {"coman": {"level": "low"}}


def test_the_five_robots_are_discovered_from_their_entry_points():
    assert set(ROBOTS) <= set(jobs())


@pytest.mark.parametrize("robot", ROBOTS)
def test_each_robot_job_lists_controllers_and_refuses_an_unknown_one(robot):
    job = get_job(robot)
    assert job.controllers and "controller" in job.parameters()
    for controller in job.controllers:
        full = job.scenario({**BASE.get(robot, {}), "controller": controller})
        assert full["controller"] == controller and full["robot"] == robot
    with pytest.raises(ConfigError, match="controller"):
        job.scenario({**BASE.get(robot, {}), "controller": "no-such-controller"})


@pytest.mark.parametrize("robot", ROBOTS)
def test_each_robot_job_pickles_for_the_process_pool(robot):
    job = get_job(robot)
    assert pickle.loads(pickle.dumps(job)) == job
