"""Paper 001: the DYROS-RED-like scene, the E-FSM logic (eq. 2-4, Table I, epsilon), the
OS-WBC algebra (appendix A-D) and short closed-loop walks (the scenario and the job:
test_biped_efsm_scenario.py)."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from optobal.controllers.biped_efsm import efsm as fsm
from optobal.controllers.biped_efsm import params as bp
from optobal.controllers.biped_efsm import walk, wbc
from optobal.controllers.biped_efsm.controller import swing_foot_blocked
from optobal.controllers.biped_efsm.efsm import EventFsm, FsmInputs, WalkState
from optobal.controllers.biped_efsm.job import JOB
from optobal.controllers.biped_efsm.params import EfsmParams, WbcParams
from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.controllers.biped_efsm.walk import run_walk
from optobal.controllers.biped_efsm.world import WalkWorld, compile_scene
from optobal.robots import biped_efsm as facts
from optobal.runs.units import GRAVITY_M_S2

Z0 = 0.95  # LIPM height of the model [m]
G = GRAVITY_M_S2
#: A scenario that needs each scene.
SCENE_TASKS = {
    "flat": {"task": "forward"},
    "obstacle": {"task": "obstacle"},
    "pendulum": {"task": "stand", "disturbance": "ball"},
}


# --- scene -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def world() -> WalkWorld:
    """The flat scene at home, no perturbation (tests change its data)."""
    return WalkWorld(WalkScenario(task="stand", initial_perturbation_rad=0.0))


@pytest.mark.parametrize("scene", sorted(facts.SCENE_XML))
def test_every_scene_compiles_and_steps_without_warnings(scene: str) -> None:
    scenario = WalkScenario(**SCENE_TASKS[scene])
    assert scenario.scene == scene
    model = compile_scene(scenario)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(facts.HOME_KEY).id)
    rng = np.random.default_rng(1)
    for _ in range(50):
        data.ctrl[:] = rng.uniform(-1.0, 1.0, model.nu)
        mujoco.mj_step(model, data)
    assert np.all(np.isfinite(data.qpos))
    assert sum(w.number for w in data.warning) == 0


# --- eq. 2-4 --------------------------------------------------------------------------
def test_capture_point_is_eq_2() -> None:
    assert fsm.capture_point(0.02, 0.3, Z0, G) == pytest.approx(0.02 + math.sqrt(Z0 / G) * 0.3)
    with pytest.raises(ValueError, match="z_m0"):
        fsm.capture_point(0.0, 0.0, 0.0, G)


@pytest.mark.parametrize(
    ("x_m", "expected"), [(0.10, 0.0), (0.031, 0.0), (0.03, 0.0), (0.01, -0.02), (-0.05, -0.08)]
)
def test_single_support_cop_is_eq_3(x_m: float, expected: float) -> None:
    assert fsm.desired_cop_single_support(x_m, bp.ZETA_M) == pytest.approx(expected)


def test_double_support_cop_steps_by_delta_then_snaps_to_the_next_foot_eq_4() -> None:
    x, x_s, delta = 0.0, 0.0025, 0.0007
    seq = []
    for _ in range(5):
        x = fsm.desired_cop_double_support(x, x_s, delta)
        seq.append(x)
    assert seq[:3] == pytest.approx([0.0007, 0.0014, 0.0021])
    assert seq[3] == x_s and seq[4] == x_s
    assert fsm.desired_cop_double_support(0.01, 0.0, delta) == pytest.approx(0.0093)
    with pytest.raises(ValueError, match="delta_m"):
        fsm.desired_cop_double_support(0.0, 0.1, 0.0)


def test_cop_rate_keeps_the_papers_1_4_m_per_s_at_1_khz() -> None:
    assert EfsmParams().delta_per_period(0.001) == pytest.approx(0.0014)
    assert EfsmParams().delta_per_period(bp.PAPER_CONTROL_PERIOD_S) == pytest.approx(0.0007)


# --- epsilon ---------------------------------------------------------------------------
def test_epsilon_is_in_0_1_continuous_and_monotone_in_d() -> None:
    d = np.linspace(-0.05, 0.05, 20001)
    eps = np.array([fsm.transition_parameter(x, bp.D_THR_M) for x in d])
    assert eps.min() == 0.0 and eps.max() == 1.0
    assert np.all(np.diff(eps) >= 0.0)
    assert np.max(np.abs(np.diff(eps))) <= (d[1] - d[0]) / bp.D_THR_M + 1e-12
    assert fsm.transition_parameter(0.005, bp.D_THR_M) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="d_thr_m"):
        fsm.transition_parameter(0.0, -1.0)


def test_transition_distance_is_zero_exactly_at_each_termination() -> None:
    x_s, r = 0.2, bp.R_M
    assert fsm.transition_distance(WalkState.DS, x_s, x_s, 0.0, r) == 0.0
    assert fsm.transition_distance(WalkState.SSA, x_s, 0.0, x_s - r, r) == pytest.approx(0.0)
    assert fsm.ssa_terminated(x_s - r, x_s, r)
    assert fsm.transition_distance(WalkState.SSD, x_s, 0.0, 0.0, r) == math.inf


# --- Table I on synthetic states --------------------------------------------------------
def _both(x_m: float, xd_m: float, x_s: float = 0.2) -> dict[str, FsmInputs]:
    """The same CoM seen from each support foot: x_m from `right`, x_s - x_m from `left`."""
    return {
        "right": FsmInputs(x_m, xd_m, x_s, Z0),
        "left": FsmInputs(x_s - x_m, -xd_m, x_s, Z0),
    }


def test_first_footstep_starts_in_ds_and_moves_the_cop_onto_the_support_foot() -> None:
    m = EventFsm(EfsmParams(), 0.001, first_swing="right", n_steps=3)
    out = m.step(_both(0.1, 0.0))
    assert out.state is WalkState.DS and out.support == "right"
    assert out.x_p_des == pytest.approx(0.1 + 0.0014)
    for _ in range(200):
        out = m.step(_both(0.1, 0.0))
        if out.state is not WalkState.DS:
            break
    # DS ended when x_p^des reached x_s; the left foot now supports: SSD starts
    assert out.state is WalkState.SSD and out.support == "left" and out.footstep_event


def test_ssd_is_omitted_when_the_com_is_already_at_rest() -> None:
    m = EventFsm(EfsmParams(), 0.001, first_swing="right", n_steps=3)
    m.state, m.support, m.x_p_des = WalkState.DS, "right", 0.2
    m._x_p_target = 0.2  # the previous DS period snapped x_p^des onto x_s (eq. 4)
    out = m.step(_both(0.1, 0.0))  # DS terminates: x_p_des == x_s
    assert out.state is WalkState.SSD
    out = m.step(_both(0.1, 0.0))  # CoM at rest: SSD's criterion holds at once
    assert out.state is WalkState.SSA and out.transitioned


def test_ssd_lasts_while_the_com_moves_toward_the_support_foot() -> None:
    m = EventFsm(EfsmParams(), 0.001, first_swing="right", n_steps=3)
    m.state, m.support = WalkState.SSD, "left"
    # seen from the left (support) foot the CoM moves toward it: x_m' < 0
    out = m.step({"left": FsmInputs(0.08, -0.2, 0.2, Z0), "right": FsmInputs(0.12, 0.2, 0.2, Z0)})
    assert out.state is WalkState.SSD and out.swing_raise and out.x_p_des == 0.0
    out = m.step({"left": FsmInputs(0.02, -0.001, 0.2, Z0), "right": FsmInputs(0.18, 0.0, 0.2, Z0)})
    assert out.state is WalkState.SSA and not out.swing_raise
    assert out.x_p_des == pytest.approx(0.02 - bp.ZETA_M)  # eq. 3 with x_m <= zeta


def test_ssa_ends_when_the_capture_point_reaches_the_swing_foot_less_r() -> None:
    m = EventFsm(EfsmParams(), 0.001, first_swing="right", n_steps=3)
    m.state, m.support = WalkState.SSA, "left"
    x_s = 0.2
    xd_needed = (x_s - bp.R_M - 0.05) / math.sqrt(Z0 / G)  # CP exactly at x_s - r
    out = m.step({"left": FsmInputs(0.05, 0.9 * xd_needed, x_s, Z0), "right": _both(0, 0)["right"]})
    assert out.state is WalkState.SSA and 0.0 < out.epsilon <= 1.0
    out = m.step(
        {"left": FsmInputs(0.05, xd_needed + 1e-6, x_s, Z0), "right": _both(0, 0)["right"]}
    )
    assert out.state is WalkState.DS and out.steps_landed == 1 and out.support == "left"
    assert out.epsilon == 1.0  # DS just began: x_p^des far from x_s


def test_after_the_last_step_a_ds_then_stop_until_the_com_rests_then_stand() -> None:
    """The end of the walk (ours): the last landing's DS is an ordinary DS (eq. 4), then
    STOP on the landed foot with SSD's law and criterion, then STAND."""
    m = EventFsm(EfsmParams(), 0.001, first_swing="right", n_steps=1)
    m.state, m.support = WalkState.SSA, "left"
    out = m.step({"left": FsmInputs(0.05, 1.0, 0.2, Z0), "right": _both(0, 0)["right"]})
    assert out.state is WalkState.DS and out.steps_landed == 1
    for _ in range(300):
        out = m.step(_both(0.1, 0.3, x_s=0.2))
        if out.state is not WalkState.DS:
            break
    assert out.state is WalkState.STOP and out.support == "right" and out.footstep_event
    assert not out.swing_raise and out.epsilon == 1.0
    # the CoM still moves toward the landed (right) foot: STOP goes on, eq. 3's CoP
    out = m.step({"right": FsmInputs(0.1, -0.2, 0.2, Z0), "left": FsmInputs(0.1, 0.2, 0.2, Z0)})
    assert out.state is WalkState.STOP and out.x_p_des == 0.0
    out = m.step({"right": FsmInputs(0.05, 0.0, 0.2, Z0), "left": FsmInputs(0.15, 0.0, 0.2, Z0)})
    assert out.state is WalkState.STAND and out.transitioned
    assert EventFsm(EfsmParams(), 0.001, "left", n_steps=0).state is WalkState.STAND


def test_double_support_ends_only_after_eq_4_snapped_the_cop_so_epsilon_was_zero() -> None:
    """Table I's x_p^des ~ x_s: the last DS period has x_p^des = x_s (d = 0, epsilon = 0);
    the contact switches in the next period, never while epsilon > 0."""
    m = EventFsm(EfsmParams(), 0.001, first_swing="right", n_steps=3)
    outs = [m.step(_both(0.1, 0.0)) for _ in range(200)]
    i = next(k for k, o in enumerate(outs) if o.state is WalkState.SSD)
    assert outs[i - 1].state is WalkState.DS
    assert outs[i - 1].x_p_des == 0.2 and outs[i - 1].epsilon == 0.0
    assert outs[i - 2].epsilon > 0.0  # the ramp before it (d < d_thr)


def test_without_epsilon_it_is_always_one() -> None:
    m = EventFsm(EfsmParams(use_epsilon=False), 0.001, first_swing="right", n_steps=3)
    m.state, m.support, m.x_p_des = WalkState.DS, "right", 0.1995
    assert m.step(_both(0.1, 0.0)).epsilon == 1.0


@pytest.mark.parametrize(
    ("field", "value"),
    [("zeta_m", 0.0), ("r_m", -0.1), ("delta_xp_m", math.nan), ("d_thr_m", 0.0)],
)
def test_bad_efsm_parameters_raise_naming_the_field(field: str, value: float) -> None:
    with pytest.raises(ValueError, match=field):
        EfsmParams(**{field: value})


# --- OS-WBC algebra (appendix A-D) -----------------------------------------------------
@pytest.fixture(scope="module")
def dyn() -> wbc.RobotDynamics:
    return wbc.RobotDynamics()


def _kin(
    dyn: wbc.RobotDynamics, world: WalkWorld, seed: int = 3, vel: float = 0.3
) -> wbc.Kinematics:
    """The home pose with random joint and base velocities (non-zero Coriolis terms)."""
    model, data = world.model, world.data
    mujoco.mj_resetDataKeyframe(model, data, model.key(facts.HOME_KEY).id)
    rng = np.random.default_rng(seed)
    data.qpos[7:] += rng.normal(scale=0.05, size=12)
    data.qvel[:] = rng.normal(scale=vel, size=model.nv)
    return dyn.evaluate(*dyn.configuration(world.state()))


def _constrained_qdd(kin: wbc.Kinematics, jc: np.ndarray, jc_bias: np.ndarray, s, gamma):
    """Independent forward dynamics with rigid contacts (KKT system): (q'', lambda)."""
    n, c = kin.a.shape[0], jc.shape[0]
    kkt = np.block([[kin.a, -jc.T], [jc, np.zeros((c, c))]])
    rhs = np.concatenate([s.T @ gamma - kin.nle, -jc_bias])
    sol = np.linalg.solve(kkt, rhs)
    return sol[:n], sol[n:]


def _contacts(kin: wbc.Kinematics, sides: tuple[str, ...]):
    jc = np.vstack([kin.j_sole[x] for x in sides])
    return jc, np.concatenate([kin.sole_bias[x] for x in sides])


def test_pinocchio_and_mujoco_agree_on_the_inertia_with_armature(world, dyn) -> None:
    model, data = world.model, world.data
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    kin = dyn.evaluate(*dyn.configuration(world.state()))
    assert np.allclose(full[6:, 6:], kin.a[6:, 6:], atol=1e-9)
    assert np.allclose(kin.com, data.subtree_com[model.body(facts.UPPER_BODY).id], atol=1e-9)


def test_the_state_is_a_read_only_copy(world) -> None:
    state = world.state()
    with pytest.raises(dataclasses.FrozenInstanceError):
        state.time_s = 1.0
    with pytest.raises(ValueError, match="read-only"):
        state.joint_position[0] = 1.0
    assert not np.shares_memory(state.joint_position, world.data.qpos)


@pytest.mark.parametrize("sides", [("left",), ("right", "left")])
def test_gravity_coriolis_compensation_holds_the_joints_still(world, dyn, sides) -> None:
    """Appendix B. In DS with both soles fixed, zero joint accelerations are reachable only
    when J_c' q' allows it: checked at rest there, with random velocities in SS."""
    kin = _kin(dyn, world, vel=0.3 if len(sides) == 1 else 0.0)
    jc, jcb = _contacts(kin, sides)
    cd = wbc.contact_dynamics(kin.a, kin.nle, jc, jcb, dyn.s)
    qdd, _ = _constrained_qdd(kin, jc, jcb, dyn.s, cd.gamma_gc)
    assert np.allclose(qdd, cd.qdd_0, atol=1e-8)
    assert np.max(np.abs(dyn.s @ qdd)) < 1e-8 * max(1.0, np.abs(kin.nle).max())


def test_single_task_reproduces_the_commanded_acceleration_fixed_base(world, dyn) -> None:
    """Fully actuated, no contact (a fixed-base arm): Gamma = Gamma_gc + T (x''* - bias)."""
    kin = _kin(dyn, world)
    s_full = np.eye(kin.a.shape[0])
    cd = wbc.contact_dynamics(kin.a, kin.nle, np.zeros((0, 18)), np.zeros(0), s_full)
    j = kin.j_sole["right"]
    maps = wbc.task_maps(j, cd, s_full)
    target = np.array([0.5, -1.0, 2.0, 0.3, -0.2, 0.1])
    f = maps.lam @ (target - (kin.sole_bias["right"] + j @ cd.qdd_0))
    gamma = cd.gamma_gc + maps.jt_tilde_t @ f
    qdd = np.linalg.solve(kin.a, gamma - kin.nle)
    assert np.allclose(j @ qdd + kin.sole_bias["right"], target, atol=1e-8)
    assert np.allclose(cd.gamma_gc, kin.nle)  # fixed base: Gamma_gc = b + g


def test_swing_foot_task_reproduces_its_acceleration_in_single_support(world, dyn) -> None:
    kin = _kin(dyn, world)
    jc, jcb = _contacts(kin, ("left",))
    cd = wbc.contact_dynamics(kin.a, kin.nle, jc, jcb, dyn.s)
    j = kin.j_sole["right"]
    maps = wbc.task_maps(j, cd, dyn.s)
    target = np.array([1.0, 0.2, -0.5, 0.0, 0.4, -0.3])
    f = maps.lam @ (target - (kin.sole_bias["right"] + j @ cd.qdd_0))
    qdd, _ = _constrained_qdd(kin, jc, jcb, dyn.s, cd.gamma_gc + maps.jt_tilde_t @ f)
    assert np.allclose(j @ qdd + kin.sole_bias["right"], target, atol=1e-7)


@pytest.mark.parametrize("sides", [("left",), ("right", "left")])
def test_lower_priority_torque_leaves_higher_priority_accelerations_unchanged(
    world, dyn, sides
) -> None:
    kin = _kin(dyn, world)
    jc, jcb = _contacts(kin, sides)
    cd = wbc.contact_dynamics(kin.a, kin.nle, jc, jcb, dyn.s)
    j1 = kin.j_com[:1]
    j2 = np.vstack(
        [kin.j_com[1:], kin.j_ub[2:]] + ([kin.j_sole["right"]] if len(sides) == 1 else [])
    )
    m1 = wbc.task_maps(j1, cd, dyn.s)
    m12 = wbc.task_maps(np.vstack([j1, j2]), cd, dyn.s)
    rng = np.random.default_rng(7)
    base = cd.gamma_gc + m1.jt_tilde_t @ rng.normal(size=1) * 50.0
    qdd0, _ = _constrained_qdd(kin, jc, jcb, dyn.s, base)
    gamma0 = rng.normal(size=12) * 30.0
    qdd_a, _ = _constrained_qdd(kin, jc, jcb, dyn.s, base + m1.n_tilde_t @ gamma0)
    qdd_b, _ = _constrained_qdd(kin, jc, jcb, dyn.s, base + m12.n_tilde_t @ gamma0)
    assert np.allclose(j1 @ qdd_a, j1 @ qdd0, atol=1e-8)  # task 2's torque: task 1 unchanged
    assert np.allclose(j1 @ qdd_b, j1 @ qdd0, atol=1e-8)  # task 3's torque: tasks 1, 2 too
    assert np.allclose(j2 @ qdd_b, j2 @ qdd0, atol=1e-7)
    assert not np.allclose(j2 @ qdd_a, j2 @ qdd0, atol=1e-3)  # it is a real torque


def test_redistribution_torque_moves_only_the_internal_wrench(world, dyn) -> None:
    kin = _kin(dyn, world)
    jc, jcb = _contacts(kin, ("right", "left"))
    cd = wbc.contact_dynamics(kin.a, kin.nle, jc, jcb, dyn.s)
    assert cd.v2.shape == (12, 6)  # appendix C: six redundant contact DoFs in DS
    select = np.hstack([np.eye(6), np.zeros((6, 6))])
    f_cor = np.array([5.0, -3.0, 40.0, 2.0, -1.0, 0.5])
    gamma_c = wbc.redistribution_torque(cd.v2, cd.g_map, select, f_cor)
    qdd0, lam0 = _constrained_qdd(kin, jc, jcb, dyn.s, cd.gamma_gc)
    qdd1, lam1 = _constrained_qdd(kin, jc, jcb, dyn.s, cd.gamma_gc + gamma_c)
    assert np.allclose(qdd1, qdd0, atol=1e-8)
    assert np.allclose(lam1[:6] - lam0[:6], f_cor, atol=1e-6)
    k_world = wbc.grasp_map([kin.sole_pos["right"], kin.sole_pos["left"]], np.zeros(3), np.eye(3))
    assert np.allclose(k_world @ lam1, k_world @ lam0, atol=1e-6)  # resultant unchanged
    assert np.allclose(lam0, cd.lambda_0 - cd.g_map @ cd.gamma_gc, atol=1e-6)  # eq. 8


def test_com_x_force_places_the_expected_cop_at_the_desired_one(world, dyn) -> None:
    """Appendix D-1 with Gamma_2 = Gamma_3 = 0: the CoP of eq. 18 lands on x_p^des up to
    the ^zF_c|1 ~ 0 approximation (sub-millimetre)."""
    kin = _kin(dyn, world)
    jc, jcb = _contacts(kin, ("left",))
    cd = wbc.contact_dynamics(kin.a, kin.nle, jc, jcb, dyn.s)
    origin = kin.sole_pos["left"]
    k = wbc.grasp_map([origin], origin, np.eye(3))
    kg = -k @ cd.g_map
    m1 = wbc.task_maps(kin.j_com[:1], cd, dyn.s)
    w_bias = k @ cd.lambda_0 + kg @ cd.gamma_gc
    for x_des in (-0.05, 0.0, 0.04):
        f1 = wbc.com_x_force(x_des, np.zeros(6), w_bias, float(kg[4] @ m1.jt_tilde_t[:, 0]))
        gamma = cd.gamma_gc + m1.jt_tilde_t[:, 0] * f1
        _, lam = _constrained_qdd(kin, jc, jcb, dyn.s, gamma)
        x_p, _ = wbc.cop_from_wrench(k @ lam)
        assert x_p == pytest.approx(x_des, abs=1e-3)


def test_balancing_force_moves_the_expected_cop_to_the_polygon_edge(world, dyn) -> None:
    kin = _kin(dyn, world)
    jc, jcb = _contacts(kin, ("left",))
    cd = wbc.contact_dynamics(kin.a, kin.nle, jc, jcb, dyn.s)
    origin = kin.sole_pos["left"]
    k = wbc.grasp_map([origin], origin, np.eye(3))
    kg = -k @ cd.g_map
    j1 = kin.j_com[:1]
    j2 = np.vstack([kin.j_com[1:], kin.j_ub[2:], kin.j_sole["right"]])
    m12 = wbc.task_maps(np.vstack([j1, j2]), cd, dyn.s)
    m3 = wbc.task_maps(kin.j_ub[:2], cd, dyn.s)
    proj3 = m12.n_tilde_t @ m3.jt_tilde_t
    f3 = np.array([400.0, -300.0])  # a large upper-body moment pushes the CoP away
    w_sigma = k @ cd.lambda_0 + kg @ cd.gamma_gc
    target = (0.10, -0.03)
    f_bal = wbc.balancing_force(kg[3:5] @ proj3, f3, target, w_sigma)
    w = w_sigma + kg @ (proj3 @ (f3 + f_bal))
    assert wbc.cop_from_wrench(w) == pytest.approx(target, abs=2e-3)


# --- closed loop -----------------------------------------------------------------------
NO_EPSILON = "efsm-oswbc-no-epsilon"


@pytest.fixture(scope="module")
def five_steps():
    return run_walk(WalkScenario(task="forward", steps=5, seed=1))


def test_five_forward_steps_without_a_fall(five_steps) -> None:
    r = five_steps
    assert str(r.outcome) == "survived", r.reason
    assert r.metrics["steps_landed"] == 5
    assert r.metrics["walk_distance_m"] > 0.25  # 5 x 0.1 m planned, relative footsteps
    assert r.metrics["ssd_omitted"] >= 1  # the first SSD (Fig. 8)
    s = r.series
    assert np.all(np.isfinite(s["torque"]))
    assert set(np.unique(s["state"])) == {"SSD", "SSA", "DS", "STOP", "STAND"}
    # the end of the walk holds: SETTLE_AFTER_STAND_S (3 s) in STAND, the feet flat and
    # where they landed (the first version fell ~1 s into STAND, its rear foot sliding)
    standing = s["state"] == "STAND"
    assert s["t"][standing][-1] - s["t"][standing][0] >= walk.SETTLE_AFTER_STAND_S - 0.01
    for side in ("r", "l"):
        sole = s[f"sole_{side}"][standing]
        assert np.ptp(sole, axis=0).max() < 0.005
        assert s[f"tilt_{side}"][standing].max() < 0.02
    assert np.all((s["epsilon"] >= 0.0) & (s["epsilon"] <= 1.0))
    # the walk ended by itself, SETTLE_AFTER_STAND_S after STAND began, at its last period
    assert r.sim_time_s < r.scenario.duration_s
    assert r.sim_time_s == pytest.approx(s["t"][-1] + 0.001)


def test_a_swing_foot_counts_as_blocked_only_when_stopped_short_of_its_target() -> None:
    p = WbcParams()
    e = np.array([0.1, 0.0])  # 10 cm short
    assert swing_foot_blocked(e, np.zeros(2), p.blocked_after_s + 0.01, p)
    assert not swing_foot_blocked(e, np.zeros(2), p.blocked_after_s - 0.01, p)  # at rest
    assert not swing_foot_blocked(e, np.array([0.3, 0.0]), 0.2, p)  # moving toward it
    assert not swing_foot_blocked(np.array([0.01, 0.0]), np.zeros(2), 0.2, p)  # arrived
    assert swing_foot_blocked(e, np.array([0.0, 0.3]), 0.2, p)  # only sideways


def test_a_blocked_swing_foot_held_by_the_variant_lands_flat_in_front_of_the_obstacle() -> None:
    """Experiment #2: the right foot meets the face at its second swing. The variant
    efsm-oswbc-hold-swing (ours) then holds its reference where it is: it lands flat (a
    landing tilt of a few hundredths of a radian, as a free step's)."""
    r = run_walk(WalkScenario(task="obstacle", controller="efsm-oswbc-hold-swing", steps=3,
                              seed=1, duration_s=2.2))  # fmt: skip
    assert str(r.outcome) == "survived", r.reason
    assert r.metrics["blocked_swings"] == 1
    right = [ld for ld in r.landings if ld["foot"] == "right"]
    assert len(right) == 2 and right[1]["position"][0] < 0.28 - facts.FOOT_LENGTH_M / 2 + 0.005
    assert r.metrics["landing_tilt_max_rad"] < 0.05
    assert r.metrics["obstacle_force_swing_max_n"] > 20.0  # it did touch the face


def test_the_papers_controller_keeps_the_blocked_swing_reference_ahead() -> None:
    """Fig. 10: "the right foot still has a reference position to move forward"."""
    r = run_walk(WalkScenario(task="obstacle", steps=3, seed=1, duration_s=2.2))
    s = r.series
    right_swing = np.isin(s["state"], ["SSD", "SSA"]) & (s["support"] == "left")
    touching = right_swing & (s["obstacle_force_n"] > 1.0)
    assert touching.any() and r.metrics["blocked_swings"] == 0
    ahead = s["swing_target"][touching, 0] - s["sole_r"][touching, 0]
    assert np.all(ahead > 0.05)  # the reference stays in front of the blocked foot


def test_expected_cop_follows_the_measured_one_mostly_within_2_cm(five_steps) -> None:
    """Fig. 15: expected CoP (eq. 18, 22, reference torques) vs the ankle F/T sensors."""
    assert five_steps.metrics["cop_error_within_0_02_fraction"] > 0.8


def test_same_seed_same_run_different_seed_different_run() -> None:
    cfg = WalkScenario(task="forward", steps=1, seed=1, duration_s=0.6)
    a, b = run_walk(cfg), run_walk(cfg)
    c = run_walk(dataclasses.replace(cfg, seed=2))
    assert np.array_equal(a.series["torque"], b.series["torque"])
    assert np.array_equal(a.series["com"], b.series["com"])
    assert not np.array_equal(a.series["com"], c.series["com"])
    assert a.summary()["scenario_hash"] == b.summary()["scenario_hash"]
    assert a.summary()["scenario_hash"] != c.summary()["scenario_hash"]


def test_summary_has_the_shared_row_shape(five_steps) -> None:
    row = five_steps.summary()
    assert set(row) == {
        "robot", "controller", "scenario", "scenario_hash", "outcome", "reason", "metrics",
        "wall_time_s", "sim_time_s",
    }  # fmt: skip
    assert row["robot"] == "biped_efsm" and row["outcome"] == str(five_steps.outcome)
    assert row["controller"] == "efsm-oswbc" == row["scenario"]["controller"]
    assert len(row["scenario_hash"]) == 16
    assert all(isinstance(v, float) for v in row["metrics"].values())
    assert WalkScenario.from_dict(row["scenario"]) == five_steps.scenario
    assert JOB.headline_metric in row["metrics"]
    walls = [k for k in row["metrics"] if "wall" in k]
    assert walls == ["wbc_wall_ms_per_step", "physics_wall_ms_per_step"]


def test_epsilon_unloads_the_foot_before_the_contact_switch_and_without_it_not() -> None:
    """Section IV-B / appendix C with the paper's f_c^cor objective: at the last DS period
    the expected force on the foot being unloaded is ~0 with epsilon and tens of N without
    (the least-tangential split still gives that foot part of the friction and yaw)."""
    paper = WbcParams(ds_distribution="paper")
    cfg = WalkScenario(task="forward", steps=2, seed=1, duration_s=0.9)
    with_eps = run_walk(cfg, wbc_params=paper).metrics["unloading_force_at_switch_max_n"]
    without = run_walk(dataclasses.replace(cfg, controller=NO_EPSILON), wbc_params=paper)
    assert with_eps < 1.0
    assert without.metrics["unloading_force_at_switch_max_n"] > 20.0


def test_the_friction_weighted_split_already_unloads_the_foot_so_epsilon_adds_nothing() -> None:
    """Why the epsilon / no-epsilon runs look the same with the default split: the
    per-normal-force objective (ours) drives the unloading foot's wrench to zero itself."""
    cfg = WalkScenario(controller=NO_EPSILON, task="forward", steps=2, seed=1, duration_s=0.9)
    m = run_walk(cfg, wbc_params=WbcParams(ds_distribution="friction")).metrics
    assert m["unloading_force_at_switch_max_n"] < 10.0
