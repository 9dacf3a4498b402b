"""The decoupling quadruped's job (paper 000): registered under the ``optobal.jobs``
entry point ``quadruped_decoupling`` (pyproject.toml)."""

from __future__ import annotations

from optobal.runs.job import Job

from .command import add_commands
from .scenario import CONTROLLERS, HEADLINE_METRIC, ROBOT, TrotConfig
from .trot import run_trot


def run(scenario: dict) -> dict:
    """One full flat scenario -> its `optobal.runs.row.run_summary` (a sweep worker)."""
    return run_trot(TrotConfig.from_dict(scenario)).summary()


JOB = Job(
    robot=ROBOT,
    config=TrotConfig,
    run=run,
    controllers=CONTROLLERS,
    headline_metric=HEADLINE_METRIC,
    add_commands=add_commands,
    about="Spotmini-like quadruped, paper 000's 6x6 GRF decoupling trot at 0.5 m/s",
)
