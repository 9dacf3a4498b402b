"""E-FSM walking with the three-priority OS-WBC (paper 001, Fig. 4).

Per control period: the state (`BipedState`: encoders; the floating base pose and velocity
taken from the simulator, standing in for the paper's IMU-based estimate) -> Pinocchio
quantities ->
O_w for each support choice -> E-FSM -> tasks (eq. 11):
  1. CoM x in O_w, a force from the desired CoP (appendix D-1);
  2. CoM y, z and upper-body yaw, plus the swing foot's 6D pose in single support, times
     epsilon (the swing wrench saturated per component);
  3. upper-body roll and pitch, modified by F_3^bal when the expected CoP leaves the
     margin-reduced support polygon (eq. 23-29).
Gamma = Gamma_t + Gamma_c + Gamma_gc (eq. 7), clipped to the actuator limits.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import NamedTuple

import numpy as np

from optobal.controllers.biped_efsm import wbc
from optobal.controllers.biped_efsm.efsm import EventFsm, FsmInputs, FsmOutput, WalkState
from optobal.controllers.biped_efsm.params import EfsmParams, WbcParams
from optobal.controllers.biped_efsm.state import BipedSetup, BipedState
from optobal.errors import invalid
from optobal.robots.biped_efsm import (
    FOOT_LENGTH_M,
    FOOT_WIDTH_M,
    NOMINAL_FOOT_SPACING_M,
    SIDES,
    other_side,
)

Array = wbc.Array
EZ = np.array([0.0, 0.0, 1.0])


class Frame(NamedTuple):
    """A ground frame: origin (3,) and rotation (3, 3), columns = its axes in the world."""

    origin: Array
    rotation: Array


def rotating_frame(support_sole: Array, other_sole: Array) -> Frame:
    """O_w (section III-A): origin at the support sole centre, x toward the ground projection
    of the other foot, z against gravity."""
    dx = other_sole[:2] - support_sole[:2]
    ex = np.array([dx[0], dx[1], 0.0]) / max(float(np.hypot(*dx)), 1e-9)
    ey = wbc.cross3(EZ, ex)
    return Frame(support_sole.copy(), np.column_stack([ex, ey, EZ]))


def support_rectangle(
    soles: list[tuple[Array, Array]], heading: Array, margin_m: float
) -> tuple[Frame, tuple[float, float], tuple[float, float]]:
    """The support polygon of eq. 23 as a rectangle (Fig. 16): the box of the loaded soles'
    corners in a frame with x along `heading`, shrunk by margin_m on every side.
    Returns (frame at the box centre, (x_lo, x_hi), (y_lo, y_hi)) in that frame."""
    ex = np.array([heading[0], heading[1], 0.0])
    ex /= np.linalg.norm(ex)
    rot = np.column_stack([ex, wbc.cross3(EZ, ex), EZ])
    corners = []
    for pos, r in soles:
        for sx in (-0.5, 0.5):
            for sy in (-0.5, 0.5):
                corners.append(pos + r @ np.array([sx * FOOT_LENGTH_M, sy * FOOT_WIDTH_M, 0.0]))
    local = np.array([rot.T @ c for c in corners])
    centre_local = 0.5 * (local.min(axis=0) + local.max(axis=0))
    half = 0.5 * (local.max(axis=0) - local.min(axis=0)) - margin_m
    origin = rot @ centre_local
    origin[2] = float(np.mean([p[2] for p, _ in soles]))
    return Frame(origin, rot), (-half[0], half[0]), (-half[1], half[1])


def swing_foot_blocked(
    error_xy: Array, vel_xy: Array, time_in_swing_s: float, p: WbcParams
) -> bool:
    """Ours (the paper keeps the reference ahead of a blocked foot, Fig. 10): the swing foot
    counts as blocked when, at least p.blocked_after_s into the single support, it is more
    than p.blocked_error_m from its horizontal target and moves toward it slower than
    p.blocked_speed_m_s."""
    dist = float(np.hypot(*error_xy))
    if time_in_swing_s < p.blocked_after_s or dist <= p.blocked_error_m:
        return False
    return float(vel_xy @ error_xy) / dist < p.blocked_speed_m_s


@dataclasses.dataclass(frozen=True)
class FootstepPlan:
    """Where each swing foot goes: step_length_m ahead of the support foot's actual
    position and NOMINAL_FOOT_SPACING_M beside it (footsteps relative to the support foot,
    so a blocked foot makes the robot step in place, Fig. 9-10)."""

    n_steps: int = 11
    step_length_m: float = 0.1
    first_swing: str = "right"

    def __post_init__(self) -> None:
        if self.n_steps < 0:
            raise invalid("n_steps", self.n_steps, "must be >= 0")
        if not (math.isfinite(self.step_length_m) and -0.3 <= self.step_length_m <= 0.3):
            raise invalid("step_length_m", self.step_length_m, "allowed range [-0.3, 0.3] m")
        if self.first_swing not in SIDES:
            raise invalid("first_swing", self.first_swing, f"allowed values are {', '.join(SIDES)}")

    def target(self, swing: str, support_pos: Array) -> Array:
        lateral = NOMINAL_FOOT_SPACING_M if swing == "left" else -NOMINAL_FOOT_SPACING_M
        return np.array([support_pos[0] + self.step_length_m, support_pos[1] + lateral])


class Telemetry(NamedTuple):
    """What the paper plots, for one control period (world frame unless stated)."""

    time_s: float
    state: str
    support: str
    x_p_des: float  # O_w [m]
    x_cp: float  # O_w [m]
    x_m: float  # O_w [m]
    xd_m: float  # O_w [m/s]
    x_s: float  # O_w [m]
    epsilon: float
    com: Array  # (3,)
    swing_target: Array  # (3,) world target of the swing foot (nan in DS)
    cop_expected: Array  # (2,) eq. 18, 22 from the reference torque, world xy [m]
    cop_desired: Array  # (2,) x_p^des in world xy [m]
    balancing: bool  # F_3^bal applied this period
    torque: Array  # (12,) reference torque Gamma (before the actuator clip) [N m]
    torque_swing: Array  # (12,) the swing-foot task's part of Gamma_2 (eq. 11) [N m]
    unloading_force_n: float  # DS: |expected force| on the foot being unloaded (eq. 8) [N]
    swing_force: Array  # (6,) epsilon F_s after saturation
    swing_blocked: bool  # the swing foot is blocked, its xy reference held (ours)
    wbc_time_s: float  # wall time of this control step [s]


class _Tasks(NamedTuple):
    """The task torques of one control period (eq. 11) and what balancing needs of them."""

    gamma1: Array  # (k,) task 1, CoM x
    gamma2: Array  # (k,) task 2 in task 1's null space
    gamma3: Array  # (k,) task 3 in the null space of tasks 1 and 2
    f3: Array  # (2,) task 3's force
    proj3: Array  # (k, 2) Tilde-N_12^T Tilde-J_3^T
    gamma_swing: Array  # (k,) the swing-foot part of gamma2
    swing_force: Array  # (6,) epsilon F_s after saturation
    swing_target: Array  # (3,) world target of the swing foot (nan in DS)


def _bias(j: Array, jdot_qd: Array, cd: wbc.ContactDynamics) -> Array:
    """A task's bias acceleration J' q' + J q''_0 (wbc's module docstring)."""
    return jdot_qd + j @ cd.qdd_0


class EfsmWalkingController:
    """reset(state, setup) once, then step(state) -> joint torques (12,) per control
    period, `JOINTS` order, clipped to the actuator limits. `period` holds what the paper
    plots of the last period (`Telemetry`); `telemetry()` its scalars."""

    def __init__(
        self,
        efsm: EfsmParams | None = None,
        wbc_params: WbcParams | None = None,
        plan: FootstepPlan | None = None,
        name: str = "efsm-oswbc",
    ) -> None:
        self.name = name
        self.efsm_params = efsm or EfsmParams()
        self.p = wbc_params or WbcParams()
        self.plan = plan or FootstepPlan()
        self.dyn = wbc.RobotDynamics()
        self.period: Telemetry | None = None
        # Ours (issue 20, `lean.py`): task 2's CoM reference shifted from where the paper
        # holds it (over the support sole): world position, velocity, acceleration (3,)
        # each; zero for the paper's controllers.
        self.com_shift: tuple[Array, Array, Array] = (np.zeros(3), np.zeros(3), np.zeros(3))

    # --- setup -------------------------------------------------------------------------
    def reset(self, state: BipedState, setup: BipedSetup) -> None:
        """Prepare a walk from the standing `state`; the world needs nothing back."""
        self.dt = float(setup.control_period_s)
        self.torque_limit = setup.torque_limit_n_m
        kin = self.dyn.evaluate(*self.dyn.configuration(state))
        soles = kin.sole_pos
        self.z_m0 = float(kin.com[2] - 0.5 * (soles["right"][2] + soles["left"][2]))
        self.yaw0 = float(np.arctan2(kin.ub_rot[1, 0], kin.ub_rot[0, 0]))
        self.r_ub_des = wbc.rot_z(self.yaw0)
        self.fsm = EventFsm(self.efsm_params, self.dt, self.plan.first_swing, self.plan.n_steps)
        swing = self.plan.first_swing
        self.swing_xy = self.plan.target(swing, soles[other_side(swing)])
        self.single_since = math.inf
        self.swing_blocked = False
        self.period = None

    def telemetry(self) -> dict[str, float]:
        """The last period's scalars worth logging (empty before the first step)."""
        tl = self.period
        if tl is None:
            return {}
        return {
            "x_p_des": tl.x_p_des, "x_cp": tl.x_cp, "x_m": tl.x_m, "xd_m": tl.xd_m,
            "x_s": tl.x_s, "epsilon": tl.epsilon, "balancing": float(tl.balancing),
            "unloading_force_n": tl.unloading_force_n,
        }  # fmt: skip

    # --- control ---------------------------------------------------------------------
    def _inputs(self, kin: wbc.Kinematics) -> tuple[dict[str, FsmInputs], dict[str, Frame]]:
        inputs, frames = {}, {}
        for side in SIDES:
            fr = rotating_frame(kin.sole_pos[side], kin.sole_pos[other_side(side)])
            ex = fr.rotation[:, 0]
            x_s = float(np.hypot(*(kin.sole_pos[other_side(side)] - kin.sole_pos[side])[:2]))
            inputs[side] = FsmInputs(
                x_m=float(ex @ (kin.com - fr.origin)),
                xd_m=float(ex @ kin.com_vel),
                x_s=x_s,
                z_m0=self.z_m0,
            )
            frames[side] = fr
        return inputs, frames

    def step(self, state: BipedState) -> Array:
        """The joint torques (12,) of this control period (Fig. 4, eq. 7)."""
        t0 = time.perf_counter()
        now = float(state.time_s)
        kin = self.dyn.evaluate(*self.dyn.configuration(state))
        inputs, frames = self._inputs(kin)
        out = self.fsm.step(inputs)
        support = out.support
        single = out.state in (WalkState.SSD, WalkState.SSA, WalkState.STOP)
        self._update_swing_reference(out, kin, single, now)
        contacts = [support] if single else [support, other_side(support)]
        jc = np.vstack([kin.j_sole[c] for c in contacts])
        jc_bias = np.concatenate([kin.sole_bias[c] for c in contacts])
        cd = wbc.contact_dynamics(kin.a, kin.nle, jc, jc_bias, self.dyn.s, self.p.rank_tolerance)
        points = [kin.sole_pos[c] for c in contacts]
        tasks = self._tasks(out, kin, frames[support], cd, single, points)
        gamma_t, balancing = self._balanced(tasks, kin, cd, contacts, points)
        gamma_c = np.zeros(self.dyn.k)
        if not single and cd.v2.shape[1] == 6:
            gamma_c = self._redistribution(out, cd, gamma_t, points)
        gamma = gamma_t + gamma_c + cd.gamma_gc
        self.period = self._period(
            now, out, inputs[support], frames[support], kin, cd, gamma, tasks, balancing,
            single, points, t0,
        )  # fmt: skip
        self.last_output: FsmOutput = out
        return np.clip(gamma, -self.torque_limit, self.torque_limit)

    def _update_swing_reference(
        self, out: FsmOutput, kin: wbc.Kinematics, single: bool, now: float
    ) -> None:
        """A new swing target at each footstep event; held where a blocked foot is (ours)."""
        p = self.p
        support = out.support
        swing = other_side(support)
        stop = out.state is WalkState.STOP
        if out.footstep_event:
            self.swing_xy = (
                kin.sole_pos[swing][:2].copy()
                if stop
                else self.plan.target(swing, kin.sole_pos[support])
            )
            self.single_since = now
            self.swing_blocked = False
        if single and not stop and p.hold_blocked_swing and not self.swing_blocked:
            if swing_foot_blocked(
                self.swing_xy - kin.sole_pos[swing][:2],
                kin.sole_vel[swing][:2],
                now - self.single_since,
                p,
            ):
                # ours: hold the reference where the blocked foot is along the walking
                # direction (the support sole's heading); the lateral target stays (docs)
                self.swing_blocked = True
                heading = kin.sole_rot[support][:2, 0] / np.hypot(*kin.sole_rot[support][:2, 0])
                ahead = float(heading @ (self.swing_xy - kin.sole_pos[swing][:2]))
                self.swing_xy = self.swing_xy - ahead * heading

    def _task2_rows(
        self, out: FsmOutput, kin: wbc.Kinematics, fr: Frame, single: bool, rot_err: Array
    ) -> tuple[Array, Array, Array, Array]:
        """Task 2: CoM y, z in O_w, upper-body yaw (+ the swing foot in single support).
        Returns (J_2, x''*_2, J_2' q', the swing target (nan in DS))."""
        p = self.p
        ey = fr.rotation[:, 1]
        com_rel = kin.com - fr.origin
        j2_rows = [ey @ kin.j_com, EZ @ kin.j_com, kin.j_ub[2]]
        shift_p, shift_v, shift_a = self.com_shift
        a2_ref = [
            p.kp * (ey @ shift_p - ey @ com_rel)
            - p.kv * (ey @ kin.com_vel - ey @ shift_v)
            + ey @ shift_a,
            p.kp * (self.z_m0 - com_rel[2]) - p.kv * kin.com_vel[2],
            p.kp * rot_err[2] - p.kv * kin.ub_omega[2],
        ]
        a2_bias = [ey @ kin.com_bias, kin.com_bias[2], kin.ub_bias[2]]
        swing_target = np.full(3, np.nan)
        if single:
            support, swing = out.support, other_side(out.support)
            h = p.swing_raise_m if out.swing_raise else p.swing_land_m
            if out.state is WalkState.STOP:
                h = 0.0  # STOP (ours): the unloaded rear foot rests where it is
            swing_target = np.array([*self.swing_xy, kin.sole_pos[support][2] + h])
            e_pos = swing_target - kin.sole_pos[swing]
            e_rot = wbc.orientation_error(self.r_ub_des, kin.sole_rot[swing])
            vel = kin.sole_vel[swing]
            j2_rows.extend(kin.j_sole[swing])
            a2_ref.extend(p.kp * np.concatenate([e_pos, e_rot]) - p.kv * vel)
            a2_bias.extend(kin.sole_bias[swing])
        return np.vstack(j2_rows), np.array(a2_ref), np.array(a2_bias), swing_target

    def _tasks(
        self,
        out: FsmOutput,
        kin: wbc.Kinematics,
        fr: Frame,
        cd: wbc.ContactDynamics,
        single: bool,
        points: list[Array],
    ) -> _Tasks:
        """Tasks 2, 3 and then 1 (its CoM x force from the desired CoP, appendix D-1)."""
        p, s = self.p, self.dyn.s
        rot_err = wbc.orientation_error(self.r_ub_des, kin.ub_rot)
        j2, a2_ref, a2_bias, swing_target = self._task2_rows(out, kin, fr, single, rot_err)
        j1 = (fr.rotation[:, 0] @ kin.j_com)[None, :]
        j3 = kin.j_ub[:2]
        m1 = wbc.task_maps(j1, cd, s)
        m12 = wbc.task_maps(np.vstack([j1, j2]), cd, s)
        m2 = wbc.task_maps(j2, cd, s)
        m3 = wbc.task_maps(j3, cd, s)
        f2 = m2.lam @ (a2_ref - _bias(j2, a2_bias, cd))
        swing_force = np.zeros(6)
        if single:
            lim = np.array([p.swing_force_limit_n] * 3 + [p.swing_moment_limit_n_m] * 3)
            swing_force = out.epsilon * np.clip(f2[3:], -lim, lim)
            f2[3:] = swing_force
        gamma2 = m1.n_tilde_t @ (m2.jt_tilde_t @ f2)
        # the swing-foot part of Gamma_2 (eq. 11), kept apart for the transition metrics
        gamma_swing = (
            m1.n_tilde_t @ (m2.jt_tilde_t[:, 3:] @ f2[3:]) if single else np.zeros(self.dyn.k)
        )
        # task 3: upper-body roll and pitch
        a3_ref = p.kp * rot_err[:2] - p.kv * kin.ub_omega[:2]
        f3 = m3.lam @ (a3_ref - _bias(j3, kin.ub_bias[:2], cd))
        proj3 = m12.n_tilde_t @ m3.jt_tilde_t  # (k, 2)
        gamma3 = proj3 @ f3
        # task 1: CoM x force from the desired CoP (appendix D-1), in O_w
        k_w = wbc.grasp_map(points, fr.origin, fr.rotation)
        kg = -k_w @ cd.g_map  # d(resultant in O_w)/d Gamma (6, k)
        w_bias = k_w @ cd.lambda_0 + kg @ cd.gamma_gc
        w_rest = kg @ (gamma2 + gamma3)
        q1 = float(kg[4] @ m1.jt_tilde_t[:, 0])
        f1 = wbc.com_x_force(out.x_p_des, w_rest, w_bias, q1)
        gamma1 = m1.jt_tilde_t[:, 0] * f1
        return _Tasks(gamma1, gamma2, gamma3, f3, proj3, gamma_swing, swing_force, swing_target)

    def _balanced(
        self,
        tasks: _Tasks,
        kin: wbc.Kinematics,
        cd: wbc.ContactDynamics,
        contacts: list[str],
        points: list[Array],
    ) -> tuple[Array, bool]:
        """Gamma_t = Gamma_1 + Gamma_2 + Gamma_3, task 3 modified by F_3^bal when the
        expected CoP leaves the margin-reduced support rectangle (eq. 23-29); and whether
        it was."""
        p = self.p
        gamma1, gamma2, gamma3 = tasks.gamma1, tasks.gamma2, tasks.gamma3
        heading = kin.sole_rot[contacts[0]][:, 0]
        rect, xr, yr = support_rectangle(
            [(kin.sole_pos[c], kin.sole_rot[c]) for c in contacts], heading, p.polygon_margin_m
        )
        k_r = wbc.grasp_map(points, rect.origin, rect.rotation)
        kg_r = -k_r @ cd.g_map
        gamma_t = gamma1 + gamma2 + gamma3
        wr_total = k_r @ cd.lambda_0 + kg_r @ (gamma_t + cd.gamma_gc)
        if not (p.balancing and wr_total[2] > 0.0):
            return gamma_t, False
        xe, ye = wbc.cop_from_wrench(wr_total)
        if xr[0] < xe < xr[1] and yr[0] < ye < yr[1]:
            return gamma_t, False
        w_sigma = k_r @ cd.lambda_0 + kg_r @ (gamma1 + gamma2 + cd.gamma_gc)
        q3 = kg_r[3:5] @ tasks.proj3
        if abs(np.linalg.det(q3)) <= 1e-9:
            return gamma_t, False
        target = (float(np.clip(xe, *xr)), float(np.clip(ye, *yr)))
        f3_bal = wbc.balancing_force(q3, tasks.f3, target, w_sigma)
        gamma3 = tasks.proj3 @ (tasks.f3 + f3_bal)
        return gamma1 + gamma2 + gamma3, True

    def _redistribution(
        self, out: FsmOutput, cd: wbc.ContactDynamics, gamma_t: Array, points: list[Array]
    ) -> Array:
        """Gamma_c, the contact wrench redistribution of appendix C (double support, W
        with a 6-column null space)."""
        p = self.p
        lam_pred = cd.lambda_0 - cd.g_map @ (gamma_t + cd.gamma_gc)
        k_world = wbc.grasp_map(points, np.zeros(3), np.eye(3))
        per_fz = out.state is WalkState.STAND or p.ds_distribution == "friction"
        lam_opt = wbc.min_tangential_distribution(
            lam_pred, k_world, p.normal_force_weight, p.contact_length_m, per_fz
        )
        eps = out.epsilon if out.state is WalkState.DS else 1.0
        f_cor = eps * lam_opt[:6] - lam_pred[:6]  # the unloading foot: contacts[0]
        select = np.hstack([np.eye(6), np.zeros((6, 6))])
        return wbc.redistribution_torque(cd.v2, cd.g_map, select, f_cor)

    def _period(
        self,
        now: float,
        out: FsmOutput,
        inp: FsmInputs,
        fr: Frame,
        kin: wbc.Kinematics,
        cd: wbc.ContactDynamics,
        gamma: Array,
        tasks: _Tasks,
        balancing: bool,
        single: bool,
        points: list[Array],
        t0: float,
    ) -> Telemetry:
        """What the paper plots of this period; the expected CoP from eq. 18, 22; the
        step's wall time since `t0` (perf_counter)."""
        lam_exp = cd.lambda_0 - cd.g_map @ gamma
        w_world = wbc.grasp_map(points, np.zeros(3), np.eye(3)) @ lam_exp
        cop_exp = np.array(wbc.cop_from_wrench(w_world)) if w_world[2] > 1.0 else np.full(2, np.nan)
        return Telemetry(
            time_s=now,
            state=str(out.state),
            support=out.support,
            x_p_des=out.x_p_des,
            x_cp=out.x_cp,
            x_m=inp.x_m,
            xd_m=inp.xd_m,
            x_s=inp.x_s,
            epsilon=out.epsilon,
            com=kin.com,
            swing_target=tasks.swing_target,
            cop_expected=cop_exp,
            cop_desired=(fr.origin + fr.rotation[:, 0] * out.x_p_des)[:2],
            balancing=balancing,
            torque=gamma,
            torque_swing=tasks.gamma_swing,
            unloading_force_n=float(np.linalg.norm(lam_exp[:3])) if not single else math.nan,
            swing_force=tasks.swing_force,
            swing_blocked=self.swing_blocked and single,
            wbc_time_s=time.perf_counter() - t0,
        )
