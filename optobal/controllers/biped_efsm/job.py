"""The E-FSM biped's job (paper 001): registered under the ``optobal.jobs`` entry point."""

from __future__ import annotations

from optobal.controllers.biped_efsm import walk
from optobal.controllers.biped_efsm.cli import add_walk_subcommand
from optobal.runs.job import Job


def complete(partial: dict) -> dict:
    d = {k: v for k, v in partial.items() if k != "robot"}
    return {**walk.scenario_from_dict(d), "robot": "biped_efsm"}


def run(scenario: dict) -> dict:
    return walk.run_job({k: v for k, v in scenario.items() if k != "robot"})


JOB = Job(
    robot="biped_efsm",
    config=walk.WalkConfig,
    run=run,
    controllers={
        walk.CONTROLLERS[0]: "paper 001: E-FSM + capture point + OS-WBC",
        walk.CONTROLLERS[1]: "the same without the state-transition parameter",
    },
    headline_metric="peak_torque_n_m",
    complete=complete,
    add_commands=add_walk_subcommand,
    about="DYROS-RED-like torque-controlled biped, paper 001's event-based FSM walking",
)
