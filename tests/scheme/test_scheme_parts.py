"""The scheme's parts on the COMAN-like model: the per-process caches of model quantities."""

from __future__ import annotations

import numpy as np
import pytest

from optobal.model import RobotModel
from optobal.model.reduction import DoubleSupport
from optobal.robots import coman
from optobal.sim.scene import PendulumConfig
from optobal.sim.world import World


@pytest.fixture(scope="module")
def standing():
    world = World.pendulum_impact(PendulumConfig(0.13))
    return world.state()


def test_sampled_gravity_stiffness_is_memoised_on_the_robot_file_and_home_not_the_objects(standing):
    s = standing
    a = DoubleSupport(RobotModel(coman.ROBOT_XML), s.q, s.base_position, s.base_quat_wxyz)
    b = DoubleSupport(RobotModel(coman.ROBOT_XML), s.q, s.base_position, s.base_quat_wxyz)
    ranges = ((-0.15, 0.35), (-0.1, 0.1))
    first, again = a.sampled_gravity_stiffness(*ranges), b.sampled_gravity_stiffness(*ranges)
    assert again is first and len(first) == 15  # another model object of the same file
    assert all(not h.flags.writeable for h in first)
    d = np.linspace(*ranges[0], 5)[2]  # the middle lean, the straight knee
    middle = a.gravity_stiffness(a.home_reduced() + np.array([-d, 0.0, d]))
    np.testing.assert_array_equal(first[7], middle)
    moved = DoubleSupport(a.model, s.q + 0.01, s.base_position, s.base_quat_wxyz)
    assert moved.sampled_gravity_stiffness(*ranges) is not first
