"""The ZMP quadruped's job (paper 002): registered under the ``optobal.jobs`` entry point."""

from __future__ import annotations

from optobal.controllers.quadruped_zmp3d import experiment
from optobal.runs.job import Job


def complete(partial: dict) -> dict:
    d = {k: v for k, v in partial.items() if k != "robot"}
    if "controller" in d:
        d["method"] = d.pop("controller")
    full = experiment.scenario_from_dict(d)
    return {**full, "robot": "quadruped_zmp3d", "controller": full["method"]}


def run(scenario: dict) -> dict:
    d = {k: v for k, v in scenario.items() if k not in ("robot", "controller")}
    summary = experiment.run_job(d)
    summary["controller"] = d["method"]
    return summary


JOB = Job(
    robot="quadruped_zmp3d",
    config=experiment.TrotConfig,
    run=run,
    controllers=experiment.CONTROLLERS,
    headline_metric="peak_tumbling_moment_n_m",
    complete=complete,
    about="18-DoF quadruped, paper 002's 3D ZMP trot over uneven terrain",
)
