"""The ZMP quadruped's job (paper 002): registered under the ``optobal.jobs`` entry point
``quadruped_zmp3d`` (pyproject.toml)."""

from __future__ import annotations

from optobal.robots import quadruped_zmp3d as facts
from optobal.runs.job import CrossRobot, Job

from .command import HEADLINE_METRIC, add_commands
from .experiment import run_experiment
from .scenario import CONTROLLERS, ROBOT, TrotConfig


def run(scenario: dict) -> dict:
    """The full flat scenario -> `optobal.runs.row.run_summary` of its trot."""
    return run_experiment(TrotConfig.from_dict(scenario)).summary()


#: Its part in the cross-robot comparison (issue 20). The task is standing, in the first
#: four-support dwell of the paper's plan (then its 2-step trot and last dwell): in a
#: diagonal stance the point feet's support is a line, so the paper's ZMP must stay on it
#: (eq. 37) and no ZMP reference can be shifted toward a ball; a head-on ball (azimuth 0)
#: meets the trunk's front, where the camera looks. The ball is hung at 0.5 s (the robot
#: settled on its servos), released 0.3 s later (`BALL_HOLD_S`) and arrives a quarter
#: swing (at most 0.81 s at the "high" level) after that, at most at 1.65 s: the 4 s dwell
#: stands 2.35 s after every impact, and the run lasts 2 x 4 + 2 x 0.4 + 0.5 = 9.3 s.
CROSS_ROBOT = CrossRobot(
    blind="zmp3d",
    vision="zmp3d-vision",
    baseline="zmp-ground",
    robot_xml=str(facts.ROBOT_XML),
    standing_key=facts.HOME_KEY,
    floor_xml=str(facts.SCENE_FLAT_XML),
    camera=facts.CAMERA,
    scenario={
        "terrain": "flat",
        "n_steps": 2,
        "dwell_s": 4.0,
        "onset_s": 0.5,
    },
)

JOB = Job(
    robot=ROBOT,
    config=TrotConfig,
    run=run,
    controllers=CONTROLLERS,
    headline_metric=HEADLINE_METRIC,
    add_commands=add_commands,
    about="18-DoF quadruped, paper 002's 3D ZMP trot over uneven terrain",
    cross_robot=CROSS_ROBOT,
)
