"""SEA spring physics, the eq. 5 controller, and Pinocchio against MuJoCo."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from optobal.control.sea import JointReference, gravity_feedforward, sea_motor_torque
from optobal.model import RobotModel
from optobal.robots import coman


@pytest.fixture(scope="module")
def mj():
    model = mujoco.MjModel.from_xml_path(str(coman.ROBOT_XML))
    return model, mujoco.MjData(model)


@pytest.fixture(scope="module")
def pin_model():
    return RobotModel()


def test_sea_spring_torque_on_the_link_equals_k_times_theta_minus_q(mj):
    model, data = mj
    rng = np.random.default_rng(1)
    mujoco.mj_resetData(model, data)
    for name in coman.SEA_JOINTS:
        link, rotor = model.joint(name), model.joint(coman.motor_joint(name))
        data.qpos[link.qposadr[0]] = rng.uniform(-0.3, 0.3)
        data.qpos[rotor.qposadr[0]] = rng.uniform(-0.3, 0.3)
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    for name in coman.SEA_JOINTS:
        link, rotor = model.joint(name), model.joint(coman.motor_joint(name))
        q, theta = data.qpos[link.qposadr[0]], data.qpos[rotor.qposadr[0]]
        k = coman.spring_stiffness(name)
        assert data.qfrc_spring[link.dofadr[0]] == pytest.approx(k * (theta - q), rel=1e-9)
        assert data.qfrc_spring[rotor.dofadr[0]] == pytest.approx(-k * (theta - q), rel=1e-9)


def test_eq5_holds_q_d_in_equilibrium_with_motor_side_gravity_compensation():
    rng = np.random.default_rng(2)
    k = np.full(12, 395.0)
    k_p = rng.uniform(50, 2000, 12)
    tau_hold = rng.uniform(-20, 20, 12)
    q_d = rng.uniform(-0.5, 0.5, 12)
    ref = JointReference(q_d=q_d, k_p=k_p, k_d=np.full(12, 5.0), tau_hold=tau_hold)
    theta_eq = q_d + tau_hold / k  # springs carry tau_hold at q = q_d
    tau_m = sea_motor_torque(ref, theta_eq, np.zeros(12), k)
    # the motor torque equals the spring torque: the rotor is in equilibrium (eq. 2)
    np.testing.assert_allclose(tau_m, k * (theta_eq - q_d), rtol=1e-12)
    np.testing.assert_allclose(gravity_feedforward(tau_hold, k_p, k), tau_hold * (1 + k_p / k))


def _random_configuration(model, data, rng):
    mujoco.mj_resetDataKeyframe(model, data, model.key(coman.STANCE_KEYS["centred"]).id)
    data.qpos[:3] += rng.uniform(-0.2, 0.2, 3)
    quat = rng.normal(size=4)
    data.qpos[3:7] = quat / np.linalg.norm(quat)
    for name in coman.LINK_JOINTS:
        j = model.joint(name)
        lo, hi = model.jnt_range[j.id]
        data.qpos[j.qposadr[0]] = rng.uniform(lo, hi)
    mujoco.mj_forward(model, data)
    return np.array([data.qpos[model.joint(n).qposadr[0]] for n in coman.LINK_JOINTS])


def test_pinocchio_and_mujoco_agree_on_gravity_com_and_foot_positions(mj, pin_model):
    model, data = mj
    rng = np.random.default_rng(3)
    for _ in range(20):
        q_links = _random_configuration(model, data, rng)
        q = pin_model.configuration(data.qpos[:3], data.qpos[3:7], q_links)
        g = pin_model.gravity(q)[pin_model.link_v_index]
        g_mj = np.array([data.qfrc_bias[model.joint(n).dofadr[0]] for n in coman.LINK_JOINTS])
        assert np.linalg.norm(g - g_mj) <= 1e-6 * max(1.0, np.linalg.norm(g_mj))
        com = pin_model.com(q)
        com_mj = data.subtree_com[model.body(coman.BASE_BODY).id]
        assert np.linalg.norm(com - com_mj) <= 1e-6 * np.linalg.norm(com_mj)
        for side in coman.SIDES:
            p = pin_model.frame_placement(q, coman.SOLE_SITE[side]).translation
            p_mj = data.site(coman.SOLE_SITE[side]).xpos
            assert np.linalg.norm(p - p_mj) <= 1e-6 * max(1.0, np.linalg.norm(p_mj))


def test_gravity_derivative_matches_finite_differences(pin_model):
    rng = np.random.default_rng(4)
    q = pin_model.configuration(np.zeros(3), np.array([1.0, 0, 0, 0]), rng.uniform(-0.3, 0.3, 25))
    d = pin_model.gravity_derivative(q)
    eps = 1e-6
    import pinocchio as pin

    for col in rng.choice(np.arange(6, pin_model.nv), 5, replace=False):
        dv = np.zeros(pin_model.nv)
        dv[col] = eps
        g1 = pin_model.gravity(pin.integrate(pin_model.model, q, dv))
        g0 = pin_model.gravity(pin.integrate(pin_model.model, q, -dv))
        np.testing.assert_allclose(d[:, col], (g1 - g0) / (2 * eps), atol=1e-4)


def test_contact_consistent_gravity_balances_the_robot_on_both_soles(pin_model):
    model = mujoco.MjModel.from_xml_path(str(coman.ROBOT_XML))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(coman.STANCE_KEYS["centred"]).id)
    q_links = np.array([data.qpos[model.joint(n).qposadr[0]] for n in coman.LINK_JOINTS])
    q = pin_model.configuration(data.qpos[:3], data.qpos[3:7], q_links)
    tau = pin_model.contact_consistent_gravity(q)
    g = pin_model.gravity(q)
    jc = pin_model.contact_jacobian(q)
    # some contact wrench lambda closes g = S^T tau + J_c^T lambda exactly
    s_t_tau = np.zeros(pin_model.nv)
    s_t_tau[pin_model.link_v_index] = tau
    lam, *_ = np.linalg.lstsq(jc.T, g - s_t_tau, rcond=None)
    np.testing.assert_allclose(jc.T @ lam, g - s_t_tau, atol=1e-9)
    total_fz = lam[2] + lam[8]
    assert total_fz == pytest.approx(pin_model.total_mass * 9.81, rel=1e-6)


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("k_p", np.full(11, 100.0), r"JointReference.k_p has shape \(11,\): expected \(12,\)"),
        ("tau_hold", np.zeros((12, 1)), r"JointReference.tau_hold has shape"),
        ("k_d", np.r_[np.full(11, 5.0), -1.0], "k_p and k_d must be >= 0"),
        ("k_p", np.r_[-1.0, np.full(11, 100.0)], "k_p and k_d must be >= 0"),
    ],
)
def test_a_joint_reference_with_a_bad_shape_or_negative_gain_is_refused(field, value, message):
    from optobal.errors import ConfigError

    good = dict(q_d=np.zeros(12), k_p=np.full(12, 100.0), k_d=np.full(12, 5.0),
                tau_hold=np.zeros(12))
    with pytest.raises(ConfigError, match=message):
        JointReference(**{**good, field: value})


def test_the_sea_law_is_eq5_clipped_to_the_torque_limit_and_counts_saturated_steps():
    from optobal.control.sea import SEAController

    rng = np.random.default_rng(4)
    k = np.full(12, 395.0)
    limit = np.full(12, 40.0)
    sea = SEAController(k, limit)
    q_d = rng.uniform(-0.3, 0.3, 12)
    ref = JointReference(q_d=q_d, k_p=rng.uniform(50, 500, 12), k_d=rng.uniform(1, 10, 12),
                         tau_hold=rng.uniform(-10, 10, 12))
    saturated = 0
    for _ in range(50):
        theta, dtheta = q_d + rng.normal(0, 0.03, 12), rng.normal(0, 0.5, 12)
        raw = sea_motor_torque(ref, theta, dtheta, k)
        tau = sea.command(ref, theta, dtheta)
        np.testing.assert_array_equal(tau, np.clip(raw, -limit, limit))
        saturated += bool(np.any(np.abs(raw) > limit))
        assert sea.saturated_steps == saturated
    assert 0 < saturated < 50  # both branches were exercised
    first = sea.command(ref, theta, dtheta)
    first_copy = first.copy()
    sea.command(ref, -theta, -dtheta)  # a later command must not overwrite a returned array
    np.testing.assert_array_equal(first, first_copy)
