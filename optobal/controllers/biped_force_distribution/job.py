"""The force-distribution biped's job (paper 004): the ``optobal.jobs`` entry point."""

from __future__ import annotations

from optobal.robots import biped_force_distribution as facts
from optobal.runs.job import Job

from .command import HEADLINE_METRIC, add_commands
from .controller import CONTROLLERS
from .scenario import StandConfig
from .stand import run_job

JOB = Job(
    robot=facts.ROBOT,
    config=StandConfig,
    run=run_job,
    controllers=CONTROLLERS,
    headline_metric=HEADLINE_METRIC,
    add_commands=add_commands,
    about="21 kg position-controlled biped, paper 004's optimal force distribution",
)
