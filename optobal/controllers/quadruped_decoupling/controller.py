"""The paper-000 trot controller: a typed robot state in, joint torques out.

It never touches MuJoCo: the runner reads a `TrotState` each tick
(`optobal.controllers.quadruped_decoupling.state`) and applies the returned torques.
Per control period (1 ms, Table III):
1. state of the body: CoM position and velocity, roll-pitch-yaw and angular velocity
   (the CoM is the trunk's: the paper's rigid-body model neglects the 8 % leg mass);
2. feet in {B} through the leg kinematics (eq. 7-8) and the trunk orientation;
3. gait clock: diagonal (1, 3) stands for the first half of each 1 s period, (2, 4) for
   the second; at each switch the new swing legs record their lift-off state and their
   landing point (eq. 24);
4. stance: VMC wrench (eq. 3) -> GRF by the amended inverse (eq. 9-11, or eq. 31 inside
   the area N when region intervention is on) -> joint torques (eq. 12);
5. swing: cubic trajectories (eq. 25-27) tracked by foot VMC (eq. 28-29);
6. torques limited to 230 N m and, above 21 rad/s, never further accelerating a joint.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from optobal.controllers.orientation import body_angles_from_quat

from . import decoupling as dc
from . import gait
from .kinematics import contact_jacobian, foot_jacobian, foot_position, leg_gravity_torques
from .params import DIAGONALS, GaitParams, RobotGeometry, VmcGains
from .state import TrotState

#: Controller names (one scenario axis): the paper's method with region intervention
#: control (sec. 3.4) and the same without it (the paper's own comparison, sec. 4.2-4.4).
CONTROLLER_RIC = "decoupling-ric"
CONTROLLER_NO_RIC = "decoupling"


def limit_torques(
    tau_n_m: np.ndarray, joint_speed_rad_s: np.ndarray, torque_limit: float, speed_limit: float
) -> np.ndarray:
    """Table I motor limits: |tau| <= 230 N m, and no torque that would drive a joint
    already beyond 21 rad/s faster still (a motor cannot push past its top speed)."""
    tau = np.clip(tau_n_m, -torque_limit, torque_limit)
    over = (np.abs(joint_speed_rad_s) > speed_limit) & (tau * joint_speed_rad_s > 0.0)
    return np.where(over, 0.0, tau)


#: How far a loaded stance foot sinks into the ground [m]: the soft foot contact
#: (robot.xml solref 0.005) penetrates about 1.5 mm under 110 N on the home pose, about
#: 3 mm under the ~220 N of a trot stance foot. The ground surface is this far above the
#: stance-foot centres (minus the radius), and the swing foot aims there by default:
#: eq. 27 lands it at Q T_fly with zero velocity *on* the surface.
FOOT_SINK_M = 0.003
#: The first version's touch-down aim, FOOT_SINK_M *below* the stance feet (6 mm into the
#: ground), kept for the ablation of scripts/reproduce_paper000.py only: the foot then
#: touches down well before Q T_fly, still descending, and is dragged over the ground by
#: its eq. 28 spring until the switch; that trot runs faster than commanded
#: (docs/results_paper000.md, "Differences and why", measures both aims).
FIRST_VERSION_AIM_M = -FOOT_SINK_M


@dataclass(frozen=True)
class TrotTelemetry:
    """What paper 000 plots (Fig. 11-17), one control period. World frame, SI units."""

    time_s: float
    com_m: np.ndarray  # (3,) CoM (trunk) position
    com_velocity_m_s: np.ndarray  # (3,)
    angles_rad: np.ndarray  # (3,) roll, pitch, yaw
    angular_velocity_rad_s: np.ndarray  # (3,) world axes
    wrench_desired: np.ndarray  # (6,) eq. 3 output ^B F_CoM
    wrench_realised: np.ndarray  # (6,) M1 [F_i, F_i+2]: the passive force included (eq. 13)
    stance: int  # 0: legs 1-3 stand, 1: legs 2-4 stand
    intervening: bool  # CMPG inside N and RIC on: y passive, x active (eq. 31)
    grf_n: np.ndarray  # (6,) [F_i, F_i+2] of the stance feet
    torque_n_m: np.ndarray  # (12,) commanded joint torques, paper leg order
    swing_target_m: np.ndarray  # (2, 3) swing-foot targets in {B}
    swing_actual_m: np.ndarray  # (2, 3) swing-foot positions in {B}


class DecouplingTrotController:
    """Trot with six-dimensional force decoupling and region intervention (paper 000).

    Usage: ``reset(state, home_joint_angles_rad)`` once on the start state, then every
    control period ``torques = step(state)``: the joint torques (12,) [N m] in the order
    of `optobal.robots.quadruped_decoupling.JOINT_NAMES` (paper legs, hip roll to knee),
    the state's position- and velocity-dependent quantities current. ``last`` holds what
    the paper plots of the latest period (`TrotTelemetry`); ``telemetry()`` its scalars.
    """

    def __init__(
        self,
        speed_m_s: float = 0.5,
        ric: bool = True,
        geometry: RobotGeometry | None = None,
        gains: VmcGains | None = None,
        gait_params: GaitParams | None = None,
        contact_point_jacobian: bool = True,
        leg_gravity_compensation: bool = False,
        touchdown_aim_m: float = FOOT_SINK_M,
    ) -> None:
        """Args:
        speed_m_s: commanded average speed V_exp [m/s], in [0, 1.5].
        ric: region intervention control (sec. 3.4) on (controller ``decoupling-ric``)
            or off (``decoupling``).
        geometry, gains, gait_params: Table I, II, III (defaults: the paper's).
        contact_point_jacobian: map stance forces with the Jacobian of the ground
            contact point (eq. 12 for a foot of radius r); False: of the sphere
            centre, the first version's mapping (ablation only: it is 10 % off in
            F_x and leaves ~5 N m of pitch moment unrealised in every stance).
        leg_gravity_compensation: OPTION beyond the paper's equations (a
            feed-forward, no feedback): add each leg's own gravity torques
            sum_k J_k^T m_k g to eq. 12 and eq. 29. The paper's rigid-body model
            neglects the legs (8 % of the mass); without it a stance leg's weight
            through its hip roll makes ~1.4 N of lateral foot force the inverse did
            not ask for, opposite in the two diagonal feet: a ~1 N m yaw moment
            each stance (the yaw swing), and the swing foot sags off its trajectory.
        touchdown_aim_m: how far above the stance-foot contact points the swing
            foot aims to land [m]: the ground surface, FOOT_SINK_M (default);
            FIRST_VERSION_AIM_M is the first version's aim (ablation only).
        """
        if not (np.isfinite(speed_m_s) and 0.0 <= speed_m_s <= 1.5):
            raise ValueError(f"speed_m_s must be in [0, 1.5] m/s, got {speed_m_s!r}")
        self.speed_m_s = float(speed_m_s)
        self.ric = bool(ric)
        self.name = CONTROLLER_RIC if self.ric else CONTROLLER_NO_RIC
        self.geometry = geometry if geometry is not None else RobotGeometry()
        self.gains = gains if gains is not None else VmcGains()
        self.gait = gait_params if gait_params is not None else GaitParams()
        self.contact_point_jacobian = bool(contact_point_jacobian)
        self.leg_gravity_compensation = bool(leg_gravity_compensation)
        if not (np.isfinite(touchdown_aim_m) and abs(touchdown_aim_m) <= 0.02):
            raise ValueError(f"touchdown_aim_m must be in [-0.02, 0.02] m, got {touchdown_aim_m!r}")
        self.touchdown_aim_m = float(touchdown_aim_m)
        self.last: TrotTelemetry | None = None
        self._ready = False

    # ---- setup ---------------------------------------------------------------------

    def reset(self, state: TrotState, home_joint_angles_rad: np.ndarray) -> None:
        """Nominal feet ^B O_f (eq. 1) from the joint angles (4, 3) of the balanced posture
        (the ``home`` keyframe); desired height, lateral position and yaw from `state`;
        clock to zero.

        Raises:
            ValueError: the home angles are not a finite (4, 3) array.
        """
        home = np.asarray(home_joint_angles_rad, dtype=float)
        if home.shape != (4, 3) or not np.all(np.isfinite(home)):
            raise ValueError(
                f"home_joint_angles_rad must be a finite (4, 3) array, got shape {home.shape}"
            )
        g = self.geometry
        # Eq. 1: the balanced posture's feet in {B} (the trunk is level there).
        self._nominal = np.array(
            [foot_position(home[leg], leg, g) for leg in range(4)]
        )  # (4, 3) foot-sphere centres
        self._com0 = np.array(state.trunk_position_m)
        self._yaw0 = float(self._angles(state)[2])
        self._t0 = float(state.time_s)
        self._half = -1  # index of the current half period; -1 = not started
        self._lift = np.zeros((4, 3))  # lift-off positions in {B}
        self._lift_vx = np.zeros(4)  # foot x velocity in {B} at lift-off
        self._land_x = self._nominal[:, 0].copy()  # landing points in {B}
        self.last = None
        self._ready = True

    # ---- state readers ---------------------------------------------------------------

    @staticmethod
    def _angles(state: TrotState) -> np.ndarray:
        return body_angles_from_quat(state.imu_quat_wxyz)

    @staticmethod
    def _angular_velocity(state: TrotState) -> np.ndarray:
        return state.trunk_rotation @ state.imu_gyro_rad_s  # world axes

    def feet_in_body(self, state: TrotState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Foot-sphere centres (4, 3), their velocities (4, 3) in {B}, and world-axis leg
        Jacobians (4, 3, 3), from the joint angles via eq. 7-8."""
        r = state.trunk_rotation
        w = self._angular_velocity(state)
        pos = np.zeros((4, 3))
        vel = np.zeros((4, 3))
        jac = np.zeros((4, 3, 3))
        for leg in range(4):
            q = state.joint_angles_rad[leg]
            qd = state.joint_velocities_rad_s[leg]
            jac[leg] = r @ foot_jacobian(q, leg, self.geometry)
            pos[leg] = r @ foot_position(q, leg, self.geometry)
            vel[leg] = jac[leg] @ qd + np.cross(w, pos[leg])
        return pos, vel, jac

    def _stance_jacobian(
        self, state: TrotState, leg: int, centre_jacobian: np.ndarray
    ) -> np.ndarray:
        """Eq. 12's Jacobian: of the ground contact point, or of the sphere centre when
        ``contact_point_jacobian`` is off (the first version's mapping)."""
        if not self.contact_point_jacobian:
            return centre_jacobian
        q = state.joint_angles_rad[leg]
        return contact_jacobian(q, leg, self.geometry, state.trunk_rotation)

    def _leg_weight(self, state: TrotState, leg: int) -> np.ndarray:
        """The leg's own gravity torques (the `leg_gravity_compensation` option)."""
        q = state.joint_angles_rad[leg]
        return leg_gravity_torques(q, leg, self.geometry, state.trunk_rotation)

    # ---- control ---------------------------------------------------------------------

    def step(self, state: TrotState) -> np.ndarray:
        """One control period: joint torques (12,) [N m]; sets ``self.last``.

        Raises:
            ValueError: called before ``reset``.
        """
        if not self._ready:
            raise ValueError("call reset(state, home_joint_angles_rad) before step(state)")
        g = self.geometry
        t = float(state.time_s) - self._t0
        t_half = self.gait.stance_s
        half = int(np.floor(t / t_half + 1e-9))
        stance = half % 2
        swing = 1 - stance
        com = state.trunk_position_m
        vel = state.trunk_velocity_m_s
        angles = self._angles(state)
        omega = self._angular_velocity(state)
        feet, feet_vel, jac = self.feet_in_body(state)
        contact = feet - np.array([0.0, 0.0, g.foot_radius_m])  # ground contact points
        self._plan_landing(half, swing, feet, float(vel[0]), t_half)

        tau = np.zeros((4, 3))
        i, j = DIAGONALS[stance]
        wrench, grf, intervening = self._stance(state, stance, (com, vel, angles, omega),
                                                contact, jac, tau)  # fmt: skip
        targets = self._swing(state, t - half * t_half, stance, feet, feet_vel, jac, tau)

        tau = limit_torques(tau, state.joint_velocities_rad_s, g.torque_limit_n_m,
                            g.speed_limit_rad_s)  # fmt: skip
        self.last = TrotTelemetry(
            time_s=float(state.time_s),
            com_m=com,
            com_velocity_m_s=vel,
            angles_rad=angles,
            angular_velocity_rad_s=omega,
            wrench_desired=wrench,
            wrench_realised=dc.wrench_of_forces(contact[i], contact[j], grf),
            stance=stance,
            intervening=intervening,
            grf_n=grf,
            torque_n_m=tau.reshape(-1),
            swing_target_m=targets,
            swing_actual_m=feet[list(DIAGONALS[swing])],
        )
        return tau.reshape(-1)

    def _plan_landing(
        self, half: int, swing: int, feet: np.ndarray, v_now: float, t_half: float
    ) -> None:
        """At a leg switch the new swing legs record their lift-off state (eq. 25-27);
        every period their landing points follow eq. 24 with the present ^B V_XCoM
        (Raibert's rule), so the CoM-MP offset at the next switch matches the speed."""
        gp = self.gait
        if half != self._half:  # leg switch: the new swing legs lift off
            self._half = half
            for leg in DIAGONALS[swing]:
                self._lift[leg] = feet[leg]
                self._lift_vx[leg] = -v_now  # a standing foot moves at -V_CoM in {B}
        s = gait.distance_factor(v_now, self.speed_m_s, gp.distance_factors, gp.slow_fraction)
        x_offset = gait.landing_offset(v_now, t_half, s)
        for leg in DIAGONALS[swing]:
            self._land_x[leg] = self._nominal[leg, 0] + x_offset

    def _stance(
        self,
        state: TrotState,
        stance: int,
        body: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
        contact: np.ndarray,
        jac: np.ndarray,
        tau: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, bool]:
        """Stance: eq. 3 -> eq. 9-11 (or 31 inside N with RIC) -> eq. 12, into `tau`.
        `body`: CoM position, velocity, roll-pitch-yaw, angular velocity. Returns the
        desired wrench, the stance GRFs [F_i, F_i+2] and whether RIC intervened."""
        g, k, gp = self.geometry, self.gains, self.gait
        com, vel, angles, omega = body
        i, j = DIAGONALS[stance]
        desired_pos = np.array([com[0], self._com0[1], self._com0[2]])
        wrench = dc.com_vmc_wrench(
            com, vel, angles, omega,
            desired_pos, np.array([self.speed_m_s, 0.0, 0.0]),
            np.array([0.0, 0.0, self._yaw0]), np.zeros(3),
            k, g.total_mass_kg,
        )  # fmt: skip
        intervening = self.ric and gait.in_region(
            np.zeros(3), contact[i], contact[j], gp.region_dy_m, gp.region_dy_prime_m
        )
        passive = "y" if intervening else "x"
        grf = dc.ground_reaction_forces(contact[i], contact[j], wrench, passive)
        for leg, force in ((i, grf[0:3]), (j, grf[3:6])):
            tau[leg] = dc.stance_torques(self._stance_jacobian(state, leg, jac[leg]), force)
            if self.leg_gravity_compensation:
                tau[leg] += self._leg_weight(state, leg)
        return wrench, grf, bool(intervening)

    def _swing(
        self,
        state: TrotState,
        ts: float,
        stance: int,
        feet: np.ndarray,
        feet_vel: np.ndarray,
        jac: np.ndarray,
        tau: np.ndarray,
    ) -> np.ndarray:
        """Swing: eq. 25-27 -> eq. 28 -> eq. 29, into `tau`, at `ts` into the swing.
        Returns the swing-foot targets (2, 3) in {B}."""
        k, gp = self.gains, self.gait
        t_half = gp.stance_s
        i, j = DIAGONALS[stance]
        # Touch-down height: the ground surface, touchdown_aim_m (FOOT_SINK_M) above the
        # loaded stance feet, so the foot is down at Q T_fly even when the body rides off
        # its nominal height (eq. 27 lands at ^B O_fz, which assumes the body at it).
        z_land = 0.5 * (feet[i, 2] + feet[j, 2]) + self.touchdown_aim_m
        targets = np.zeros((2, 3))
        for n, leg in enumerate(DIAGONALS[1 - stance]):
            x_d, vx_d = gait.swing_x(
                ts, t_half, self._lift[leg, 0], self._lift_vx[leg], self._land_x[leg]
            )
            z_d, vz_d = gait.swing_z(
                ts, t_half, self._lift[leg, 2], self._nominal[leg, 2] + gp.lift_height_m,
                z_land, gp.time_factor_q,
            )  # fmt: skip
            target = np.array([x_d, self._nominal[leg, 1], z_d])
            targets[n] = target
            force = gait.foot_vmc_force(
                target, np.array([vx_d, 0.0, vz_d]), feet[leg], feet_vel[leg], k
            )
            tau[leg] = dc.swing_torques(jac[leg], force)
            if self.leg_gravity_compensation:
                tau[leg] += self._leg_weight(state, leg)
        return targets

    def telemetry(self) -> dict[str, float]:
        """Scalars of the latest period (empty before the first): the stance diagonal,
        whether RIC acts, and the virtual wrench the GRFs realise (eq. 13)."""
        tl = self.last
        if tl is None:
            return {}
        out = {"time_s": tl.time_s, "stance": float(tl.stance),
               "intervening": float(tl.intervening)}  # fmt: skip
        for k, axis in enumerate(("force_x_n", "force_y_n", "force_z_n",
                                  "torque_x_n_m", "torque_y_n_m", "torque_z_n_m")):  # fmt: skip
            out[f"realised_{axis}"] = float(tl.wrench_realised[k])
        return out
