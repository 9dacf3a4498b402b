"""The ZMP quadruped's job (paper 002): registered under the ``optobal.jobs`` entry point
``quadruped_zmp3d`` (pyproject.toml)."""

from __future__ import annotations

from optobal.runs.job import Job

from .command import HEADLINE_METRIC, add_commands
from .experiment import run_experiment
from .scenario import CONTROLLERS, ROBOT, TrotConfig


def run(scenario: dict) -> dict:
    """The full flat scenario -> `optobal.runs.row.run_summary` of its trot."""
    return run_experiment(TrotConfig.from_dict(scenario)).summary()


JOB = Job(
    robot=ROBOT,
    config=TrotConfig,
    run=run,
    controllers=CONTROLLERS,
    headline_metric=HEADLINE_METRIC,
    add_commands=add_commands,
    about="18-DoF quadruped, paper 002's 3D ZMP trot over uneven terrain",
)
