"""The compiled DYROS-RED-like biped agrees with optobal.robots.biped_efsm (paper 001)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.controllers.biped_efsm.world import compile_scene
from optobal.robots import biped_efsm as facts
from optobal.sim.scene import ball_mass_scaled_to


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(facts.SCENE_XML["flat"]))


@pytest.fixture(scope="module")
def home(model: mujoco.MjModel) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(facts.HOME_KEY).id)
    mujoco.mj_forward(model, data)
    return data


def test_total_mass_is_the_papers_89_6_kg(model):
    root = model.body(facts.UPPER_BODY).id
    assert model.body_subtreemass[root] == pytest.approx(facts.ROBOT_MASS_KG, abs=1e-6)
    robot_alone = mujoco.MjModel.from_xml_path(str(facts.ROBOT_XML))
    assert robot_alone.body_mass.sum() == pytest.approx(facts.ROBOT_MASS_KG, abs=1e-6)


def test_12_actuated_joints_in_the_actuator_order_with_armature_and_limits(model):
    assert model.nu == 12
    assert [model.actuator(i).name for i in range(model.nu)] == list(facts.JOINTS)
    for name in facts.JOINTS:
        assert model.joint(name).type[0] == mujoco.mjtJoint.mjJNT_HINGE
    assert np.all(model.dof_armature[6:] > 0.0)
    assert np.all(model.actuator_forcerange[:, 1] >= 150.0)


def test_every_named_element_exists(model):
    for side in facts.SIDES:
        model.site(facts.sole_site(side))
        model.site(facts.ankle_site(side))
        model.body(facts.foot_body(side))
        model.geom(facts.foot_geom(side))
        model.sensor(facts.ankle_force_sensor(side))
        model.sensor(facts.ankle_torque_sensor(side))
    model.body(facts.UPPER_BODY)
    model.sensor(facts.IMU_QUAT_SENSOR)
    obstacle = mujoco.MjModel.from_xml_path(str(facts.SCENE_XML["obstacle"]))
    obstacle.geom(facts.OBSTACLE_GEOM)
    pendulum = compile_scene(WalkScenario(task="stand", disturbance="ball"))
    pendulum.body(facts.PENDULUM_PIVOT_BODY)
    pendulum.body(facts.PENDULUM_BODY)
    pendulum.joint(facts.PENDULUM_JOINT)
    pendulum.geom(facts.ROD_GEOM)
    pendulum.site(facts.BALL_SITE)


def test_feet_lengths_and_the_home_pose(model, home):
    for side in facts.SIDES:
        size = model.geom(facts.foot_geom(side)).size
        assert 2 * size[0] == pytest.approx(facts.FOOT_LENGTH_M)
        assert 2 * size[1] == pytest.approx(facts.FOOT_WIDTH_M)
        sole = home.site_xpos[model.site(facts.sole_site(side)).id]
        assert sole[2] == pytest.approx(0.0, abs=1e-3)
        assert abs(sole[1]) == pytest.approx(facts.NOMINAL_FOOT_SPACING_M / 2, abs=1e-9)
    com = home.subtree_com[model.body(facts.UPPER_BODY).id]
    assert com[2] == pytest.approx(facts.STANDING_COM_HEIGHT_M, abs=0.005)
    # straight-leg height: ankle to sole 0.10 m, shank and thigh 0.38 m each, hip roll to
    # hip yaw 0.10 m, hip yaw mounting to the top of the cover 0.42 m (robot.xml)
    assert 0.15 + 2 * 0.38 + 0.10 + 0.42 == pytest.approx(facts.ROBOT_HEIGHT_M)


def test_upper_body_box_half_sizes(model):
    size = model.geom("upper_body_collision").size
    assert size[0] == facts.UPPER_BODY_HALF_DEPTH_M
    assert size[1] == facts.UPPER_BODY_HALF_WIDTH_M


def test_default_ball_is_the_humanoids_scaled_to_body_mass_rounded_to_0_1_kg():
    scaled = ball_mass_scaled_to(facts.ROBOT_MASS_KG)
    assert scaled == pytest.approx(17.23, abs=0.005)
    assert facts.DEFAULT_BALL_MASS_KG == round(scaled, 1) == 17.2


def test_the_pendulum_scene_carries_no_ball_mass_the_scenario_sets_it():
    spec = mujoco.MjSpec.from_file(str(facts.SCENE_XML["pendulum"]))
    assert "17.2" not in facts.SCENE_XML["pendulum"].read_text()
    assert spec.geom(facts.BALL_GEOM).mass != pytest.approx(facts.DEFAULT_BALL_MASS_KG)
    m = compile_scene(WalkScenario(task="stand", disturbance="ball", ball_mass_kg=9.0))
    ball = m.geom(facts.BALL_GEOM)
    # the ball and the rod (its 0.1 kg is part of the scene)
    assert m.body_mass[m.body(facts.PENDULUM_BODY).id] == pytest.approx(9.0 + 0.1)
    assert ball.size[0] == facts.DEFAULT_BALL_RADIUS_M
    assert m.site(facts.BALL_SITE).pos[2] == -facts.DEFAULT_ROD_LENGTH_M
