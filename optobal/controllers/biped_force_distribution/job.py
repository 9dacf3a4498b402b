"""The force-distribution biped's job (paper 004): the ``optobal.jobs`` entry point."""

from __future__ import annotations

from optobal.robots import biped_force_distribution as facts
from optobal.runs.job import CrossRobot, Job

from .command import HEADLINE_METRIC, add_commands
from .controller import CONTROLLERS
from .scenario import StandConfig
from .stand import run_job
from .vision import VISION_CONTROLLER

#: Its part in the cross-robot comparison (issue 20). The task is quiet standing: paper
#: 004's disturbance experiments (sec. 4, Fig. 7-8) are on the standing robot, and its
#: controller has no gait. The ball hangs in the head camera's view from the start and is
#: released at ``onset_s`` (0.5 s: the humanoid's hold, paper 003's scenario; at least
#: `params.SWING_HOLD_S`); the duration covers the jittered release (<= 0.04 s), the
#: quarter swing at the highest level (0.72 s on this robot's 2.0 m rod) and 1.5 s after
#: the impact, which `tests/controllers/test_biped_force_distribution_vision.py` checks.
CROSS_ROBOT = CrossRobot(
    blind="force-distribution",
    vision=VISION_CONTROLLER,
    baseline="force-distribution-no-admittance",
    robot_xml=str(facts.ROBOT_XML),
    standing_key=facts.HOME_KEY,
    floor_xml=str(facts.SCENE_XML),
    camera=facts.CAMERA,
    scenario={
        "onset_s": 0.5,
        "duration_s": 3.0,
    },
)

JOB = Job(
    robot=facts.ROBOT,
    config=StandConfig,
    run=run_job,
    controllers=CONTROLLERS,
    headline_metric=HEADLINE_METRIC,
    add_commands=add_commands,
    about="21 kg position-controlled biped, paper 004's optimal force distribution",
    cross_robot=CROSS_ROBOT,
)
