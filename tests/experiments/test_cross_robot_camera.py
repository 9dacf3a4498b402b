"""Every robot's head camera sees the protocol's ball at its release position.

The perception learns its background on frames of the ball held at its release (as a run
does before the release) and measures the held ball from them
(`PerceptionPipeline.learn_background` -> ``release_point``): that measurement must find
the ball where it hangs, at every one of paper 003's levels.
"""

from __future__ import annotations

import numpy as np
import pytest

from optobal.control.perception_frontend import FrontEndSettings, pipeline_config
from optobal.experiments.cross_robot.protocol import level_severities
from optobal.experiments.cross_robot.runs import cross_robots
from optobal.experiments.cross_robot.scene import release_scene
from optobal.sim.camera import RGBDCamera
from optobal.sim.scene import BALL_SITE
from perception.pipeline import PerceptionPipeline

#: The held ball's measured centre within this of the true one [m]: a few depth sigmas of
#: the sensor at 1-2 m (docs/perception.md).
TOLERANCE_M = 0.03


@pytest.mark.parametrize("robot", sorted(cross_robots()))
@pytest.mark.parametrize("level", ["low", "moderate", "high"])
def test_the_head_camera_measures_the_held_ball_where_it_hangs(robot, level):
    cross = cross_robots()[robot]
    model, data, ball = release_scene(cross, level_severities()[level])
    camera = RGBDCamera(model, cross.camera)
    try:
        frames = [camera.render(data) for _ in range(3)]
    finally:
        camera.close()
    settings = FrontEndSettings(ball.rod_length_m, ball.ball_radius_m)
    pipeline = PerceptionPipeline(pipeline_config(settings))
    pipeline.learn_background(frames)
    assert pipeline.release_point is not None, f"{robot} {level}: the camera sees no ball"
    error = np.linalg.norm(pipeline.release_point - data.site(BALL_SITE).xpos)
    assert error < TOLERANCE_M, f"{robot} {level}: held ball measured {error:.3f} m off"
