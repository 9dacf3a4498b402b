"""The compiled COMAN-like model agrees with DESIGN.md's figures and optobal.robots.coman."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from optobal.robots import coman


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(coman.ROBOT_XML))


def test_total_mass_is_31_2_kg_within_half_a_percent(model):
    assert model.body_mass.sum() == pytest.approx(coman.TOTAL_MASS, rel=0.005)


def test_height_in_the_zero_pose_is_0_945_m_within_1_cm(model):
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    sole_z = data.site(coman.SOLE_SITE["r"]).xpos[2]
    top_z = data.site(coman.HEAD_TOP_SITE).xpos[2]
    assert top_z - sole_z == pytest.approx(coman.HEIGHT, abs=0.01)


def test_25_link_dofs_legs_2x6_waist_3_arms_2x5_one_hinge_per_body(model):
    hinges = [
        model.joint(i)
        for i in range(model.njnt)
        if model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE
    ]
    links = [j.name for j in hinges if not j.name.endswith(coman.MOTOR_SUFFIX)]
    assert sorted(links) == sorted(coman.LINK_JOINTS)
    assert (
        len(coman.SEA_JOINTS) == 12 and len(coman.WAIST_JOINTS) == 3 and len(coman.ARM_JOINTS) == 10
    )
    bodies = [int(model.jnt_bodyid[model.joint(n).id]) for n in coman.LINK_JOINTS]
    assert len(set(bodies)) == len(bodies), "a body carries more than one link hinge"
    for b in range(1, model.nbody):
        assert model.body_jntnum[b] <= 1


def test_each_leg_joint_is_an_sea_with_rotor_inertia_and_a_spring_tendon(model):
    for name in coman.SEA_JOINTS:
        rotor = model.joint(coman.motor_joint(name))
        assert model.dof_armature[rotor.dofadr[0]] == pytest.approx(coman.ROTOR_INERTIA)
        assert model.dof_damping[rotor.dofadr[0]] == pytest.approx(coman.ROTOR_DAMPING)
        tendon = model.tendon(coman.spring_tendon(name))
        assert float(np.ravel(model.tendon_stiffness[tendon.id])[0]) == pytest.approx(
            coman.spring_stiffness(name)
        )
        # the motor actuator drives the rotor, not the link
        act = model.actuator(name)
        assert model.actuator_trnid[act.id, 0] == rotor.id
        assert model.actuator_forcerange[act.id, 1] == pytest.approx(coman.torque_limit(name))
    assert coman.K_SAGITTAL == 395.0


def test_waist_and_arm_joints_are_position_servos(model):
    for name in coman.SERVO_JOINTS:
        act = model.actuator(name)
        assert model.actuator_trnid[act.id, 0] == model.joint(name).id
        assert model.actuator_gainprm[act.id, 0] > 100.0  # stiff: kp [N m/rad]
        assert model.actuator_biastype[act.id] == mujoco.mjtBias.mjBIAS_AFFINE


def test_soles_are_0_20_by_0_10_m_with_toe_0_13_and_heel_0_07_from_the_ankle(model):
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    for side in coman.SIDES:
        sole = model.geom(coman.SOLE_GEOM[side])
        assert 2 * sole.size[0] == pytest.approx(coman.FOOT_LENGTH)
        assert 2 * sole.size[1] == pytest.approx(coman.FOOT_WIDTH)
        ankle = data.site(coman.ANKLE_FT_SITE[side]).xpos
        x = data.geom_xpos[sole.id][0]
        assert x + sole.size[0] - ankle[0] == pytest.approx(coman.TOE_FROM_ANKLE)
        assert ankle[0] - (x - sole.size[0]) == pytest.approx(coman.HEEL_FROM_ANKLE)
        assert ankle[2] - (data.geom_xpos[sole.id][2] - sole.size[2]) == pytest.approx(
            coman.ANKLE_HEIGHT
        )


def test_head_camera_is_640x480_with_58_by_45_degree_field_of_view(model):
    cam = model.camera(coman.CAMERA)
    assert tuple(model.cam_resolution[cam.id]) == (640, 480)
    fovy = float(model.cam_fovy[cam.id])
    fovx = 2 * math.degrees(math.atan(math.tan(math.radians(fovy) / 2) * 640 / 480))
    assert fovy == pytest.approx(45.0) and fovx == pytest.approx(58.0, abs=0.5)


def test_centred_stance_stands_in_double_support_with_the_com_over_the_polygon_centre(model):
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(coman.STANCE_KEYS["centred"]).id)
    mujoco.mj_forward(model, data)
    soles = [data.site(coman.SOLE_SITE[s]).xpos for s in coman.SIDES]
    assert all(abs(p[2]) < 1e-4 for p in soles)
    centre = np.mean(soles, axis=0)
    com = data.subtree_com[model.body(coman.BASE_BODY).id]
    assert np.linalg.norm(com[:2] - centre[:2]) < 1e-3



def test_zero_stance_has_every_joint_at_zero_and_the_com_over_the_ankle_line(model):
    # paper 003 sec. V-A: the fixed-gain robots stand "in a fixed pose about the zero position"
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(coman.STANCE_KEYS["zero"]).id)
    mujoco.mj_forward(model, data)
    for name in coman.LINK_JOINTS:
        assert data.qpos[model.joint(name).qposadr[0]] == 0.0, name
    soles = [data.site(coman.SOLE_SITE[s]).xpos for s in coman.SIDES]
    assert all(abs(p[2]) < 1e-4 for p in soles)
    ankles = [data.site(coman.ANKLE_FT_SITE[s]).xpos for s in coman.SIDES]
    com = data.subtree_com[model.body(coman.BASE_BODY).id]
    assert abs(com[0] - np.mean(ankles, axis=0)[0]) < 0.005  # within 5 mm of the ankle line
    heel = np.mean(ankles, axis=0)[0] - coman.HEEL_FROM_ANKLE
    assert com[0] - heel == pytest.approx(0.071, abs=0.002)  # the backward margin
