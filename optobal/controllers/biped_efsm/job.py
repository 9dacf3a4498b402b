"""The E-FSM biped's job (paper 001), registered under the ``optobal.jobs`` entry point
``biped_efsm`` (pyproject.toml): its scenario, its run, its controllers, its command."""

from __future__ import annotations

from optobal.controllers.biped_efsm.cli import add_commands
from optobal.controllers.biped_efsm.metrics import HEADLINE_METRIC
from optobal.controllers.biped_efsm.scenario import CONTROLLERS, WalkScenario
from optobal.controllers.biped_efsm.walk import run_walk
from optobal.robots import biped_efsm as facts
from optobal.robots.biped_efsm import ROBOT
from optobal.runs.job import CrossRobot, Job

#: The fixed fields of this robot's cross-robot protocol runs (issue 20; the protocol adds
#: the ball per severity, the seed and the controller).
#: - task ``stand``: the ball comes from ahead, along the sagittal axis, where paper 001's
#:   E-FSM has no law (eq. 2-4 and Table I act along x of O_w, toward the other foot:
#:   lateral for a robot standing or stepping in place); the sagittal CoM is the OS-WBC's
#:   task 2 in either task. Standing lets that task and the balancing of eq. 23-29 meet
#:   the impact from rest, as the t_res calibration starts, and the impact does not fall
#:   in a different gait phase per level or seed.
#: - onset 1.0 s: the ball hangs at its release point from t = 0 (the camera's background)
#:   and the robot's home keyframe settles within ~0.5 s.
#: - duration 3.5 s: the release's jitter (<= 0.04 s), the quarter swing at the high level
#:   (0.951 s for the 3.49 m rod and 0.367 m drop, +6 mm of height jitter), then 1.5 s.
CROSS_ROBOT_SCENARIO = {
    "task": "stand",
    "catch_ball": True,
    "onset_s": 1.0,
    "duration_s": 3.5,
}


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
    cross_robot=CrossRobot(
        blind="efsm-oswbc",
        vision="efsm-oswbc-vision",
        baseline="efsm-oswbc-no-epsilon",  # paper 001's own ablation (sec. VI-D-1)
        robot_xml=str(facts.ROBOT_XML),
        standing_key=facts.HOME_KEY,
        floor_xml=str(facts.SCENE_XML["flat"]),
        camera=facts.CAMERA,
        scenario=CROSS_ROBOT_SCENARIO,
    ),
)
