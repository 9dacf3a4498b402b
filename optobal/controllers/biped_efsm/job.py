"""The E-FSM biped's job (paper 001), registered under the ``optobal.jobs`` entry point
``biped_efsm`` (pyproject.toml): its scenario, its run, its controllers, its command."""

from __future__ import annotations

from optobal.controllers.biped_efsm.cli import add_commands
from optobal.controllers.biped_efsm.metrics import HEADLINE_METRIC
from optobal.controllers.biped_efsm.scenario import CONTROLLERS, WalkScenario
from optobal.controllers.biped_efsm.walk import run_walk
from optobal.robots.biped_efsm import ROBOT
from optobal.runs.job import Job


def run(scenario: dict) -> dict:
    """A full flat scenario (`Job.scenario`) -> the run's summary."""
    return run_walk(WalkScenario(**scenario)).summary()


JOB = Job(
    robot=ROBOT,
    config=WalkScenario,
    run=run,
    controllers=CONTROLLERS,
    headline_metric=HEADLINE_METRIC,
    add_commands=add_commands,
    about="DYROS-RED-like torque-controlled biped, paper 001's event-based FSM walking",
)
