"""`run_experiment robots` lists every robot with its controllers, disturbances and
scenario parameters, as text and as JSON."""

from __future__ import annotations

import json

from optobal.cli import main
from optobal.experiments.jobs import jobs
from optobal.runs.disturbance import DISTURBANCE_KINDS

ROBOTS = {"coman", "quadruped_decoupling", "quadruped_zmp3d", "biped_efsm",
          "biped_force_distribution"}  # fmt: skip


def test_robots_json_lists_the_five_robots_with_their_controllers(capsys):
    assert main(["robots", "--json"]) == 0
    listing = {r["robot"]: r for r in json.loads(capsys.readouterr().out)["robots"]}
    assert ROBOTS <= set(listing)
    for name, entry in listing.items():
        job = jobs()[name]
        assert entry["controllers"] == dict(job.controllers) and len(entry["controllers"]) >= 2
        assert set(entry["parameters"]) == set(job.parameters())
        assert "controller" in entry["parameters"]
        assert entry["disturbances"] and set(entry["disturbances"]) <= set(DISTURBANCE_KINDS)
        assert entry["headline_metric"]


def test_robots_text_names_every_robot_and_controller(capsys):
    assert main(["robots"]) == 0
    text = capsys.readouterr().out
    for job in jobs().values():
        assert f"{job.robot}: " in text
        for controller in job.controllers:
            assert f"controller {controller}:" in text
