"""The compiled paper-004 biped agrees with optobal.robots.biped_force_distribution."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from optobal.robots import biped_force_distribution as facts
from optobal.sim.scene import BALL_GEOM, ball_mass_scaled_to


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(facts.SCENE_XML))


@pytest.fixture(scope="module")
def home(model) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(facts.HOME_KEY).id)
    mujoco.mj_forward(model, data)
    return data


def test_the_scene_files_exist_and_compile():
    for path in (facts.ROBOT_XML, facts.SCENE_XML, facts.SCENE_PENDULUM_XML):
        assert path.is_file(), path
        mujoco.MjModel.from_xml_path(str(path))


def test_total_mass_is_table_1s(model):
    trunk = model.body(facts.TRUNK_BODY).id
    assert model.body_mass.sum() == pytest.approx(facts.TOTAL_MASS_KG, abs=1e-9)
    assert model.body_subtreemass[trunk] == pytest.approx(facts.TOTAL_MASS_KG, abs=1e-9)


def test_every_named_element_exists(model):
    model.key(facts.HOME_KEY)
    assert model.body(facts.TRUNK_BODY).jntnum[0] == 1  # the free joint
    for side in facts.FEET:
        for joint in facts.LEG_JOINTS:
            name = facts.leg_joint(side, joint)
            model.joint(name)
            assert model.actuator(name).trnid[0] == model.joint(name).id
        model.site(facts.sole_site(side))
        model.site(facts.ankle_site(side))
        model.body(facts.foot_body(side))
        model.geom(facts.sole_geom(side))
        model.sensor(facts.ankle_force_sensor(side))
        model.sensor(facts.ankle_torque_sensor(side))
    for joint in facts.ARM_JOINTS:
        model.joint(joint)
    model.sensor(facts.IMU_QUAT_SENSOR)
    model.sensor(facts.IMU_GYRO_SENSOR)
    hinges = sum(model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE)
    assert hinges == len(facts.FEET) * len(facts.LEG_JOINTS) + len(facts.ARM_JOINTS) == model.nu


def test_height_in_the_zero_pose(model):
    data = mujoco.MjData(model)  # zero pose: straight legs, soles at z = 0
    mujoco.mj_forward(model, data)
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    tops, bottoms = [], []
    for g in np.flatnonzero(model.geom_bodyid > 0):
        centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        rotation = data.geom_xmat[g].reshape(3, 3)
        z = (rotation @ (corners * half + centre).T)[2] + data.geom_xpos[g, 2]
        tops.append(z.max())
        bottoms.append(z.min())
    assert max(tops) - min(bottoms) == pytest.approx(facts.HEIGHT_M, abs=0.005)


def test_the_soles_have_the_stated_size_and_stand_side_by_side(model, home):
    for side in facts.FEET:
        size = model.geom(facts.sole_geom(side)).size
        assert 2 * size[0] == pytest.approx(facts.SOLE_LENGTH_M)
        assert 2 * size[1] == pytest.approx(facts.SOLE_WIDTH_M)
    y = [home.site_xpos[model.site(facts.sole_site(s)).id, 1] for s in facts.FEET]
    assert y == pytest.approx([-facts.SOLE_Y_M, facts.SOLE_Y_M], abs=1e-6)  # right, left


def test_the_collision_geoms_are_in_the_stated_group(model):
    robot = model.geom_bodyid > 0
    colliding = robot & (model.geom_contype > 0)
    assert colliding.any()
    assert np.all(model.geom_group[colliding] == facts.COLLISION_GROUP)


def test_the_default_ball_is_the_humanoids_scaled_and_no_scene_file_holds_its_mass():
    assert facts.DEFAULT_BALL_MASS_KG == ball_mass_scaled_to(facts.TOTAL_MASS_KG)
    root = ET.parse(facts.SCENE_PENDULUM_XML).getroot()
    ball = next(g for g in root.iter("geom") if g.get("name") == BALL_GEOM)
    assert ball.get("mass") is None and ball.get("density") is None
