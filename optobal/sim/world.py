"""The MuJoCo world: load a scene, reset to `home`, step at 1 kHz, read a typed state.

The World owns one `MjModel`/`MjData` pair and the index maps between the robot's
named elements (`optobal.robots.coman`) and MuJoCo's arrays; controllers never touch
MuJoCo directly. The CoP comes from the ankle force/torque sensors, as on the real
robot, corrected for the weight of the foot below the sensor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from optobal.errors import ConfigError
from optobal.robots import coman
from optobal.sim import scene as pendulum_scene
from optobal.sim.state import BallState, FootWrench, RobotState, frozen, read_only

GRAVITY = 9.81  # [m/s^2], as MuJoCo's default <option gravity>
#: A foot carries load when its vertical ground reaction exceeds this [N]: 1.6 % of the
#: robot's weight, above the sensors' noise floor on the real robot (a few N).
CONTACT_FORCE_N = 5.0


def cross3(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """a x b for 3-vectors (np.cross costs ~10x more for single vectors)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


_CORNER_SIGNS = np.array([[sx, sy, -1.0] for sx in (-1.0, 1.0) for sy in (-1.0, 1.0)])  # (4, 3)


def _tilt(cos_angle: float) -> float:
    """Angle [rad] of a body axis from vertical, from the z entry of that axis (math.acos
    costs a tenth of np.arccos on a scalar)."""
    return math.acos(max(-1.0, min(1.0, float(cos_angle))))


def convex_hull(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Counter-clockwise convex hull (k, 2) of 2D points (Andrew's monotone chain)."""
    arr = np.asarray(points, dtype=np.float64)
    pts = sorted(map(tuple, arr.tolist()))  # Python floats: ~5x faster than NumPy rows
    if len(pts) <= 2:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def cop_on_plane(force: NDArray, moment: NDArray, point: NDArray, plane_z: float) -> NDArray:
    """Centre of pressure on the plane z = plane_z of the wrench (force, moment about point).

    A force f applied at p on the plane has moment (p - a) x f about a; solving for p with
    h = a_z - plane_z: p_x = a_x + (-n_y - h f_x) / f_z, p_y = a_y + (n_x - h f_y) / f_z.
    """
    fz = force[2]
    if abs(fz) < 1e-9:
        return np.full(3, np.nan)
    h = point[2] - plane_z
    return np.array(
        [
            point[0] + (-moment[1] - h * force[0]) / fz,
            point[1] + (moment[0] - h * force[1]) / fz,
            plane_z,
        ]
    )


@dataclass(frozen=True)
class _Index:
    link_qpos: NDArray[np.int64]
    link_dof: NDArray[np.int64]
    rotor_qpos: NDArray[np.int64]
    rotor_dof: NDArray[np.int64]
    sea_actuators: NDArray[np.int64]
    servo_actuators: NDArray[np.int64]
    stiffness: NDArray[np.float64]


def _index(model: mujoco.MjModel) -> _Index:
    def joint(name: str) -> mujoco._structs._MjModelJointViews:
        try:
            return model.joint(name)
        except KeyError as err:
            raise ConfigError(f"the model has no joint {name!r}") from err

    def actuator(name: str) -> int:
        try:
            return model.actuator(name).id
        except KeyError as err:
            raise ConfigError(f"the model has no actuator {name!r}") from err

    links = [joint(n) for n in coman.LINK_JOINTS]
    rotors = [joint(coman.motor_joint(n)) for n in coman.SEA_JOINTS]
    stiffness = np.array(
        [
            model.tendon_stiffness[model.tendon(coman.spring_tendon(n)).id][0]
            if model.tendon_stiffness.ndim == 2
            else model.tendon_stiffness[model.tendon(coman.spring_tendon(n)).id]
            for n in coman.SEA_JOINTS
        ]
    )
    return _Index(
        link_qpos=np.array([j.qposadr[0] for j in links]),
        link_dof=np.array([j.dofadr[0] for j in links]),
        rotor_qpos=np.array([j.qposadr[0] for j in rotors]),
        rotor_dof=np.array([j.dofadr[0] for j in rotors]),
        sea_actuators=np.array([actuator(n) for n in coman.SEA_JOINTS]),
        servo_actuators=np.array([actuator(n) for n in coman.SERVO_JOINTS]),
        stiffness=stiffness.astype(np.float64),
    )


class World:
    """One pendulum-impact world (or the robot alone when `pendulum` is None)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        pendulum: pendulum_scene.PendulumGeometry | None = None,
    ) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        self.pendulum = pendulum
        self.dt = float(model.opt.timestep)
        # kinetic energy for the Lyapunov monitor (paper 003 eq. 8, 18)
        model.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
        self._ix = _index(model)
        self._base = model.body(coman.BASE_BODY).id
        self._torso = model.body(coman.TORSO_BODY).id
        self._robot_mass = float(model.body_subtreemass[self._base])
        self._base_joint_qpos = model.jnt_qposadr[model.body_jntadr[self._base]]
        self._base_joint_dof = model.jnt_dofadr[model.body_jntadr[self._base]]
        self._feet = {}
        for side in coman.SIDES:
            body = model.body(coman.FOOT_BODY[side]).id
            self._feet[side] = dict(
                body=body,
                weight=np.array([0.0, 0.0, -GRAVITY * float(model.body_mass[body])]),
                site=model.site(coman.ANKLE_FT_SITE[side]).id,
                force_adr=model.sensor_adr[model.sensor(coman.ANKLE_FORCE_SENSOR[side]).id],
                torque_adr=model.sensor_adr[model.sensor(coman.ANKLE_TORQUE_SENSOR[side]).id],
                sole=model.geom(coman.SOLE_GEOM[side]).id,
            )
        self._robot_geoms = {
            g for g in range(model.ngeom) if self._is_robot_body(int(model.geom_bodyid[g]))
        }
        self.servo_home = np.zeros(len(coman.SERVO_JOINTS))
        self._hinge_qpos = self._hinge_dof = None
        self._ball_geom = self._ball_site = -1
        if pendulum is not None:
            hinge = model.joint(pendulum_scene.PENDULUM_HINGE)
            self._hinge_qpos, self._hinge_dof = hinge.qposadr[0], hinge.dofadr[0]
            self._ball_geom = model.geom(pendulum_scene.BALL_GEOM).id
            self._ball_site = model.site(pendulum_scene.BALL_SITE).id
        self.ball_held = False
        self.reset()

    @classmethod
    def pendulum_impact(
        cls, config: pendulum_scene.PendulumConfig, scene_xml=coman.SCENE_PENDULUM_XML
    ) -> World:
        model, geometry = pendulum_scene.build_pendulum_model(config, scene_xml)
        return cls(model, geometry)

    def _is_robot_body(self, body: int) -> bool:
        while body > 0:
            if body == self._base:
                return True
            body = int(self.model.body_parentid[body])
        return False

    # --- lifecycle -------------------------------------------------------------------
    def reset(self, spring_preload: NDArray[np.float64] | None = None) -> None:
        """Reset to the `home` keyframe; the ball held at its release angle.

        spring_preload: (12,) link torques [N m] the SEA springs should carry at rest;
        rotors start at theta = q + tau / K so the robot does not sag at t = 0.
        """
        key = self.model.key(coman.HOME_KEY).id
        mujoco.mj_resetDataKeyframe(self.model, self.data, key)
        q = self.data.qpos[self._ix.link_qpos[: len(coman.SEA_JOINTS)]]
        theta = q.copy()
        if spring_preload is not None:
            preload = np.asarray(spring_preload, dtype=np.float64)
            if preload.shape != (len(coman.SEA_JOINTS),) or not np.all(np.isfinite(preload)):
                raise ConfigError(f"spring_preload must be 12 finite torques, got {preload!r}")
            theta = q + preload / self._ix.stiffness
        self.data.qpos[self._ix.rotor_qpos] = theta
        self.servo_home = self.data.qpos[self._ix.link_qpos[len(coman.SEA_JOINTS) :]].copy()
        self.data.ctrl[self._ix.servo_actuators] = self.servo_home
        if self.pendulum is not None:
            self.ball_held = True
            self._hold_ball()
        mujoco.mj_forward(self.model, self.data)

    def _hold_ball(self) -> None:
        self.data.qpos[self._hinge_qpos] = self.pendulum.release_angle_rad
        self.data.qvel[self._hinge_dof] = 0.0

    def motor_state(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(theta, dtheta) of the 12 SEA rotors: all the SEA law needs each step."""
        return self.data.qpos[self._ix.rotor_qpos], self.data.qvel[self._ix.rotor_dof]

    def release_ball(self) -> None:
        self.ball_held = False

    # --- stepping --------------------------------------------------------------------
    def step(
        self,
        motor_torque: NDArray[np.float64],
        servo_target: NDArray[np.float64] | None = None,
    ) -> None:
        """Advance one physics step (1 ms) with SEA motor torques (12,) [N m] and servo
        position targets (13,) [rad] (default: the home posture)."""
        self.data.ctrl[self._ix.sea_actuators] = motor_torque
        if servo_target is not None:
            self.data.ctrl[self._ix.servo_actuators] = servo_target
        if self.ball_held:
            self._hold_ball()
        mujoco.mj_step(self.model, self.data)

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def warnings(self) -> dict[str, int]:
        """MuJoCo warnings raised so far, by name (empty when none)."""
        numbers = self.data.warning.number  # (7,) one vectorised read (a loop costs 0.25 ms)
        if not numbers.any():
            return {}
        return {mujoco.mjtWarning(i).name: int(n) for i, n in enumerate(numbers) if n > 0}

    def is_finite(self) -> bool:
        return bool(np.all(np.isfinite(self.data.qpos)) and np.all(np.isfinite(self.data.qvel)))

    # --- reading ---------------------------------------------------------------------
    def _foot_wrench(self, side: str, corners: NDArray[np.float64]) -> FootWrench:
        f = self._feet[side]
        d = self.data
        rot = d.site_xmat[f["site"]].reshape(3, 3)
        ankle = d.site_xpos[f["site"]].copy()
        # MuJoCo's force/torque sensors report the wrench the child (foot) exerts on its
        # parent, in the site frame; the parent's wrench on the foot is its negative.
        f_parent = rot @ d.sensordata[f["force_adr"] : f["force_adr"] + 3]
        n_parent = rot @ d.sensordata[f["torque_adr"] : f["torque_adr"] + 3]
        weight = f["weight"]  # (0, 0, -m g) of the foot
        lever = d.xipos[f["body"]] - ankle
        # Static balance of the foot: ground + parent + weight = 0 (foot accelerations are
        # negligible while it stands).
        force = -f_parent - weight
        moment = -n_parent - cross3(lever, weight)
        sole_z = float(corners[:, 2].min())
        in_contact = bool(force[2] > CONTACT_FORCE_N)
        cop = cop_on_plane(force, moment, ankle, sole_z) if in_contact else np.full(3, np.nan)
        return FootWrench(
            force=read_only(force),
            moment_about_ankle=read_only(moment),
            ankle=read_only(ankle),
            cop=read_only(cop),
            in_contact=in_contact,
        )

    def _sole_corners(self, side: str) -> NDArray[np.float64]:
        g = self._feet[side]["sole"]
        rot = self.data.geom_xmat[g].reshape(3, 3)
        return self.data.geom_xpos[g] + (_CORNER_SIGNS * self.model.geom_size[g]) @ rot.T

    def sole_tilt(self, side: str) -> float:
        return _tilt(self.data.geom_xmat[self._feet[side]["sole"]][8])

    def state(self) -> RobotState:
        d = self.data
        ix = self._ix
        n_sea = len(coman.SEA_JOINTS)
        q = d.qpos[ix.link_qpos]
        theta = d.qpos[ix.rotor_qpos]
        corners = {s: self._sole_corners(s) for s in coman.SIDES}
        feet = {s: self._foot_wrench(s, corners[s]) for s in coman.SIDES}
        total_f = np.zeros(3)
        total_n = np.zeros(3)
        for fw in feet.values():
            total_f += fw.force
            total_n += fw.moment_about_ankle + cross3(fw.ankle, fw.force)
        loaded = [s for s in coman.SIDES if feet[s].in_contact]
        ground_z = min(float(c[:, 2].min()) for c in corners.values())
        cop = (
            cop_on_plane(total_f, total_n, np.zeros(3), ground_z)
            if total_f[2] > CONTACT_FORCE_N
            else np.full(3, np.nan)
        )
        loaded_corners = [corners[s][:, :2] for s in loaded]
        polygon = convex_hull(np.vstack(loaded_corners)) if loaded else np.zeros((0, 2))
        mujoco.mj_subtreeVel(self.model, d)  # subtree_linvel is not computed by mj_step
        com_vel = d.subtree_linvel[self._base]
        bq, bd = self._base_joint_qpos, self._base_joint_dof
        spring = ix.stiffness * (theta - q[:n_sea])
        return RobotState(
            time_s=float(d.time),
            q=read_only(q),  # fancy indexing made these copies already
            dq=read_only(d.qvel[ix.link_dof]),
            theta=read_only(theta),
            dtheta=read_only(d.qvel[ix.rotor_dof]),
            spring_torque=read_only(spring),
            base_position=frozen(d.qpos[bq : bq + 3]),
            base_quat_wxyz=frozen(d.qpos[bq + 3 : bq + 7]),
            base_linear_velocity=frozen(d.qvel[bd : bd + 3]),
            base_angular_velocity=frozen(d.qvel[bd + 3 : bd + 6]),
            qpos=frozen(d.qpos[: self._robot_nq()]),
            com=frozen(d.subtree_com[self._base]),
            com_velocity=frozen(com_vel),
            feet=feet,
            cop=read_only(cop),
            support_polygon=read_only(polygon),
            torso_tilt_rad=_tilt(d.xmat[self._torso][8]),
            foot_tilt_rad={s: self.sole_tilt(s) for s in coman.SIDES},
            kinetic_energy_j=self._robot_kinetic_energy(),
            gravity_energy_j=float(self._robot_mass * GRAVITY * d.subtree_com[self._base][2]),
            spring_energy_j=float(0.5 * spring @ (theta - q[:n_sea])),
        )

    def _robot_kinetic_energy(self) -> float:
        """MuJoCo's kinetic energy less the pendulum's (the two trees do not couple in M)."""
        kinetic = float(self.data.energy[1])
        if self._hinge_dof is not None:
            inertia = self.data.M[self.model.dof_Madr[self._hinge_dof]]
            kinetic -= 0.5 * float(inertia) * float(self.data.qvel[self._hinge_dof]) ** 2
        return kinetic

    def _robot_nq(self) -> int:
        return int(self._hinge_qpos) if self._hinge_qpos is not None else self.model.nq

    def ball(self) -> BallState:
        if self.pendulum is None:
            raise ConfigError("this world has no pendulum ball")
        res = np.zeros(6)
        mujoco.mj_objectVelocity(
            self.model, self.data, mujoco.mjtObj.mjOBJ_SITE, self._ball_site, res, 0
        )
        return BallState(
            time_s=float(self.data.time),
            position=frozen(self.data.site_xpos[self._ball_site]),
            velocity=frozen(res[3:]),
            in_contact_with_robot=self.ball_touches_robot(),
        )

    def ball_touches_robot(self) -> bool:
        """Whether a contact pairs the ball with a robot geom (one read of the contact
        list's geom pairs: indexing `data.contact[i]` costs ~2 us a contact)."""
        if self._ball_geom < 0 or self.data.ncon == 0:
            return False
        ball, robot = self._ball_geom, self._robot_geoms
        for g1, g2 in self.data.contact.geom.tolist():
            if (g1 == ball and g2 in robot) or (g2 == ball and g1 in robot):
                return True
        return False
