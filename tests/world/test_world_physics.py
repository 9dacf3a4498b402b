"""The world's physics: standing still, CoP from the ankle sensors, the pendulum."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
from world_fixtures import control_step, standing_world

from optobal.robots import coman


def _contact_cop(world) -> np.ndarray:
    """CoP from MuJoCo's contact forces on the soles (ground truth for the sensors)."""
    m, d = world.model, world.data
    force, moment = np.zeros(3), np.zeros(3)
    for i in range(d.ncon):
        f6 = np.zeros(6)
        mujoco.mj_contactForce(m, d, i, f6)
        f = d.contact[i].frame.reshape(3, 3).T @ f6[:3]
        force += f
        moment += np.cross(d.contact[i].pos, f)
    return np.array([-moment[1] / force[2], moment[0] / force[2]])


def test_robot_stands_10_s_in_home_with_the_cop_within_5_mm_and_no_foot_lift():
    world, controller, sea = standing_world()
    reference = np.mean([world.data.site(coman.SOLE_SITE[s]).xpos[:2] for s in coman.SIDES], axis=0)
    worst = 0.0
    for i in range(10_000):
        state = control_step(world, controller, sea)
        if i >= 200:  # after the first 0.2 s of contact settling
            worst = max(worst, float(np.linalg.norm(state.cop[:2] - reference)))
            assert all(state.feet[s].in_contact for s in coman.SIDES), (
                f"foot lifted at {state.time_s}"
            )
    assert worst < 0.005, f"CoP strayed {worst * 1000:.1f} mm from its reference"
    assert not world.warnings()
    assert max(world.state().foot_tilt_rad.values()) < 1e-3


def test_ankle_sensor_cop_matches_the_contact_force_cop_within_1_mm():
    world, controller, sea = standing_world()
    for _ in range(500):
        control_step(world, controller, sea)
    state = world.state()
    assert np.linalg.norm(state.cop[:2] - _contact_cop(world)) < 1e-3


@pytest.mark.parametrize("drop", [0.05, 0.21])
def test_ball_released_from_dh_reaches_the_impact_point_at_sqrt_2_g_dh_within_2_percent(drop):
    world, controller, sea = standing_world(drop)
    world.release_ball()
    speed = None
    for _ in range(3000):
        ball = world.ball()
        if ball.in_contact_with_robot:
            speed = float(np.linalg.norm(ball.velocity))
            break
        control_step(world, controller, sea)
    assert speed is not None, "the ball never reached the robot"
    assert speed == pytest.approx(math.sqrt(2 * 9.81 * drop), rel=0.02)


def test_ball_rests_at_com_height_just_touching_the_robot_and_is_held_until_released():
    world, controller, sea = standing_world(0.13)
    geometry = world.pendulum
    assert geometry.rest_ball_center_world[2] == pytest.approx(world.state().com[2], abs=1e-3)
    start = world.ball().position
    for _ in range(200):
        control_step(world, controller, sea)
    np.testing.assert_allclose(world.ball().position, start, atol=1e-9)
    # released, it swings down to the robot; at rest it would touch without preload
    assert not world.ball().in_contact_with_robot
    height = start[2] - geometry.rest_ball_center_world[2]
    assert height == pytest.approx(0.13, abs=1e-6)


@pytest.mark.parametrize("azimuth", [30.0, 90.0])
def test_oblique_and_lateral_pendulums_hit_the_robot_from_their_azimuth(azimuth):
    world, controller, sea = standing_world(0.09, azimuth_deg=azimuth)
    world.release_ball()
    for _ in range(3000):
        if world.ball().in_contact_with_robot:
            break
        control_step(world, controller, sea)
    ball = world.ball()
    assert ball.in_contact_with_robot
    com = world.state().com
    rel = ball.position[:2] - com[:2]
    angle = math.degrees(math.atan2(rel[1], rel[0]))
    assert angle == pytest.approx(azimuth, abs=3.0)


def test_a_state_is_a_read_only_snapshot_that_later_steps_do_not_change():
    world, controller, sea = standing_world()
    world.release_ball()
    for _ in range(20):
        control_step(world, controller, sea)
    state = world.state()
    arrays = {
        name: getattr(state, name)
        for name in ("q", "dq", "theta", "dtheta", "spring_torque", "base_position",
                     "base_quat_wxyz", "base_linear_velocity", "base_angular_velocity", "qpos",
                     "com", "com_velocity", "cop", "support_polygon")
    }
    for side, fw in state.feet.items():
        for name in ("force", "moment_about_ankle", "ankle", "cop"):
            arrays[f"{side}.{name}"] = getattr(fw, name)
    before = {name: a.copy() for name, a in arrays.items()}
    for _ in range(50):  # the robot and the ball move on
        control_step(world, controller, sea)
    later = world.state()
    assert not np.array_equal(later.dq, state.dq)
    for name, a in arrays.items():
        np.testing.assert_array_equal(a, before[name], err_msg=name)
        assert not a.flags.writeable, name
        with pytest.raises(ValueError):
            a[...] = 0.0
