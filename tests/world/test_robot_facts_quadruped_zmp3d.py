"""The compiled paper-002 quadruped agrees with optobal.robots.quadruped_zmp3d."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from optobal.controllers.quadruped_zmp3d.params import RobotGeometry
from optobal.experiments.scenario import LEVELS_BY_READING
from optobal.robots import quadruped_zmp3d as facts
from optobal.sim.scene import DEFAULT_BALL_MASS_KG, ball_mass_scaled_to


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(facts.SCENE_FLAT_XML))


def test_the_scene_files_exist_and_the_robot_compiles_alone():
    for path in (facts.ROBOT_XML, facts.SCENE_FLAT_XML, facts.SCENE_TERRAIN_XML):
        assert path.is_file(), path
    robot = mujoco.MjModel.from_xml_path(str(facts.ROBOT_XML))
    assert robot.nq == 19 and robot.nv == 18 and robot.nu == 12


def test_names_exist_and_every_leg_joint_has_its_servo(model):
    assert model.body(facts.BASE_BODY).id >= 0
    assert model.joint(facts.ROOT_JOINT).type == mujoco.mjtJoint.mjJNT_FREE
    assert model.key(facts.HOME_KEY).id >= 0
    terrain = mujoco.MjModel.from_xml_path(str(facts.SCENE_TERRAIN_XML))
    assert terrain.hfield(facts.TERRAIN_HFIELD).id >= 0
    assert terrain.geom(facts.TERRAIN_HFIELD).id >= 0
    hinges = [model.joint(i).name for i in range(model.njnt)
              if model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE]  # fmt: skip
    assert sorted(hinges) == sorted(facts.JOINT_NAMES) and len(facts.JOINT_NAMES) == 12
    for name in facts.JOINT_NAMES:
        assert model.actuator(name).trnid[0] == model.joint(name).id
        assert model.dof_armature[model.joint(name).dofadr[0]] > 0.0
    for leg in range(4):
        assert model.site(facts.foot_site_name(leg)).id >= 0


def test_masses_are_table_1s(model):
    assert model.body(facts.BASE_BODY).mass[0] == pytest.approx(facts.BODY_MASS_KG)
    for leg in range(4):
        assert model.body(facts.thigh_body_name(leg)).mass[0] == pytest.approx(facts.THIGH_MASS_KG)
        assert model.body(facts.shank_body_name(leg)).mass[0] == pytest.approx(facts.SHANK_MASS_KG)
    # the 4 x 1 g hip links are the difference
    assert float(np.sum(model.body_mass)) == pytest.approx(facts.TOTAL_MASS_KG, abs=0.005)
    assert float(model.body_subtreemass[model.body(facts.BASE_BODY).id]) == pytest.approx(
        facts.TOTAL_MASS_KG, abs=0.005
    )


def test_lengths_and_the_base_box_are_table_1s(model):
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)  # qpos0: every leg straight down
    base = data.body(facts.BASE_BODY).xpos
    box = [g for g in range(model.ngeom) if model.geom_bodyid[g] == model.body(facts.BASE_BODY).id
           and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX]  # fmt: skip
    for g in box:
        np.testing.assert_allclose(model.geom_size[g], facts.BASE_HALF_EXTENTS_M)
    for leg in range(4):
        thigh, shank = facts.thigh_body_name(leg), facts.shank_body_name(leg)
        hip_z = data.body(thigh).xpos[2]
        assert hip_z == pytest.approx(base[2])  # hips at mid-height of the body
        assert abs(data.body(thigh).xpos[0] - base[0]) == pytest.approx(facts.BODY_LENGTH_M / 2)
        assert abs(data.body(thigh).xpos[1] - base[1]) == pytest.approx(facts.BODY_WIDTH_M / 2)
        assert hip_z - data.body(shank).xpos[2] == pytest.approx(facts.THIGH_LENGTH_M)
        foot = data.site(facts.foot_site_name(leg)).xpos
        assert data.body(shank).xpos[2] - foot[2] == pytest.approx(facts.SHANK_LENGTH_M)
        assert model.body(thigh).ipos[2] == pytest.approx(-facts.THIGH_COM_M)
        assert model.body(shank).ipos[2] == pytest.approx(-facts.SHANK_COM_M)
    feet = [model.geom(f"{name}_foot") for name in facts.LEG_NAMES]
    assert all(f.size[0] == pytest.approx(facts.FOOT_RADIUS_M) for f in feet)
    key = model.key(facts.HOME_KEY)
    assert key.qpos[2] == pytest.approx(facts.STANCE_HEIGHT_M)


def test_the_planner_model_and_the_defaults_are_the_facts():
    geometry = RobotGeometry()
    assert geometry.total_mass_kg == facts.TOTAL_MASS_KG
    assert geometry.body_length_m == facts.BODY_LENGTH_M
    assert facts.BALL_MASS_KG == ball_mass_scaled_to(facts.TOTAL_MASS_KG)  # bit for bit
    assert facts.BALL_MASS_KG == pytest.approx(DEFAULT_BALL_MASS_KG * 10.8 / 31.2)
    assert facts.DEFAULT_DROP_HEIGHT_M == LEVELS_BY_READING["A"]["moderate"]
