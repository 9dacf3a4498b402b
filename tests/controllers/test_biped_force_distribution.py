"""Paper 004: the biped scene, the equations as pure functions, and the controller."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from optobal.controllers import orientation
from optobal.controllers.biped_force_distribution import (
    controller,
    distribution,
    foot_force,
    params,
    posture,
)
from optobal.controllers.biped_force_distribution.state import StateReader
from optobal.errors import ConfigError
from optobal.robots import biped_force_distribution as facts

SCENE = facts.SCENE_XML
PAPER_MASS_KG = 21.446  # Table 1
RNG_SEED = 4  # paper number; any seed works

LEG_JOINTS = [f"{side}_{j}" for side in facts.FEET for j in facts.LEG_JOINTS]
ALL_JOINTS = LEG_JOINTS + list(facts.ARM_JOINTS)


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(SCENE))


def _home_data(model: mujoco.MjModel) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(facts.HOME_KEY).id)
    mujoco.mj_forward(model, data)
    return data


def _warnings(data: mujoco.MjData) -> int:
    return int(sum(w.number for w in data.warning))


def _simulate(
    model: mujoco.MjModel,
    duration_s: float,
    push_n: float = 0.0,
    push_start_s: float = 0.0,
    push_duration_s: float = 0.1,
    gains: params.ServoGains | None = None,
):
    """Run the controller from home; a force push_n along +x on the trunk for a while."""
    data = _home_data(model)
    reader = StateReader(model)
    ctrl = controller.BiPedForceDistributionController(gains=gains)
    ctrl.reset(reader.read(data), model)
    trunk = model.body(facts.TRUNK_BODY).id
    log = []
    for _ in range(round(duration_s / model.opt.timestep)):
        pushing = push_start_s <= data.time < push_start_s + push_duration_s
        data.xfrc_applied[trunk, 0] = push_n if pushing else 0.0
        mujoco.mj_step1(model, data)
        data.ctrl[:] = ctrl.step(reader.read(data))
        mujoco.mj_step2(model, data)
        log.append(ctrl.latest)
    return data, log


# --------------------------------------------------------------------------------------
# The scene


def test_scene_compiles_and_steps_under_bounded_random_torques_without_warnings(model):
    data = _home_data(model)
    rng = np.random.default_rng(RNG_SEED)
    lo, hi = model.actuator_ctrlrange.T
    for _ in range(300):
        data.ctrl[:] = rng.uniform(lo, hi) * 0.1
        mujoco.mj_step(model, data)
    assert _warnings(data) == 0
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))


def test_robot_has_fourteen_hinges_each_driven_by_a_motor_named_after_it(model):
    hinges = [
        model.joint(j).name
        for j in range(model.njnt)
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
    ]
    assert sorted(hinges) == sorted(ALL_JOINTS)
    assert model.nu == 14
    for a in range(model.nu):
        actuator = model.actuator(a)
        assert actuator.name == model.joint(actuator.trnid[0]).name
        assert model.actuator_gainprm[a, 0] == 1.0  # a torque motor, gear 1
        assert model.actuator_ctrllimited[a] and model.actuator_forcelimited[a]
        assert 5.0 <= actuator.ctrlrange[1] <= 50.0  # N m: small harmonic-drive joints


def test_every_body_joint_sensor_and_site_is_named(model):
    for kind, count in (
        ("body", model.nbody),
        ("joint", model.njnt),
        ("sensor", model.nsensor),
        ("site", model.nsite),
        ("actuator", model.nu),
    ):
        for i in range(count):
            assert getattr(model, kind)(i).name, f"{kind} {i} has no name"
    names = {model.sensor(i).name for i in range(model.nsensor)}
    assert {
        "right_ankle_force",
        "right_ankle_torque",
        "left_ankle_force",
        "left_ankle_torque",
        "imu_gyro",
        "imu_accel",
        "imu_quat",
    } <= names
    for site in ("trunk", "imu", "right_sole", "left_sole", "right_ankle_ft", "left_ankle_ft"):
        model.site(site)  # raises KeyError when missing


def test_every_hinge_has_armature_and_damping(model):
    for j in ALL_JOINTS:
        dof = model.joint(j).dofadr[0]
        assert 0.005 <= model.dof_armature[dof] <= 0.05
        assert model.dof_damping[dof] > 0.0


def test_robot_weighs_the_papers_mass_and_stands_about_one_point_two_metres(model):
    assert float(model.body_subtreemass[model.body(facts.TRUNK_BODY).id]) == pytest.approx(
        PAPER_MASS_KG, abs=1e-6
    )
    data = mujoco.MjData(model)  # zero pose: straight legs, soles at z = 0
    mujoco.mj_forward(model, data)
    tops, bottoms = [], []
    for g in range(model.ngeom):
        if model.geom_bodyid[g] == 0:
            continue  # the floor
        center, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        corners = (
            np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
            + center
        )
        z = (data.geom_xmat[g].reshape(3, 3) @ corners.T).T[:, 2] + data.geom_xpos[g, 2]
        tops.append(z.max())
        bottoms.append(z.min())
    assert min(bottoms) == pytest.approx(0.0, abs=1e-6)
    assert 1.15 <= max(tops) - min(bottoms) <= 1.25


def test_feet_are_flat_boxes_point_one_eight_long_and_point_one_wide(model):
    for side in facts.FEET:
        geom = model.geom(f"{side}_sole")
        assert geom.type[0] == mujoco.mjtGeom.mjGEOM_BOX
        assert 2 * geom.size[0] == pytest.approx(0.18)
        assert 2 * geom.size[1] == pytest.approx(0.10)
        assert geom.contype[0] == 1


def test_home_keyframe_stands_in_double_support_with_bent_knees(model):
    data = _home_data(model)
    for side in facts.FEET:
        sole = data.site(f"{side}_sole")
        assert abs(sole.xpos[2]) < 1e-3
        assert sole.xmat.reshape(3, 3)[:, 2] == pytest.approx([0, 0, 1], abs=1e-9)
        assert 0.3 <= data.joint(f"{side}_knee").qpos[0] <= 1.0
    com = data.subtree_com[model.body(facts.TRUNK_BODY).id]
    mid = 0.5 * (data.site("right_sole").xpos + data.site("left_sole").xpos)
    assert np.abs(com[:2] - mid[:2]).max() < 0.02


def test_ankle_sensors_corrected_for_foot_weight_give_the_contact_wrench_at_the_sole(model):
    data, _ = _simulate(model, 0.5)
    ctrl = controller.BiPedForceDistributionController()
    reader = StateReader(model)
    ctrl.reset(reader.read(data), model)
    mujoco.mj_forward(model, data)
    state = reader.read(data)
    for i, side in enumerate(facts.FEET):
        foot = model.body(f"{side}_foot").id
        sole = data.site(f"{side}_sole").xpos
        f_sum, n_sum = np.zeros(3), np.zeros(3)
        for c in range(data.ncon):
            contact = data.contact[c]
            if foot not in (model.geom_bodyid[contact.geom1], model.geom_bodyid[contact.geom2]):
                continue
            local = np.zeros(6)
            mujoco.mj_contactForce(model, data, c, local)
            f = contact.frame.reshape(3, 3).T @ local[:3]  # on geom2, world axes
            if model.geom_bodyid[contact.geom1] == foot:
                f = -f
            f_sum += f
            n_sum += np.cross(contact.pos - sole, f)
        measured = ctrl.measured_foot_wrench(state, i)
        np.testing.assert_allclose(measured[:3], f_sum, atol=0.2)
        np.testing.assert_allclose(measured[3:], n_sum, atol=0.05)
        assert measured[2] == pytest.approx(0.5 * PAPER_MASS_KG * 9.81, rel=0.05)


# --------------------------------------------------------------------------------------
# Eq. 7: K


def test_k_maps_foot_wrenches_to_the_sum_of_forces_and_moments_about_the_com():
    rng = np.random.default_rng(RNG_SEED)
    for _ in range(20):
        x_r, x_l = rng.normal(size=3), rng.normal(size=3)
        u = rng.normal(size=12)
        f_r, n_r, f_l, n_l = u[0:3], u[3:6], u[6:9], u[9:12]
        direct = np.concatenate([f_r + f_l, np.cross(x_r, f_r) + n_r + np.cross(x_l, f_l) + n_l])
        k = distribution.foot_to_com_matrix(x_r, x_l)
        np.testing.assert_allclose(k @ u, direct, atol=1e-12)


def test_skew_is_the_cross_product():
    a, b = np.array([1.0, -2.0, 0.5]), np.array([0.3, 4.0, -1.0])
    np.testing.assert_allclose(distribution.skew(a) @ b, np.cross(a, b))


# --------------------------------------------------------------------------------------
# Eq. 51-52: distribution


def _standing_k() -> np.ndarray:
    return distribution.foot_to_com_matrix(
        np.array([-0.004, -0.105, -0.545]), np.array([-0.004, 0.105, -0.545])
    )


def test_distribution_reproduces_the_com_wrench_exactly():
    rng = np.random.default_rng(RNG_SEED)
    k = _standing_k()
    for _ in range(20):
        u_c = rng.normal(size=6) * [20, 20, 200, 5, 5, 2]
        np.testing.assert_allclose(k @ distribution.distribute_wrench(k, u_c), u_c, atol=1e-9)


def test_distribution_equals_the_weighted_least_norm_solution_of_lstsq():
    rng = np.random.default_rng(RNG_SEED)
    k = _standing_k()
    w = np.array(params.TABLE1_WEIGHTS)
    for _ in range(10):
        u_c = rng.normal(size=6) * [20, 20, 200, 5, 5, 2]
        v = np.linalg.lstsq(k * w, u_c, rcond=None)[0]  # min ||v||, K W v = u_c
        np.testing.assert_allclose(distribution.distribute_wrench(k, u_c), w * v, atol=1e-9)


def test_feasible_null_space_perturbations_only_increase_the_weighted_norm():
    rng = np.random.default_rng(RNG_SEED)
    k = _standing_k()
    w = np.array(params.TABLE1_WEIGHTS)
    u_c = np.array([3.0, -2.0, 210.0, 1.0, -0.5, 0.2])
    u = distribution.distribute_wrench(k, u_c)
    null = np.linalg.svd(k)[2][6:].T  # (12, 6) basis of the null space of K
    best = np.linalg.norm(u / w)
    for _ in range(200):
        other = u + null @ rng.normal(size=6) * rng.uniform(1e-3, 10.0)
        np.testing.assert_allclose(k @ other, u_c, atol=1e-9)  # still feasible
        assert np.linalg.norm(other / w) > best


def test_small_yaw_weights_make_the_feet_turn_the_body_by_opposite_forces():
    k = _standing_k()
    u = distribution.distribute_wrench(k, np.array([0, 0, 0, 0, 0, 2.0]))  # pure yaw moment
    assert abs(u[5]) + abs(u[11]) < 0.01 * 2.0  # w6 = w12 = 0.01: foot yaw moments avoided
    # +z moment from x_R x f_R = 0.105 f_Rx: the right foot (y < 0) is pushed forward.
    assert u[0] == pytest.approx(-u[6]) and u[0] > 0


@pytest.mark.parametrize("index", [1, 4, 6, 12])
@pytest.mark.parametrize("bad", [0.0, -0.25, float("nan")])
def test_a_non_positive_weight_is_rejected_with_its_name(index, bad):
    weights = list(params.TABLE1_WEIGHTS)
    weights[index - 1] = bad
    with pytest.raises(ValueError, match=rf"\bw{index}\b"):
        distribution.distribute_wrench(_standing_k(), np.zeros(6), weights)
    with pytest.raises(ValueError, match=rf"\bw{index}\b"):
        params.ForceDistributionParams(weights=tuple(weights))


def test_a_wrong_number_of_weights_is_rejected():
    with pytest.raises(ValueError, match="12"):
        params.validate_weights((1.0,) * 11)


# --------------------------------------------------------------------------------------
# Eq. 26-27, 38-50: ZMP, posture law, CoM wrench


def test_zmp_of_a_vertical_force_is_its_point_of_application():
    point = np.array([0.03, -0.05, 0.0])
    f0, n0 = distribution.wrench_at_origin(point, np.array([0, 0, 200.0]), np.zeros(3))
    np.testing.assert_allclose(distribution.zmp_from_wrench(f0, n0), point[:2], atol=1e-12)
    with pytest.raises(ValueError, match="f_0z"):
        distribution.zmp_from_wrench(np.array([0, 0, -1.0]), np.zeros(3))


def _random_posture_case(rng, table1, scale=1.0):
    com = np.array([0.0, 0.0, 0.545]) + rng.normal(size=3) * [0.02, 0.02, 0.005] * scale
    ref = np.array([0.004, 0.0, 0.545])
    vel = rng.normal(size=3) * 0.05 * scale
    angles = rng.normal(size=3) * 0.03 * scale
    rate = rng.normal(size=3) * 0.1 * scale
    return com, ref, vel, angles, np.zeros(3), rate


def test_com_wrench_realises_the_commanded_zmp_including_the_df_terms():
    rng = np.random.default_rng(RNG_SEED)
    table1 = params.ForceDistributionParams()
    for _ in range(20):
        com, *rest = case = _random_posture_case(rng, table1)
        cmd = posture.posture_control(*case, table1)
        assert abs(cmd.df_cx_n) > 1e-3 and abs(cmd.df_cy_n) > 1e-3
        u_c = posture.com_wrench(com, cmd)
        f0, n0 = distribution.wrench_at_origin(com, u_c[:3], u_c[3:])
        np.testing.assert_allclose(distribution.zmp_from_wrench(f0, n0), cmd.zmp_m, atol=1e-12)


def test_reduced_model_under_the_control_law_has_the_designed_error_dynamics():
    """Eq. 28-33 driven by eq. 38-50 (ZMP inside limits): m p'' = -m (K e + K v) + df."""
    rng = np.random.default_rng(RNG_SEED)
    p = params.ForceDistributionParams()
    for _ in range(20):
        com, ref, vel, angles, angles_ref, rate = case = _random_posture_case(rng, p, 0.3)
        cmd = posture.posture_control(*case, p)
        np.testing.assert_array_equal(cmd.zmp_m, cmd.zmp_desired_m)  # not clipped
        u_c = posture.com_wrench(com, cmd)
        e = com - ref
        m, jx, jy, jz = p.mass_kg, p.inertia_x_kg_m2, p.inertia_y_kg_m2, p.inertia_z_kg_m2
        assert u_c[0] == pytest.approx(-m * (p.k11 * e[0] + p.k12 * vel[0]) + cmd.df_cx_n)
        assert u_c[1] == pytest.approx(-m * (p.k21 * e[1] + p.k22 * vel[1]) + cmd.df_cy_n)
        assert u_c[2] - m * p.gravity_m_s2 == pytest.approx(-m * (p.k31 * e[2] + p.k32 * vel[2]))
        assert u_c[3] == pytest.approx(-jx * (p.k41 * angles[0] + p.k42 * rate[0]))
        assert u_c[4] == pytest.approx(-jy * (p.k51 * angles[1] + p.k52 * rate[1]))
        assert u_c[5] == pytest.approx(-jz * (p.k61 * angles[2] + p.k62 * rate[2]))


def test_zmp_commands_stay_inside_the_table1_limits_however_large_the_error():
    rng = np.random.default_rng(RNG_SEED)
    p = params.ForceDistributionParams()
    clipped = 0
    for _ in range(200):
        case = _random_posture_case(rng, p, scale=20.0)
        case[0][2] = 0.545  # keep a positive height
        cmd = posture.posture_control(*case, p)
        assert -0.071 <= cmd.zmp_m[0] <= 0.071
        assert -0.148 <= cmd.zmp_m[1] <= 0.148
        clipped += not np.array_equal(cmd.zmp_m, cmd.zmp_desired_m)
        u_c = posture.com_wrench(case[0], cmd)
        f0, n0 = distribution.wrench_at_origin(case[0], u_c[:3], u_c[3:])
        zmp = distribution.zmp_from_wrench(f0, n0)
        assert np.all(np.abs(zmp) <= [0.071 + 1e-12, 0.148 + 1e-12])
    assert clipped > 100  # the limits were exercised


def test_clip_zmp_leaves_inside_points_alone_and_projects_outside_ones():
    np.testing.assert_array_equal(
        posture.clip_zmp(np.array([0.01, -0.02]), (-0.071, 0.071), (-0.148, 0.148)), [0.01, -0.02]
    )
    np.testing.assert_array_equal(
        posture.clip_zmp(np.array([0.5, -0.5]), (-0.071, 0.071), (-0.148, 0.148)), [0.071, -0.148]
    )


def test_commanded_vertical_force_never_pulls_on_the_ground():
    p = params.ForceDistributionParams()
    cmd = posture.posture_control(
        np.array([0, 0, 0.7]),
        np.array([0, 0, 0.5]),
        np.array([0, 0, 1.0]),
        np.zeros(3),
        np.zeros(3),
        np.zeros(3),
        p,
    )
    assert cmd.f_cz_n == pytest.approx(p.f_cz_min_fraction * p.mass_kg * p.gravity_m_s2)


def test_body_angles_of_a_pure_pitch_quaternion_are_that_pitch():
    angle = 0.03
    quat = np.array([np.cos(angle / 2), 0.0, np.sin(angle / 2), 0.0])
    np.testing.assert_allclose(orientation.body_angles_from_quat(quat), [0, angle, 0], atol=1e-12)


def test_admittance_drives_a_spring_held_foot_force_to_its_reference():
    stiffness = 2000.0  # N/m, foot held by a spring: f = f0 - k offset
    offset, f0, f_des = np.zeros(6), np.full(6, 10.0), np.full(6, 4.0)
    compliance = np.full(6, 0.002)
    for _ in range(5000):
        measured = f0 - stiffness * offset
        offset = foot_force.admittance_step(
            offset, measured, f_des, compliance, 0.0, 1e-3, np.full(6, 1.0)
        )
    np.testing.assert_allclose(f0 - stiffness * offset, f_des, atol=1e-6)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("mass_kg", 0.0),
        ("inertia_y_kg_m2", -1.0),
        ("k31", -1.0),
        ("k62", float("nan")),
        ("zmp_x_limits_m", (0.071, -0.071)),
        ("zmp_y_limits_m", (0.1, 0.1)),
        ("f_cz_min_fraction", 0.0),
    ],
)
def test_bad_posture_parameters_are_rejected_with_their_name(field, value):
    with pytest.raises(ValueError, match=field):
        params.ForceDistributionParams(**{field: value})


@pytest.mark.parametrize("field", [f.name for f in dataclasses.fields(params.ServoGains)])
def test_bad_servo_gains_are_rejected_with_their_name(field):
    with pytest.raises(ValueError, match=field):
        params.ServoGains(**{field: -1.0})


def test_table1_values_are_the_defaults():
    p = params.ForceDistributionParams()
    assert (p.mass_kg, p.inertia_x_kg_m2, p.inertia_y_kg_m2, p.inertia_z_kg_m2) == (
        21.446,
        1.0,
        1.5,
        1.5,
    )
    assert (p.k11, p.k12, p.k21, p.k22, p.k31, p.k32) == (1.0, 2.0, 4.0, 4.0, 100.0, 20.0)
    assert (p.k41, p.k42, p.k51, p.k52, p.k61, p.k62) == (100.0, 20.0, 10.0, 20.0, 25.0, 10.0)
    assert p.zmp_x_limits_m == (-0.071, 0.071) and p.zmp_y_limits_m == (-0.148, 0.148)
    assert p.weights == (1, 1, 1, 0.25, 0.25, 0.01) * 2


# --------------------------------------------------------------------------------------
# The controller in the simulator


def test_step_before_reset_is_refused(model):
    with pytest.raises(ValueError, match="reset"):
        controller.BiPedForceDistributionController().step(
            StateReader(model).read(_home_data(model))
        )


def test_reset_without_a_home_keyframe_is_refused():
    bare = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")
    with pytest.raises(ValueError, match="home"):
        controller.BiPedForceDistributionController().reset(None, bare)


def test_the_state_is_a_read_only_copy_and_the_controller_reports_scalars(model):
    data = _home_data(model)
    reader = StateReader(model)
    state = reader.read(data)
    with pytest.raises(ValueError, match="read-only"):
        state.qpos[0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        state.feet[0].jacobian[0, 0] = 1.0
    data.qpos[0] += 0.1  # the state does not follow the data
    assert state.qpos[0] == pytest.approx(data.qpos[0] - 0.1)
    law = controller.make_controller("force-distribution")
    assert law.telemetry() == {}
    law.reset(state, model)
    law.step(state)
    scalars = law.telemetry()
    assert {"com_error_x_m", "pitch_error_rad", "zmp_measured_x_m"} <= set(scalars)
    assert all(type(v) is float for v in scalars.values())


def test_the_ablation_switches_the_foot_force_layer_off_and_unknown_names_are_refused():
    bare = controller.servo_gains("force-distribution-no-admittance")
    assert bare.force_compliance_m_per_n_s == 0.0 and bare.moment_compliance_rad_per_n_m_s == 0.0
    assert controller.servo_gains("force-distribution") == params.ServoGains()
    with pytest.raises(ConfigError, match="controller='mpc'.*force-distribution"):
        controller.make_controller("mpc")


def test_stands_still_with_the_measured_zmp_on_the_soles_and_no_drift(model):
    """Fig. 5-6 without a disturbance: nothing excites the loops, so the CoM and the body
    angles stay within a fortieth of the paper's bounds (+-0.03 m, +-0.04 rad) and the
    measured ZMP on the soles (+-0.09 m, Fig. 6a), with no MuJoCo warning."""
    data, log = _simulate(model, 5.0)
    assert _warnings(data) == 0
    com_err = np.array([t.com_error_m for t in log])
    angle_err = np.array([t.body_angle_error_rad for t in log])
    zmp = np.array([t.zmp_measured_m for t in log])
    assert np.all(np.isfinite(np.array([t.foot_wrench_desired for t in log])))
    assert np.abs(com_err).max() < 0.03 / 40 and np.abs(angle_err).max() < 0.04 / 40
    assert np.abs(zmp[:, 0]).max() < 0.5 * facts.SOLE_LENGTH_M


def test_force_control_keeps_the_measured_zmp_further_from_the_toe_than_the_bare_servo(model):
    bare = params.ServoGains(force_compliance_m_per_n_s=0.0, moment_compliance_rad_per_n_m_s=0.0)
    peaks = []
    for gains in (None, bare):
        data, log = _simulate(model, 2.5, push_n=20.0, push_start_s=0.5, gains=gains)
        assert _warnings(data) == 0
        peaks.append(max(t.zmp_measured_m[0] for t in log))
    assert peaks[0] < peaks[1] - 0.005


def test_torques_are_finite_and_within_the_actuator_limits(model):
    data = _home_data(model)
    reader = StateReader(model)
    law = controller.BiPedForceDistributionController()
    law.reset(reader.read(data), model)
    data.qpos[7:] += np.random.default_rng(RNG_SEED).normal(size=model.nq - 7) * 0.2
    mujoco.mj_forward(model, data)
    ctrl = law.step(reader.read(data))
    lo, hi = model.actuator_ctrlrange.T
    assert ctrl.shape == (model.nu,) and np.all(np.isfinite(ctrl))
    assert np.all(ctrl >= lo) and np.all(ctrl <= hi)


def test_same_run_twice_gives_identical_trajectories(model):
    runs = [_simulate(model, 1.0, push_n=25.0, push_start_s=0.3) for _ in range(2)]
    (data_a, log_a), (data_b, log_b) = runs
    np.testing.assert_array_equal(data_a.qpos, data_b.qpos)
    np.testing.assert_array_equal(
        np.array([t.zmp_measured_m for t in log_a]), np.array([t.zmp_measured_m for t in log_b])
    )
