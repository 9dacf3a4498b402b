"""The compiled paper-000 quadruped agrees with optobal.robots.quadruped_decoupling."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from optobal.controllers.quadruped_decoupling.params import GaitParams, RobotGeometry
from optobal.robots import quadruped_decoupling as facts
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.scene import BALL_GEOM, PENDULUM_HINGE, PIVOT_BODY, ball_mass_scaled_to


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(facts.SCENE_XML))


def _at_key(model: mujoco.MjModel, key: str) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(key).id)
    mujoco.mj_forward(model, data)
    return data


def test_the_scene_files_exist_and_the_robot_alone_compiles():
    for path in (facts.ROBOT_XML, facts.SCENE_XML, facts.SCENE_PENDULUM_XML):
        assert path.is_file(), path
    alone = mujoco.MjModel.from_xml_path(str(facts.ROBOT_XML))
    assert mujoco.mj_getTotalmass(alone) == pytest.approx(facts.TOTAL_MASS_KG, abs=1e-9)


def test_total_trunk_and_link_masses_are_the_facts(model):
    assert mujoco.mj_getTotalmass(model) == pytest.approx(facts.TOTAL_MASS_KG, abs=1e-9)
    assert model.body_mass[model.body(facts.TRUNK_BODY).id] == pytest.approx(facts.TRUNK_MASS_KG)
    masses = {"hip": facts.HIP_MASS_KG, "upper_leg": facts.UPPER_LEG_MASS_KG,
              "lower_leg": facts.LOWER_LEG_MASS_KG}  # fmt: skip
    for leg in range(4):
        for link in facts.LINK_BODIES:
            body = model.body(facts.link_body_name(leg, link))
            assert model.body_mass[body.id] == pytest.approx(masses[link])
    legs = 4 * sum(masses.values())
    assert facts.TRUNK_MASS_KG + legs == pytest.approx(facts.TOTAL_MASS_KG, abs=1e-9)


def test_every_named_element_exists(model):
    model.body(facts.TRUNK_BODY)
    model.geom(facts.TRUNK_COLLISION_GEOM)
    assert model.joint(facts.ROOT_JOINT).type[0] == mujoco.mjtJoint.mjJNT_FREE
    model.key(facts.HOME_KEY)
    model.key(facts.START_KEY)
    model.site(facts.IMU_SITE)
    model.sensor(facts.IMU_QUAT_SENSOR)
    model.sensor(facts.IMU_GYRO_SENSOR)
    for leg in range(4):
        model.site(facts.foot_site_name(leg))
        model.geom(facts.foot_geom_name(leg))
        model.sensor(facts.touch_sensor_name(leg))
    for name in facts.JOINT_NAMES:
        assert model.joint(name).type[0] == mujoco.mjtJoint.mjJNT_HINGE
        assert model.actuator_trnid[model.actuator(name).id, 0] == model.joint(name).id
    assert len(facts.JOINT_NAMES) == model.nu == 12


def test_lengths_foot_radius_hips_and_trunk_box(model):
    data = _at_key(model, facts.HOME_KEY)
    trunk = model.body(facts.TRUNK_BODY).id
    assert data.xpos[trunk, 2] == pytest.approx(facts.COM_HEIGHT_M, abs=1e-9)
    hx, hy, hz = facts.HIP_OFFSET_M
    for leg, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, -1), (-1, 1))):
        hip = model.body(facts.link_body_name(leg, "hip")).id
        np.testing.assert_allclose(model.body_pos[hip], [sx * hx, sy * hy, -hz])
        upper = model.body(facts.link_body_name(leg, "upper_leg")).id
        lower = model.body(facts.link_body_name(leg, "lower_leg")).id
        assert abs(model.body_pos[upper, 1]) == pytest.approx(facts.L0_M)
        assert -model.body_pos[lower, 2] == pytest.approx(facts.L1_M)
        foot = model.geom(facts.foot_geom_name(leg))
        assert -foot.pos[2] == pytest.approx(facts.L2_M)
        assert foot.size[0] == pytest.approx(facts.FOOT_RADIUS_M)
    box = model.geom(facts.TRUNK_COLLISION_GEOM)
    np.testing.assert_allclose(box.size, facts.TRUNK_HALF_EXTENTS_M)


def test_motor_limits_timestep_and_gravity(model):
    for name in facts.JOINT_NAMES:
        act = model.actuator(name).id
        np.testing.assert_allclose(model.actuator_ctrlrange[act], [-230.0, 230.0])
        assert model.actuator_forcerange[act, 1] == facts.TORQUE_LIMIT_N_M
    assert model.opt.timestep == facts.TIMESTEP_S
    np.testing.assert_array_equal(model.opt.gravity, [0.0, 0.0, -GRAVITY_M_S2])


def test_the_controllers_table_one_defaults_are_the_facts():
    g = RobotGeometry()
    assert (g.total_mass_kg, g.l0_m, g.l1_m, g.l2_m, g.foot_radius_m) == (
        facts.TOTAL_MASS_KG, facts.L0_M, facts.L1_M, facts.L2_M, facts.FOOT_RADIUS_M)  # fmt: skip
    assert (g.hip_x_m, g.hip_y_m, g.hip_z_m) == facts.HIP_OFFSET_M
    assert g.trunk_mass_kg == pytest.approx(facts.TRUNK_MASS_KG)
    assert GaitParams().control_period_s == facts.TIMESTEP_S


def test_the_pendulum_scene_holds_no_ball_mass_and_the_default_ball_is_scaled():
    assert "mass=" not in _ball_line(facts.SCENE_PENDULUM_XML.read_text())
    assert facts.BALL_MASS_KG == ball_mass_scaled_to(facts.TOTAL_MASS_KG)  # exactly
    spec = mujoco.MjSpec.from_file(str(facts.SCENE_PENDULUM_XML))
    model = spec.compile()
    ball = model.geom(BALL_GEOM)
    assert ball.size[0] == facts.SCENE_BALL_RADIUS_M
    assert -ball.pos[2] == facts.SCENE_ROD_LENGTH_M
    model.body(PIVOT_BODY)
    model.joint(PENDULUM_HINGE)


def _ball_line(xml: str) -> str:
    start = xml.index('<geom name="ball"')
    return xml[start : xml.index("/>", start)]
