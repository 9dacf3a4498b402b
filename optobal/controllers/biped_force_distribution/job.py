"""The force-distribution biped's job (paper 004): the ``optobal.jobs`` entry point."""

from __future__ import annotations

from optobal.runs.job import Job

from . import stand


def complete(partial: dict) -> dict:
    return stand.scenario_from_dict(dict(partial))


JOB = Job(
    robot="biped_force_distribution",
    config=stand.StandConfig,
    run=stand.run_job,
    controllers=stand.CONTROLLERS,
    headline_metric="com_error_max_m",
    complete=complete,
    add_commands=stand.add_stand_parser,
    about="21 kg position-controlled biped, paper 004's optimal force distribution",
)
