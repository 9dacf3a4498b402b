"""Paper 000: the Table I robot, the equations as pure functions, and the trot."""

from __future__ import annotations

import hashlib
import json

import mujoco
import numpy as np
import pytest

from optobal.controllers.quadruped_decoupling import decoupling as dc
from optobal.controllers.quadruped_decoupling import gait, kinematics, metrics, params, trot
from optobal.controllers.quadruped_decoupling.controller import (
    DecouplingTrotController,
    limit_torques,
)
from optobal.controllers.quadruped_decoupling.scenario import TrotConfig
from optobal.controllers.quadruped_decoupling.state import StateReader
from optobal.errors import ConfigError
from optobal.robots import quadruped_decoupling as facts
from optobal.runs.outcome import AFTER_FALL_S
from optobal.runs.units import GRAVITY_M_S2

GEOM = params.RobotGeometry()
GAINS = params.VmcGains()
RNG_SEED = 0  # paper 000; any seed works


def _home_contact_points() -> np.ndarray:
    """The ground contact points (4, 3) of the compiled model's ``home`` keyframe, relative
    to the trunk CoM: the foot-sphere centres less one foot radius (measured, not typed)."""
    model = mujoco.MjModel.from_xml_path(str(facts.SCENE_XML))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(facts.HOME_KEY).id)
    mujoco.mj_forward(model, data)
    trunk = data.xpos[model.body(facts.TRUNK_BODY).id]
    sites = np.array([data.site_xpos[model.site(facts.foot_site_name(i)).id] for i in range(4)])
    radius = model.geom(facts.foot_geom_name(0)).size[0]
    return sites - trunk - np.array([0.0, 0.0, radius])


# The balanced posture's diagonal stance (legs 1-3): foot 1 as the model has it, foot 3
# its mirror through the CoM's vertical (eq. 16: d_x3 = -d_x1, d_y3 = -d_y1, d_z3 = d_z1).
HOME_CONTACTS = _home_contact_points()
FOOT_1 = HOME_CONTACTS[0]
FOOT_3 = FOOT_1 * np.array([-1.0, -1.0, 1.0])
H = -float(FOOT_1[2])  # the CoM's height above the ground in `home`
WEIGHT_N = GEOM.total_mass_kg * GRAVITY_M_S2


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(facts.SCENE_XML))


def _key_data(model: mujoco.MjModel, key: str) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(key).id)
    mujoco.mj_forward(model, data)
    return data


def _foot_sites(model, data) -> np.ndarray:
    return np.array([data.site_xpos[model.site(facts.foot_site_name(i)).id] for i in range(4)])


# --------------------------------------------------------------------------------------
# The scene (Table I)


@pytest.mark.parametrize("xml", [facts.SCENE_XML, facts.SCENE_PENDULUM_XML], ids=lambda p: p.name)
def test_scene_compiles_and_steps_under_bounded_random_torques_without_warnings(xml):
    model = mujoco.MjModel.from_xml_path(str(xml))
    data = _key_data(model, facts.HOME_KEY)
    rng = np.random.default_rng(RNG_SEED)
    lo, hi = model.actuator_ctrlrange.T
    for _ in range(300):
        data.ctrl[:] = 0.05 * rng.uniform(lo, hi)
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning)
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))


def test_every_body_joint_actuator_sensor_and_site_is_named(model):
    kinds = {
        mujoco.mjtObj.mjOBJ_BODY: model.nbody,
        mujoco.mjtObj.mjOBJ_JOINT: model.njnt,
        mujoco.mjtObj.mjOBJ_ACTUATOR: model.nu,
        mujoco.mjtObj.mjOBJ_SENSOR: model.nsensor,
        mujoco.mjtObj.mjOBJ_SITE: model.nsite,
    }
    for obj, count in kinds.items():
        start = 1 if obj == mujoco.mjtObj.mjOBJ_BODY else 0  # the world body
        assert all(mujoco.mj_id2name(model, obj, i) for i in range(start, count)), obj


def test_twelve_hinges_hip_roll_pitch_knee_each_driven_by_a_230_n_m_motor_of_its_name(model):
    for name in facts.JOINT_NAMES:
        joint = model.joint(name)
        assert joint.type[0] == mujoco.mjtJoint.mjJNT_HINGE
        act = model.actuator(name)
        assert model.actuator_trnid[act.id, 0] == joint.id
        np.testing.assert_allclose(model.actuator_ctrlrange[act.id], [-230.0, 230.0])
        np.testing.assert_allclose(model.actuator_forcerange[act.id], [-230.0, 230.0])
    axes = {"hip_roll": [1, 0, 0], "hip_pitch": [0, 1, 0], "knee": [0, 1, 0]}
    for leg in range(4):
        for role, axis in axes.items():
            np.testing.assert_allclose(
                model.jnt_axis[model.joint(facts.joint_name(leg, role)).id], axis
            )
    assert model.nu == 12


def test_masses_and_foot_radius_are_table_one(model):
    assert mujoco.mj_getTotalmass(model) == pytest.approx(45.0, abs=1e-9)
    for leg in range(4):
        name = facts.LEG_NAMES[leg]
        assert model.body_mass[model.body(f"{name}_hip").id] == pytest.approx(0.5)
        assert model.body_mass[model.body(f"{name}_upper_leg").id] == pytest.approx(0.3)
        assert model.body_mass[model.body(f"{name}_lower_leg").id] == pytest.approx(0.137)
        foot = model.geom(facts.foot_geom_name(leg))
        assert foot.size[0] == pytest.approx(0.0351)
    assert model.opt.timestep == pytest.approx(0.001)  # Table III control period


def test_home_keyframe_has_the_com_at_table_one_height_and_feet_on_the_floor(model):
    data = _key_data(model, facts.HOME_KEY)
    trunk = data.xpos[model.body(facts.TRUNK_BODY).id]
    assert trunk[2] == pytest.approx(0.599, abs=1e-9)
    feet = _foot_sites(model, data)
    np.testing.assert_allclose(feet[:, 2], 0.0351, atol=1e-6)  # sphere resting on z = 0
    mp_13 = 0.5 * (feet[0] + feet[2])
    np.testing.assert_allclose(mp_13[:2], trunk[:2], atol=1e-6)  # CMPG over MP


def test_trot_start_keyframe_puts_the_cmpg_three_centimetres_ahead_of_mp(model):
    data = _key_data(model, facts.START_KEY)
    trunk = data.xpos[model.body(facts.TRUNK_BODY).id]
    feet = _foot_sites(model, data)
    for i, j in params.DIAGONALS:
        mp = 0.5 * (feet[i] + feet[j])
        assert trunk[0] - mp[0] == pytest.approx(0.03, abs=1e-6)


# --------------------------------------------------------------------------------------
# Leg kinematics (eq. 7-8) and Jacobians (eq. 12, 29)


def test_leg_kinematics_matches_the_mujoco_foot_sites_at_random_angles(model):
    rng = np.random.default_rng(RNG_SEED)
    data = mujoco.MjData(model)
    qadr = [[model.joint(facts.joint_name(leg, r)).qposadr[0] for r in facts.JOINT_ROLES]
            for leg in range(4)]  # fmt: skip
    for _ in range(5):
        mujoco.mj_resetData(model, data)
        angles = rng.uniform([-0.5, -0.8, -2.2], [0.5, 1.5, -0.2], size=(4, 3))
        for leg in range(4):
            data.qpos[qadr[leg]] = angles[leg]
        mujoco.mj_forward(model, data)
        trunk = data.xpos[model.body(facts.TRUNK_BODY).id]
        for leg in range(4):
            ours = trunk + kinematics.foot_position(angles[leg], leg, GEOM)
            np.testing.assert_allclose(ours, _foot_sites(model, data)[leg], atol=1e-9)


@pytest.mark.parametrize("leg", range(4))
def test_leg_jacobian_is_the_derivative_of_the_kinematics(leg):
    rng = np.random.default_rng(leg)
    theta = rng.uniform([-0.5, -0.8, -2.2], [0.5, 1.5, -0.2])
    eps = 1e-6
    numeric = np.column_stack(
        [
            (kinematics.foot_position(theta + eps * e, leg, GEOM)
             - kinematics.foot_position(theta - eps * e, leg, GEOM)) / (2 * eps)
            for e in np.eye(3)
        ]
    )  # fmt: skip
    np.testing.assert_allclose(kinematics.foot_jacobian(theta, leg, GEOM), numeric, atol=1e-8)


def _random_pose(model, rng):
    data = _key_data(model, facts.HOME_KEY)
    quat = np.array([1.0, 0.0, 0.0, 0.0]) + 0.1 * rng.standard_normal(4)
    data.qpos[3:7] = quat / np.linalg.norm(quat)
    angles = np.array([0.0, 0.7, -1.4]) + 0.2 * rng.standard_normal((4, 3))
    for leg in range(4):
        for k, role in enumerate(facts.JOINT_ROLES):
            data.qpos[model.joint(facts.joint_name(leg, role)).qposadr[0]] = angles[leg, k]
    mujoco.mj_forward(model, data)
    rotation = data.xmat[model.body(facts.TRUNK_BODY).id].reshape(3, 3).copy()
    return data, angles, rotation


def _dofs(model, leg):
    return [model.joint(facts.joint_name(leg, r)).dofadr[0] for r in facts.JOINT_ROLES]


def test_contact_jacobian_is_mujocos_jacobian_of_the_lower_leg_point_at_the_ground(model):
    data, angles, rotation = _random_pose(model, np.random.default_rng(3))
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for leg in range(4):
        site = data.site_xpos[model.site(facts.foot_site_name(leg)).id]
        point = site - np.array([0.0, 0.0, GEOM.foot_radius_m])
        body = model.body(f"{facts.LEG_NAMES[leg]}_lower_leg").id
        mujoco.mj_jac(model, data, jacp, jacr, point, body)
        ours = kinematics.contact_jacobian(angles[leg], leg, GEOM, rotation)
        np.testing.assert_allclose(ours, jacp[:, _dofs(model, leg)], atol=1e-9)
        # ... and differs from the sphere centre's by the foot radius (eq. 12 bug found):
        centre = rotation @ kinematics.foot_jacobian(angles[leg], leg, GEOM)
        assert np.abs(ours - centre).max() > 0.02


def test_leg_gravity_torques_are_mujocos_gravity_torques_of_each_leg_at_rest(model):
    data, angles, rotation = _random_pose(model, np.random.default_rng(4))
    for leg in range(4):
        ours = kinematics.leg_gravity_torques(angles[leg], leg, GEOM, rotation)
        np.testing.assert_allclose(ours, data.qfrc_bias[_dofs(model, leg)], atol=1e-9)


def test_inverse_kinematics_returns_the_angles_that_reach_the_point():
    for leg in range(4):
        target = kinematics.hip_position(leg, GEOM) + np.array(
            [0.05, params.LEG_SIDE[leg] * 0.14, -0.5]
        )
        theta = kinematics.leg_inverse_kinematics(target, leg, GEOM)
        np.testing.assert_allclose(kinematics.foot_position(theta, leg, GEOM), target, atol=1e-10)
        assert theta[2] < 0.0  # knee bent backward


def test_inverse_kinematics_refuses_a_point_out_of_reach():
    with pytest.raises(ValueError, match="out of reach"):
        kinematics.leg_inverse_kinematics(FOOT_1 + np.array([0.0, 0.0, -1.0]), 0, GEOM)


# --------------------------------------------------------------------------------------
# Decoupling (eq. 3, 6, 9-17, 31)


def test_m1_has_rank_five_for_a_symmetric_diagonal_stance_and_six_after_the_amendment():
    m1 = dc.decoupling_matrix(FOOT_1, FOOT_3)
    assert np.linalg.matrix_rank(m1) == 5
    assert np.linalg.matrix_rank(dc.amended_matrix(m1, "x")) == 6
    assert np.linalg.matrix_rank(dc.amended_matrix(m1, "y")) == 6


def test_m1_null_space_is_the_squeeze_along_the_line_between_the_feet():
    m1 = dc.decoupling_matrix(FOOT_1, FOOT_3)
    u = FOOT_3 - FOOT_1
    np.testing.assert_allclose(m1 @ np.concatenate([u, -u]), 0.0, atol=1e-12)


def test_m1_maps_foot_forces_to_their_sum_and_moment_about_the_com():
    rng = np.random.default_rng(RNG_SEED)
    f = rng.normal(size=6)
    wrench = dc.wrench_of_forces(FOOT_1, FOOT_3, f)
    np.testing.assert_allclose(wrench[:3], f[:3] + f[3:])
    np.testing.assert_allclose(wrench[3:], np.cross(FOOT_1, f[:3]) + np.cross(FOOT_3, f[3:]))


@pytest.mark.parametrize("passive", ["x", "y"])
def test_grfs_reproduce_the_commanded_wrench_except_the_passive_force(passive):
    rng = np.random.default_rng(RNG_SEED)
    axis = "xy".index(passive)
    for _ in range(20):
        fi = FOOT_1 + rng.uniform(-0.05, 0.05, 3)
        fj = FOOT_3 + rng.uniform(-0.05, 0.05, 3)
        wrench = np.array([0.0, 0.0, WEIGHT_N, 0.0, 0.0, 0.0]) + rng.normal(0, 20, 6)
        grf = dc.ground_reaction_forces(fi, fj, wrench, passive)
        realised = dc.wrench_of_forces(fi, fj, grf)
        keep = [k for k in range(6) if k != axis]
        np.testing.assert_allclose(realised[keep], wrench[keep], atol=1e-9)
        assert grf[axis] == pytest.approx(grf[3 + axis])  # eq. 11: F_i = F_i+2 along it
        assert realised[axis] == pytest.approx(2 * grf[axis])  # eq. 13


def test_eq17_zero_x_forces_when_the_cmpg_coincides_with_mp():
    wrench = np.array([123.0, 0.0, WEIGHT_N, 0.0, 0.0, 0.0])  # eq. 15 (x ignored: passive)
    grf = dc.ground_reaction_forces(FOOT_1, FOOT_3, wrench, "x")
    assert grf[0] == pytest.approx(0.0, abs=1e-9)
    assert grf[3] == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(grf[[2, 5]], WEIGHT_N / 2)


@pytest.mark.parametrize("shift, sign", [(-0.03, 1.0), (0.03, -1.0)])
def test_eq20_and_23_cmpg_ahead_of_mp_pushes_forward_and_behind_pushes_back(shift, sign):
    # Feet shifted back (CMPG ahead, eq. 19) or forward (MP ahead, eq. 22) in {B}.
    d = np.array([shift, 0.0, 0.0])
    grf = dc.ground_reaction_forces(FOOT_1 + d, FOOT_3 + d, [0, 0, WEIGHT_N, 0, 0, 0], "x")
    assert sign * (grf[0] + grf[3]) > 0.0
    # The passive force points from the support line toward the CoM (an inverted pendulum).
    assert grf[0] + grf[3] == pytest.approx(-WEIGHT_N * shift / H, rel=1e-9)


def test_com_vmc_is_table_two_springs_and_dampers_plus_the_weight():
    w = dc.com_vmc_wrench(
        np.array([1.0, 0.01, 0.59]), np.array([0.4, 0.0, 0.1]),
        np.array([0.01, -0.02, 0.03]), np.array([0.1, 0.2, -0.1]),
        np.array([0.0, 0.0, 0.6]), np.array([0.5, 0.0, 0.0]), np.zeros(3), np.zeros(3),
        GAINS, 45.0,
    )  # fmt: skip
    expected = [
        0.0 * -1.0 + 500 * 0.1,
        100 * -0.01 + 50 * 0.0,
        550 * 0.01 + 450 * -0.1 + 45.0 * 9.81,
        500 * -0.01 + 100 * -0.1,
        300 * 0.02 + 50 * -0.2,
        300 * -0.03 + 80 * 0.1,
    ]
    np.testing.assert_allclose(w, expected)


def test_stance_and_swing_torques_are_jacobian_transposes_with_opposite_signs():
    jac = kinematics.foot_jacobian(np.array([0.1, 0.6, -1.3]), 0, GEOM)
    f = np.array([10.0, -5.0, 200.0])
    np.testing.assert_allclose(dc.stance_torques(jac, f), -jac.T @ f)
    np.testing.assert_allclose(dc.swing_torques(jac, f), jac.T @ f)


def test_an_unknown_passive_axis_is_refused():
    with pytest.raises(ValueError, match="passive"):
        dc.amended_matrix(np.eye(6), "z")


# --------------------------------------------------------------------------------------
# Landing point, swing trajectories, region N (eq. 24-32)


def test_landing_offset_is_eq24_and_s_falls_with_speed():
    assert gait.landing_offset(0.5, 0.5, 0.75) == pytest.approx(0.75 * 0.5 * 0.5 / 2)
    factors = [gait.distance_factor(v, 0.5) for v in (0.1, 0.3, 0.5, 0.8)]
    assert factors == [0.55, 0.75, 0.85, 0.85]


def _pieces_continuous(fn, t_fly: float, knots: list[float], expect: dict[float, tuple]):
    eps = 1e-9
    for k in knots:
        before, after = fn(k - eps), fn(k + eps)
        np.testing.assert_allclose(before, after, atol=1e-6)  # position and velocity
    for k, (pos, vel) in expect.items():
        p, v = fn(k)
        assert p == pytest.approx(pos, abs=1e-9)
        assert v == pytest.approx(vel, abs=1e-9)
    # Velocity is the derivative of position everywhere.
    for t in np.linspace(0.01, t_fly - 0.01, 37):
        h = 1e-6
        numeric = (fn(t + h)[0] - fn(t - h)[0]) / (2 * h)
        assert fn(t)[1] == pytest.approx(numeric, abs=1e-5)


def test_swing_x_is_continuous_and_meets_its_end_points_and_velocities():
    t_fly, x0, v0, x1 = 0.5, -0.45, -0.5, 0.39

    def fn(t):
        return gait.swing_x(t, t_fly, x0, v0, x1)

    _pieces_continuous(
        fn, t_fly, [t_fly / 4, 3 * t_fly / 4],
        {0.0: (x0, v0), t_fly / 4: (x0, -v0), 3 * t_fly / 4: (x1, 0.0), t_fly: (x1, 0.0)},
    )  # fmt: skip


def test_swing_x_middle_piece_has_the_printed_eq25_coefficients():
    # Printed middle cubic (x from the lift-off point, t from the swing start):
    # a3 = (-4 T V - 16 X) / T^3, a2 = (7 T V + 24 X) / T^2, a1 = (-15 T V - 36 X) / (4 T),
    # a0 = (9 T V + 16 X) / 16, with V the foot's velocity at the switch.
    t_fly, v, x = 0.5, -0.4, 0.3
    a3 = (-4 * t_fly * v - 16 * x) / t_fly**3
    a2 = (7 * t_fly * v + 24 * x) / t_fly**2
    a1 = (-15 * t_fly * v - 36 * x) / (4 * t_fly)
    a0 = (9 * t_fly * v + 16 * x) / 16
    for t in np.linspace(t_fly / 4, 3 * t_fly / 4 - 1e-6, 9):
        printed = a3 * t**3 + a2 * t**2 + a1 * t + a0
        assert gait.swing_x(t, t_fly, 0.0, v, x)[0] == pytest.approx(printed, abs=1e-12)


def test_swing_z_is_continuous_reaches_the_lift_height_and_lands_at_q_t():
    t_fly, z0, zt, z1, q = 0.5, -0.56, -0.50, -0.565, 0.94

    def fn(t):
        return gait.swing_z(t, t_fly, z0, zt, z1, q)

    _pieces_continuous(
        fn, t_fly, [t_fly / 2, q * t_fly],
        {0.0: (z0, 0.0), t_fly / 2: (zt, 0.0), q * t_fly: (z1, 0.0), t_fly: (z1, 0.0)},
    )  # fmt: skip


@pytest.mark.parametrize("diagonal", [(0, 2), (1, 3)])
def test_region_n_holds_points_on_the_diagonal_near_mp_and_nothing_else(diagonal):
    fi, fj = HOME_CONTACTS[diagonal[0]], HOME_CONTACTS[diagonal[1]]
    dy, dy2 = 0.02, 0.05

    def inside(x, y):
        return gait.in_region(np.array([x, y, -H]), fi, fj, dy, dy2)

    slope = (fj[1] - fi[1]) / (fj[0] - fi[0])
    assert inside(0.0, 0.0)  # CMPG on MP
    assert inside(0.0, 0.009) and inside(0.0, -0.009)  # the band is dy wide at MP
    assert not inside(0.0, 0.011) and not inside(0.0, -0.011)
    assert inside(0.03, slope * 0.03)  # further along the diagonal, still in N1 and N2
    assert not inside(0.05, 0.0)  # 5 cm ahead of MP: off the diagonal band
    assert not inside(0.2, slope * 0.2)  # on the diagonal, but |y| > dy'
    assert not inside(0.5, slope * 0.5)  # beyond the feet


# --------------------------------------------------------------------------------------
# Evaluation index (eq. 33) and configuration


def test_evaluation_index_reproduces_the_papers_numbers():
    assert metrics.evaluation_index(0.5, 0.005, 0.5) == pytest.approx(0.9929, abs=5e-5)
    assert metrics.evaluation_index(0.43, 0.0012, 0.5) == pytest.approx(0.9010, abs=5e-5)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"speed_m_s": -0.1}, "speed_m_s"),
        ({"speed_m_s": 3.0}, "speed_m_s"),
        ({"robot": "spot"}, "robot"),
        ({"controller": "pace"}, "controller"),
        ({"duration_s": 0.0}, "duration_s"),
        ({"seed": -1}, "seed"),
        ({"disturbance": "kick"}, "disturbance"),
        ({"disturbance": "push", "push_impulse_n_s": -1.0}, "push_impulse_n_s"),
        ({"disturbance": "push", "push_impulse_n_s": 5.0, "push_force_n": 50.0}, "push"),
        ({"disturbance": "ball", "drop_height_m": 2.0}, "drop_height_m"),
        ({"disturbance": "ball", "ball_mass_kg": 0.0}, "ball_mass_kg"),
        ({"disturbance": "push", "onset_s": 30.0}, "onset_s"),
        ({"onset_s": -1.0}, "onset_s"),
        ({"azimuth_deg": float("nan")}, "azimuth_deg"),
        ({"release_jitter": True}, "release_jitter"),
        ({"joint_noise_rad": 1.0}, "joint_noise_rad"),
    ],
)
def test_bad_parameters_are_refused_with_their_name_and_range(kwargs, name):
    with pytest.raises(ConfigError, match=name):
        TrotConfig(**kwargs)


def test_unknown_scenario_keys_are_refused_by_name():
    with pytest.raises(ConfigError, match="gait"):
        TrotConfig.from_dict({"gait": "pace"})
    with pytest.raises(ConfigError, match="ric"):  # a controller is one axis: no ric field
        TrotConfig.from_dict({"ric": False})


def test_a_push_without_a_size_is_the_default_impulse_and_text_is_coerced():
    assert TrotConfig(disturbance="push").push_impulse_n_s == 15.0
    assert TrotConfig(disturbance="push", push_force_n=40.0).push_impulse_n_s is None
    assert TrotConfig().push_impulse_n_s is None  # no push: no impulse
    c = TrotConfig.from_dict({"speed_m_s": "0.3", "seed": "2", "disturbance": "ball"},
                             coerce=True)  # fmt: skip
    assert (c.speed_m_s, c.seed, c.disturbance) == (0.3, 2, "ball")


def test_the_default_ball_is_the_humanoids_scaled_to_this_robots_mass():
    assert TrotConfig().ball_mass_kg == facts.BALL_MASS_KG == pytest.approx(6.0 * 45.0 / 31.2)


def test_controller_refuses_a_negative_speed_and_a_step_before_reset(model):
    with pytest.raises(ValueError, match="speed_m_s"):
        DecouplingTrotController(speed_m_s=-0.5)
    state = StateReader(model).read(_key_data(model, facts.START_KEY))
    with pytest.raises(ValueError, match="reset"):
        DecouplingTrotController().step(state)
    with pytest.raises(ValueError, match="home_joint_angles_rad"):
        DecouplingTrotController().reset(state, np.zeros(12))


def test_the_state_is_read_only_and_the_controller_names_itself(model):
    data = _key_data(model, facts.START_KEY)
    reader = StateReader(model)
    state = reader.read(data)
    for name in ("trunk_position_m", "trunk_rotation", "joint_angles_rad", "imu_quat_wxyz"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(state, name)[0] = 1.0
    assert state.joint_angles_rad.shape == (4, 3)
    np.testing.assert_array_equal(state.trunk_position_m, data.xpos[reader.trunk])
    ctrl = DecouplingTrotController(ric=False)
    assert ctrl.name == "decoupling" and DecouplingTrotController().name == "decoupling-ric"
    assert ctrl.telemetry() == {}
    ctrl.reset(state, reader.home_joint_angles(model))
    torques = ctrl.step(state)
    assert torques.shape == (12,) and np.all(np.isfinite(torques))
    scalars = ctrl.telemetry()
    assert scalars["time_s"] == state.time_s and scalars["intervening"] == 0.0
    assert all(isinstance(v, float) for v in scalars.values())


def test_config_hash_is_stable_and_is_the_jobs_scenario_hash_algorithm():
    config = TrotConfig(speed_m_s=0.5, controller="decoupling", seed=3)
    text = json.dumps(config.to_dict(), sort_keys=True, separators=(",", ":"))
    assert config.hash() == hashlib.sha256(text.encode()).hexdigest()[:16]
    assert config.hash() == TrotConfig(speed_m_s=0.5, controller="decoupling", seed=3).hash()
    assert config.hash() != TrotConfig(speed_m_s=0.5, controller="decoupling-ric", seed=3).hash()
    assert TrotConfig.from_dict(config.to_dict()) == config


# --------------------------------------------------------------------------------------
# Disturbances: directions, the push force, the ball's place and scene


@pytest.mark.parametrize(
    "azimuth, force",
    [(-90.0, [0.0, 150.0, 0.0]), (0.0, [-150.0, 0.0, 0.0]), (90.0, [0.0, -150.0, 0.0]),
     (180.0, [150.0, 0.0, 0.0])],
)  # fmt: skip
def test_a_push_pushes_away_from_where_it_comes_from_exactly(azimuth, force):
    f = trot.push_force(TrotConfig(disturbance="push", azimuth_deg=azimuth))  # 15 N s / 0.1 s
    np.testing.assert_array_equal(f, force)
    assert not np.signbit(f[f == 0.0]).any()  # no negative zeros
    by_force = TrotConfig(disturbance="push", azimuth_deg=azimuth, push_force_n=150.0)
    np.testing.assert_array_equal(trot.push_force(by_force), force)


def test_the_ball_touches_the_trunk_box_side_it_comes_from():
    assert trot.trunk_surface_distance(np.array([0.0, 1.0, 0.0])) == 0.1
    assert trot.trunk_surface_distance(np.array([-1.0, 0.0, 0.0])) == 0.4
    diagonal = np.array([np.cos(np.pi / 4), np.sin(np.pi / 4), 0.0])
    assert trot.trunk_surface_distance(diagonal) == pytest.approx(0.1 * np.sqrt(2.0))


def test_the_pendulum_scene_takes_the_scenarios_ball_mass_rod_radius_and_plane():
    model = trot.load_model(TrotConfig(disturbance="ball", azimuth_deg=90.0, ball_mass_kg=5.0,
                                       rod_length_m=0.8, ball_radius_m=0.08))  # fmt: skip
    ball = model.geom("ball")
    assert model.body_mass[ball.bodyid[0]] == pytest.approx(5.0 + 0.001)  # + the rod's
    assert ball.size[0] == pytest.approx(0.08)
    np.testing.assert_allclose(ball.pos, [0.0, 0.0, -0.8])
    np.testing.assert_allclose(model.jnt_axis[model.joint("pendulum_hinge").id], [1, 0, 0])
    default = trot.load_model(TrotConfig(disturbance="ball"))
    assert default.geom("ball").size[0] == facts.SCENE_BALL_RADIUS_M
    assert default.body_mass[default.geom("ball").bodyid[0]] == pytest.approx(
        facts.BALL_MASS_KG + 0.001
    )


def test_a_fall_runs_on_for_after_fall_s_and_a_divergence_stops_at_once():
    fell = trot.run_trot(TrotConfig(duration_s=1.0, disturbance="push", onset_s=0.3,
                                    push_impulse_n_s=1e6))  # fmt: skip
    assert fell.outcome == "fell" and "trunk tilted" in fell.reason
    rows = len(fell.trace["time_s"])
    assert rows == round(fell.outcome_time_s / 0.001) + round(AFTER_FALL_S / 0.001)
    diverged = trot.run_trot(TrotConfig(duration_s=1.0, disturbance="push", onset_s=0.3,
                                        push_impulse_n_s=1e9))  # fmt: skip
    assert diverged.outcome == "diverged" and "mjWARN_BADQACC" in diverged.reason
    assert len(diverged.trace["time_s"]) == 302  # the step that diverged is the last row


def test_torque_limits_clip_at_230_and_stop_pushing_a_joint_past_21_rad_s():
    tau = limit_torques(np.array([300.0, -300.0, 50.0, 50.0]), np.array([0, 0, 25.0, -25.0]),
                        230.0, 21.0)  # fmt: skip
    np.testing.assert_allclose(tau, [230.0, -230.0, 0.0, 50.0])


# --------------------------------------------------------------------------------------
# The trot


#: The headline runs' length [s]: a short version of the paper's (the steady window is
#: the second half, 5-10 s; the start-up settles within ~3 s).
HEADLINE_S = 10.0
#: Issue 19's criterion for the commanded speed, and the paper's speed without RIC.
SPEED_TOLERANCE = 0.02
PAPER_SPEED_NO_RIC_M_S = 0.43  # paper 000 sec. 4.3 and 4.4


@pytest.fixture(scope="module")
def trot_without_ric() -> trot.TrotResult:
    return trot.run_trot(TrotConfig(duration_s=HEADLINE_S, controller="decoupling",
                                    seed=RNG_SEED))  # fmt: skip


def test_without_ric_the_trot_falls_short_of_the_command_as_in_the_paper(trot_without_ric):
    """Paper sec. 4.3-4.4: without RIC "the average locomotive velocity approaches the
    expected value but fails to reach it" (0.43 m/s for 0.5 m/s)."""
    r = trot_without_ric
    assert r.outcome == "survived", r.reason
    v = r.metrics["average_speed_m_s"]
    assert v < (1.0 - SPEED_TOLERANCE) * r.config.speed_m_s  # short of the command
    assert v == pytest.approx(PAPER_SPEED_NO_RIC_M_S, abs=0.03)  # the paper's 0.43 +- 7 %
    assert r.metrics["intervention_fraction"] == 0.0
    assert np.all(np.abs(r.trace["torque_n_m"]) <= GEOM.torque_limit_n_m)


def test_the_swing_foot_touches_down_at_q_t_not_early(trot_without_ric):
    """Eq. 27 lands at Q T_fly on the ground surface (stance feet + their sink); aimed
    6 mm into the ground, the first version touched down ~45 ms early and ran too fast."""
    q_t = params.GaitParams().time_factor_q * params.GaitParams().stance_s
    assert q_t - 0.03 < trot_without_ric.metrics["touchdown_phase_s"] < params.GaitParams().stance_s


@pytest.mark.xfail(
    strict=True,
    reason="issue 19, not reproduced: under eq. 31 each RIC push comes with a lateral one "
    "(the support line's direction); the step-to-step speed oscillates and the average "
    "misses the command (docs/results_paper000.md, Differences and why)",
)
def test_with_ric_the_speed_holds_the_command_and_e_beats_e_without(trot_without_ric):
    """Paper sec. 4.2 / 4.4: with RIC the average speed is the commanded 0.5 m/s, and E
    (eq. 33) is higher than without (0.9929 against 0.9010)."""
    r = trot.run_trot(TrotConfig(duration_s=HEADLINE_S, controller="decoupling-ric",
                                 seed=RNG_SEED))  # fmt: skip
    assert r.outcome == "survived", r.reason
    assert r.metrics["average_speed_m_s"] == pytest.approx(r.config.speed_m_s,
                                                           rel=SPEED_TOLERANCE)  # fmt: skip
    assert r.metrics["evaluation_index"] > trot_without_ric.metrics["evaluation_index"]


def test_ric_pushes_along_the_support_line_when_the_torques_are_held():
    """Eq. 31 (y passive) with an active x force and no torque asked: a horizontal ground
    force on two feet with no moment about the CoM lies along the line between them, so
    the forward push comes with a lateral one of |d_y / d_x| of it (the diagonal's slope)."""
    wrench = np.array([60.0, 0.0, WEIGHT_N, 0.0, 0.0, 0.0])
    grf = dc.ground_reaction_forces(FOOT_1, FOOT_3, wrench, "y")
    total = grf[:3] + grf[3:]
    line = FOOT_1 - FOOT_3
    assert total[0] == pytest.approx(60.0)
    assert total[1] / total[0] == pytest.approx(line[1] / line[0], rel=1e-9)


def test_the_summary_has_the_jobs_row_shape(trot_without_ric):
    s = trot_without_ric.summary()
    assert {"robot", "controller", "scenario", "scenario_hash", "outcome", "reason",
            "metrics", "wall_time_s", "sim_time_s"} <= set(s)  # fmt: skip
    assert s["robot"] == "quadruped_decoupling" and s["controller"] == "decoupling"
    assert s["outcome"] == "survived" and s["sim_time_s"] == pytest.approx(HEADLINE_S, abs=2e-3)
    assert all(isinstance(v, float) for v in s["metrics"].values())
    json.dumps(s)  # plain JSON types


def test_same_seed_same_trajectory_and_another_seed_another():
    runs = [trot.run_trot(TrotConfig(duration_s=0.6, seed=s)) for s in (1, 1, 2)]
    a, b, c = (r.trace["com_m"] for r in runs)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def _contact_wrench_trot(duration_s: float, **options) -> dict[str, np.ndarray]:
    """A trot without RIC logging, per step, the ground's wrench on the robot about the
    trunk CoM from MuJoCo's contact forces, beside the controller's M1 [F_i, F_i+2]."""
    model = mujoco.MjModel.from_xml_path(str(facts.SCENE_XML))
    data = _key_data(model, facts.START_KEY)
    reader = StateReader(model)
    ctrl = DecouplingTrotController(0.5, ric=False, **options)
    ctrl.reset(reader.read(data), reader.home_joint_angles(model))
    trunk = model.body(facts.TRUNK_BODY).id
    feet = [model.geom(facts.foot_geom_name(leg)).id for leg in range(4)]
    out = {k: [] for k in ("t", "actual", "model", "touch")}
    f6 = np.zeros(6)
    for _ in range(int(duration_s / model.opt.timestep)):
        mujoco.mj_step1(model, data)
        data.ctrl[reader.actuators.reshape(-1)] = ctrl.step(reader.read(data))
        com = data.xpos[trunk].copy()
        mujoco.mj_step2(model, data)  # contacts and their forces now belong together
        wrench, touch = np.zeros(6), np.zeros(4)
        for k in range(data.ncon):
            con = data.contact[k]
            for leg, geom in enumerate(feet):
                if geom in (con.geom1, con.geom2):
                    mujoco.mj_contactForce(model, data, k, f6)
                    force = con.frame.reshape(3, 3).T @ f6[:3] * (-1 if con.geom1 == geom else 1)
                    wrench += np.concatenate([force, np.cross(con.pos - com, force)])
                    touch[leg] += force[2]
        out["t"].append(ctrl.last.time_s)
        out["actual"].append(wrench)
        out["model"].append(ctrl.last.wrench_realised)
        out["touch"].append(touch)
    return {k: np.asarray(v) for k, v in out.items()}


@pytest.fixture(scope="module")
def mid_stance_log() -> dict[str, np.ndarray]:
    return _contact_wrench_trot(2.5, leg_gravity_compensation=True)


def test_mid_stance_contact_forces_realise_the_distributed_wrench(mid_stance_log):
    """Eq. 12 with the contact-point Jacobian and the legs' own weight: the ground gives
    what the inverse of eq. 9 asked for. (The sphere-centre Jacobian left F_x ~10 % short,
    ~5 N m of pitch moment; the uncompensated stance leg weight ~0.7 N m of yaw.)"""
    log = mid_stance_log
    phase = np.mod(log["t"], 0.5)
    mid = (log["t"] > 1.0) & (phase > 0.1) & (phase < 0.4)
    err = np.abs(log["actual"][mid] - log["model"][mid])
    assert err[:, 0].max() < 3.0  # F_x [N]
    assert err[:, 4].max() < 1.5  # T_y [N m]
    assert err[:, 5].max() < 0.3  # T_z [N m]


def test_a_lateral_push_changes_the_trunks_lateral_speed_by_its_impulse_over_the_mass():
    """Impulse-momentum: a 10 N s push over 0.1 s changes the lateral speed by J / M
    (0.22 m/s for 45 kg; the stance feet's lateral forces are small beside the 100 N)."""
    # from the right (azimuth -90 deg): pushes toward +y, the old "lateral" impulse
    config = TrotConfig(duration_s=2.5, controller="decoupling", disturbance="push",
                        azimuth_deg=-90.0, onset_s=2.0, push_impulse_n_s=10.0)  # fmt: skip
    r = trot.run_trot(config)
    t, v = r.trace["time_s"], r.trace["com_velocity_m_s"]
    before, after = np.searchsorted(t, config.onset_s), np.searchsorted(t, config.onset_s + 0.1)
    dv = v[after, 1] - v[before, 1]
    assert dv == pytest.approx(10.0 / GEOM.total_mass_kg, rel=0.1)
    assert r.metrics["peak_lateral_deviation_m"] > 0.005
