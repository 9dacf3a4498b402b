"""The decoupling quadruped's job (paper 000): registered under the ``optobal.jobs``
entry point ``quadruped_decoupling`` (pyproject.toml)."""

from __future__ import annotations

from optobal.robots import quadruped_decoupling as facts
from optobal.runs.job import CrossRobot, Job

from .command import add_commands
from .scenario import (
    CONTROLLER_NO_RIC,
    CONTROLLER_RIC,
    CONTROLLER_VISION,
    CONTROLLERS,
    HEADLINE_METRIC,
    ROBOT,
    TrotConfig,
)
from .trot import run_trot

#: Its part in the cross-robot comparison. The task is paper 000's trot at its 0.5 m/s
#: (sec. 4): the controller has no standing task and does not trot in place (commanded
#: 0 m/s the RIC trot falls, the trot without RIC runs off at 0.7 m/s; `swing`). The
#: onset (the hang) at 3 s is past the start-up (the stride is steady from the third gait
#: period on); the hang-to-arrival lead is one gait period (`swing.hold_s`: 1.0 s at
#: every protocol level, plus at most 40 ms of release phase), so 5.6 s leaves more than
#: 1.5 s after the impact at the highest level.
CROSS_ROBOT = CrossRobot(
    blind=CONTROLLER_RIC,
    vision=CONTROLLER_VISION,
    baseline=CONTROLLER_NO_RIC,
    robot_xml=str(facts.ROBOT_XML),
    standing_key=facts.HOME_KEY,
    floor_xml=str(facts.SCENE_XML),
    camera=facts.CAMERA,
    scenario={
        "speed_m_s": 0.5,
        "onset_s": 3.0,
        "duration_s": 5.6,
    },
)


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
    cross_robot=CROSS_ROBOT,
)
