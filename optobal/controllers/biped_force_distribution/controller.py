"""Biped attitude control by environmental force interaction (paper 004): the controller.

Fujimoto and Kawamura, "Attitude Control Experiments of Biped Walking Robot based on
Environmental Force Interaction", AMC 1998. Equation numbers refer to that paper; the
readings of its garbled equations are in ``shared/READINGS.md`` (Paper 004).

The hierarchy of the paper's Fig. 4, as implemented here:

1. posture control (eq. 38-45, `posture.posture_control`): CoM position and body
   attitude errors -> the control inputs ZMP_x, ZMP_y, f_Cz, df_Cx, df_Cy, n_Bz of the
   reduced model (eq. 28-33);
2. equivalent CoM wrench u_c (eq. 46-50, `posture.com_wrench`);
3. optimal weighted force distribution u = W^2 K^T (K W^2 K^T)^-1 u_c (eq. 51-52,
   `distribution.distribute_wrench`), with K of eq. 7 mapping the two foot wrenches to
   the CoM wrench;
4. per-foot force control (`foot_force`): an admittance that shifts each foot's pose
   reference relative to the trunk until the measured foot wrench equals the distributed
   one, over a workspace position controller (one Newton step of the leg's inverse
   kinematics);
5. joint torques: contact-consistent gravity compensation with the desired foot wrenches
   (tau = g(q) - J^T u) plus a joint PD to the home posture shifted by step 4.

The paper's real robot used an H-infinity joint position servo under a Newton-method
workspace controller; step 5 is our stand-in for that servo (see
``docs/controllers/biped_force_distribution.md``).

Frames: world z up, the robot faces +x. The *support frame* has its origin at the
midpoint of the two sole centres and world-aligned axes; ZMP and CoM of the posture
controller are expressed in it (paper: "with respect to the origin").
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np

from optobal.controllers.orientation import body_angles_from_quat
from optobal.errors import invalid
from optobal.robots import biped_force_distribution as facts

from .distribution import (
    distribute_wrench,
    foot_to_com_matrix,
    foot_wrenches_at_origin,
    zmp_from_wrench,
)
from .foot_force import admittance_step, ground_wrench_from_ankle_sensor
from .params import MIN_CONTROL_COM_HEIGHT_M, ForceDistributionParams, ServoGains
from .posture import com_wrench, posture_control
from .state import BipedState, StateReader

#: Controller names: the paper's hierarchy (Fig. 4 simplified), and the same without
#: the per-foot force layer (admittance off: distributed wrench fed forward over the
#: bare joint servo), to show what the force control adds.
CONTROLLERS: dict[str, str] = {
    "force-distribution": "paper 004: posture control (eq. 38-45), optimal force "
    "distribution (eq. 51-52) and per-foot force control",
    "force-distribution-no-admittance": "the same without the foot force control layer",
    "force-distribution-vision": "ours (issue 20): the paper's, leaning its CoM and posture "
    "reference (eq. 38-39) toward a ball the head camera sees coming (vision.py)",
}
DEFAULT_CONTROLLER = "force-distribution"


class ForceDistributionTelemetry(NamedTuple):
    """What paper 004 plots (Fig. 5-7), plus the intermediate wrenches."""

    time_s: float
    com_m: np.ndarray  # (3,) CoM in the world
    com_error_m: np.ndarray  # (3,) CoM minus its reference (Fig. 5a)
    body_angles_rad: np.ndarray  # (3,) trunk roll, pitch, yaw
    body_angle_error_rad: np.ndarray  # (3,) minus their references (Fig. 5b)
    com_support_m: np.ndarray  # (3,) CoM in the support frame (Fig. 6-7 "COM")
    zmp_command_m: np.ndarray  # (2,) clipped ZMP command, support frame (eq. 44-45)
    zmp_measured_m: np.ndarray  # (2,) ZMP from the ankle F/T sensors, support frame (Fig. 6)
    com_wrench: np.ndarray  # (6,) u_c
    foot_wrench_desired: np.ndarray  # (12,) u of eq. 51
    foot_wrench_measured: np.ndarray  # (12,) from the sensors


def servo_gains(controller: str) -> ServoGains:
    """The servo layers of controller `controller` (one of `CONTROLLERS`)."""
    if controller not in CONTROLLERS:
        raise invalid("controller", controller, f"allowed values are {', '.join(CONTROLLERS)}")
    if controller == "force-distribution-no-admittance":
        return ServoGains(force_compliance_m_per_n_s=0.0, moment_compliance_rad_per_n_m_s=0.0)
    return ServoGains()


def make_controller(controller: str) -> BiPedForceDistributionController:
    """The controller named `controller` (one of `CONTROLLERS`), Table 1 parameters."""
    return BiPedForceDistributionController(gains=servo_gains(controller), name=controller)


class BiPedForceDistributionController:
    """Posture control with optimal force distribution (paper 004, Fig. 4 simplified).

    Usage: ``reset(state, model)`` once, then every physics step
    ``command = step(state)`` with the `BipedState` of that step (`StateReader`); the
    command is the actuator torques. ``latest`` holds what the last step computed.
    """

    def __init__(
        self,
        params: ForceDistributionParams | None = None,
        gains: ServoGains | None = None,
        name: str = DEFAULT_CONTROLLER,
    ) -> None:
        self.params = params if params is not None else ForceDistributionParams()
        self.gains = gains if gains is not None else ServoGains()
        self.name = name
        self.latest: ForceDistributionTelemetry | None = None
        self._ready = False

    # ---- setup ---------------------------------------------------------------------

    def reset(self, state: BipedState | None, model: mujoco.MjModel) -> None:
        """Resolve the model's joints and actuators, read the home posture and the posture
        references, zero the admittance.

        The references (CoM in the support frame, body angles) are those of the model's
        ``home`` keyframe, not of `state` (which may start off it, e.g. by joint noise).

        Raises:
            ValueError: the model lacks the home keyframe or a named element.
        """
        del state  # the references come from the keyframe, not the current state
        try:
            key = model.key(facts.HOME_KEY)
        except KeyError as err:
            raise ValueError(f"model has no keyframe named {facts.HOME_KEY!r}") from err
        g = self.gains
        bodies = [model.body(facts.foot_body(s)).id for s in facts.FEET]
        self._foot_mass = [float(model.body_subtreemass[b]) for b in bodies]
        self._leg_qadr, self._leg_dadr = [], []
        for side in facts.FEET:
            joints = [model.joint(facts.leg_joint(side, j)) for j in facts.LEG_JOINTS]
            self._leg_qadr.append(np.array([j.qposadr[0] for j in joints]))
            self._leg_dadr.append(np.array([j.dofadr[0] for j in joints]))
        self._arm_qadr = np.array([model.joint(j).qposadr[0] for j in facts.ARM_JOINTS])
        self._arm_dadr = np.array([model.joint(j).dofadr[0] for j in facts.ARM_JOINTS])
        # Actuators by the joint they drive (actuators are named after their joints).
        self._act_dadr = np.array([model.jnt_dofadr[j] for j in model.actuator_trnid[:, 0]])
        self._ctrl_lo = model.actuator_ctrlrange[:, 0].copy()
        self._ctrl_hi = model.actuator_ctrlrange[:, 1].copy()
        self._dt = float(model.opt.timestep)

        self._q_home = key.qpos.copy()
        scratch = mujoco.MjData(model)
        scratch.qpos[:] = key.qpos
        mujoco.mj_forward(model, scratch)
        home = StateReader(model).read(scratch)
        self._com_ref = home.com_m - home.support_origin_m
        self._angles_ref = body_angles_from_quat(home.imu_quat)
        self._offsets = [np.zeros(6) for _ in facts.FEET]
        self._compliance = np.array(
            [g.force_compliance_m_per_n_s] * 3 + [g.moment_compliance_rad_per_n_m_s] * 3
        )
        self._offset_limit = np.array([g.max_position_offset_m] * 3 + [g.max_angle_offset_rad] * 3)
        self.latest = None
        self._ready = True

    # ---- control ---------------------------------------------------------------------

    def measured_foot_wrench(self, state: BipedState, foot: int) -> np.ndarray:
        """Ground wrench on foot `foot` about its sole centre, world axes (6,)."""
        f = state.feet[foot]
        return ground_wrench_from_ankle_sensor(
            f.ankle_force_n,
            f.ankle_torque_n_m,
            f.ankle_rotation,
            f.ankle_m,
            f.sole_m,
            self._foot_mass[foot],
            f.foot_com_m,
            self.params.gravity_m_s2,
        )

    def step(self, state: BipedState) -> np.ndarray:
        """One control period: returns the actuator torques (nu,) [N m], within ctrlrange.

        Also sets ``self.latest``. Raises ValueError if called before ``reset``.
        """
        if not self._ready:
            raise ValueError("call reset(state, model) before step(state)")
        p = self.params
        origin = state.support_origin_m
        com_world = state.com_m
        com = com_world - origin  # support frame (3,)
        angles = body_angles_from_quat(state.imu_quat)
        soles = [f.sole_m for f in state.feet]

        # 1-3: posture control -> CoM wrench -> distribution.
        com_law = np.array([com[0], com[1], max(com[2], MIN_CONTROL_COM_HEIGHT_M)])
        command = posture_control(
            com_law,
            self._com_ref,
            state.com_velocity_m_s,
            angles,
            self._angles_ref,
            state.body_rate_rad_s,
            p,
        )
        u_c = com_wrench(com_law, command)
        k = foot_to_com_matrix(soles[0] - com_world, soles[1] - com_world)
        u_des = distribute_wrench(k, u_c, p.weights)  # (12,)
        u_meas = np.concatenate([self.measured_foot_wrench(state, i) for i in range(2)])
        ctrl = self._torques(state, u_des, u_meas)

        f0, n0 = foot_wrenches_at_origin(soles[0] - origin, soles[1] - origin, u_meas)
        zmp_measured = (
            zmp_from_wrench(f0, n0) if f0[2] > 0.0 else np.full(2, np.nan)
        )  # airborne: no ZMP
        self.latest = ForceDistributionTelemetry(
            time_s=state.time_s,
            com_m=com_world,
            com_error_m=com - self._com_ref,
            body_angles_rad=angles,
            body_angle_error_rad=angles - self._angles_ref,
            com_support_m=com,
            zmp_command_m=command.zmp_m,
            zmp_measured_m=zmp_measured,
            com_wrench=u_c,
            foot_wrench_desired=u_des,
            foot_wrench_measured=u_meas,
        )
        return ctrl

    def _torques(self, state: BipedState, u_des: np.ndarray, u_meas: np.ndarray) -> np.ndarray:
        """4-5: per-foot admittance over the leg's workspace position control, then the
        joint torques (clipped to the actuators' ranges)."""
        g = self.gains
        tau = np.array(state.bias_force)  # (nv,) gravity + Coriolis at the current state
        q_ref = self._q_home.copy()
        for i in range(2):
            sl = slice(6 * i, 6 * i + 6)
            self._offsets[i] = admittance_step(
                self._offsets[i],
                u_meas[sl],
                u_des[sl],
                self._compliance,
                g.admittance_leak_1_s,
                self._dt,
                self._offset_limit,
            )
            jac = state.feet[i].jacobian  # (6, nv)
            tau -= jac.T @ u_des[sl]  # contact-consistent gravity compensation + force
            leg_jac = jac[:, self._leg_dadr[i]]  # (6, 6): foot twist per leg joint rate
            q_ref[self._leg_qadr[i]] += np.linalg.lstsq(leg_jac, self._offsets[i], rcond=1e-6)[0]
        qpos, qvel = state.qpos, state.qvel
        for qadr, dadr in zip(self._leg_qadr, self._leg_dadr, strict=True):
            tau[dadr] += (
                g.leg_kp_n_m_per_rad * (q_ref[qadr] - qpos[qadr])
                - g.leg_kd_n_m_s_per_rad * qvel[dadr]
            )
        tau[self._arm_dadr] += (
            g.arm_kp_n_m_per_rad * (q_ref[self._arm_qadr] - qpos[self._arm_qadr])
            - g.arm_kd_n_m_s_per_rad * qvel[self._arm_dadr]
        )
        return np.clip(tau[self._act_dadr], self._ctrl_lo, self._ctrl_hi)

    def telemetry(self) -> dict[str, float]:
        """The last step's errors and ZMPs as scalars (empty before the first step)."""
        t = self.latest
        if t is None:
            return {}
        out: dict[str, float] = {}
        for k, axis in enumerate("xyz"):
            out[f"com_error_{axis}_m"] = float(t.com_error_m[k])
        for k, axis in enumerate(("roll", "pitch", "yaw")):
            out[f"{axis}_error_rad"] = float(t.body_angle_error_rad[k])
        for k, axis in enumerate("xy"):
            out[f"zmp_command_{axis}_m"] = float(t.zmp_command_m[k])
            out[f"zmp_measured_{axis}_m"] = float(t.zmp_measured_m[k])
        return out
