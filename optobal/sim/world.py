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
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim import scene as pendulum_scene
from optobal.sim.state import BallState, FootWrench, RobotState, frozen, read_only

#: A foot carries load when its vertical ground reaction exceeds this [N]: 1.6 % of the
#: robot's weight, above the sensors' noise floor on the real robot (a few N).
CONTACT_FORCE_N = 5.0


def cross3(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """a x b for 3-vectors (np.cross costs ~10x more for single vectors)."""
    return np.array(_cross3(a, b))


def _cross3(a, b) -> list[float]:
    """a x b of two 3-sequences (Python floats in, Python floats out: `state` does its
    3-vector arithmetic on floats, ~5x faster than on NumPy arrays, same IEEE results)."""
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _min_nan(values: list[float]) -> float:
    """min(values), NaN if any is NaN (as ndarray.min, which Python's min is not)."""
    total = sum(values)  # NaN if an entry is NaN (or inf meets -inf: then look at them)
    if total != total and any(v != v for v in values):
        return math.nan
    return min(values)


_CORNER_SIGNS = np.array([[sx, sy, -1.0] for sx in (-1.0, 1.0) for sy in (-1.0, 1.0)])  # (4, 3)


def _tilt(cos_angle: float) -> float:
    """Angle [rad] of a body axis from vertical, from the z entry of that axis (math.acos
    costs a tenth of np.arccos on a scalar)."""
    return math.acos(max(-1.0, min(1.0, float(cos_angle))))


def convex_hull(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Counter-clockwise convex hull (k, 2) of 2D points (Andrew's monotone chain)."""
    arr = np.asarray(points, dtype=np.float64)
    return _hull(list(map(tuple, arr.tolist())))  # Python floats: ~5x faster than NumPy rows


def _hull(points: list[tuple[float, float]]) -> NDArray[np.float64]:
    """`convex_hull` of (x, y) tuples of Python floats."""
    pts = sorted(points)
    if len(pts) <= 2:
        return np.array(pts)
    lower, upper = _hull_chain(pts), _hull_chain(reversed(pts))
    return np.array(lower[:-1] + upper[:-1])


def _hull_chain(points) -> list:
    """One half of the monotone chain: drop each point that does not turn left."""
    out: list = []
    for p in points:
        while len(out) >= 2:
            o, a = out[-2], out[-1]
            # cross(o, a, p) = (a - o) x (p - o) written out: a call per test costs more
            if (a[0] - o[0]) * (p[1] - o[1]) - (a[1] - o[1]) * (p[0] - o[0]) <= 0:
                out.pop()
            else:
                break
        out.append(p)
    return out


def cop_on_plane(force: NDArray, moment: NDArray, point: NDArray, plane_z: float) -> NDArray:
    """Centre of pressure on the plane z = plane_z of the wrench (force, moment about point).

    A force f applied at p on the plane has moment (p - a) x f about a; solving for p with
    h = a_z - plane_z: p_x = a_x + (-n_y - h f_x) / f_z, p_y = a_y + (n_x - h f_y) / f_z.
    """
    return np.array(_cop_on_plane(force, moment, point, plane_z))


def _cop_on_plane(force, moment, point, plane_z: float) -> list[float]:
    """`cop_on_plane` on 3-sequences, as a list (Python floats from `state`)."""
    fz = force[2]
    if abs(fz) < 1e-9:
        return [math.nan, math.nan, math.nan]
    h = point[2] - plane_z
    return [
        point[0] + (-moment[1] - h * force[0]) / fz,
        point[1] + (moment[0] - h * force[1]) / fz,
        plane_z,
    ]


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


def _as_slice(index: NDArray[np.int64]) -> slice | NDArray[np.int64]:
    """`index` as an equivalent slice when it is an increasing arithmetic run, else itself:
    a slice copy (or write) costs a third of a fancy-index one on the per-step path."""
    if len(index) >= 2:
        step = int(index[1] - index[0])
        if step > 0 and np.array_equal(np.diff(index), np.full(len(index) - 1, step)):
            return slice(int(index[0]), int(index[-1]) + 1, step)
    return index


class World:
    """One pendulum-impact world (or the robot alone when `pendulum` is None)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        pendulum: pendulum_scene.PendulumGeometry | None = None,
        stance: str = coman.DEFAULT_STANCE,
    ) -> None:
        if stance not in coman.STANCE_KEYS:
            raise ConfigError(
                f"stance={stance!r}: allowed values are {', '.join(coman.STANCE_KEYS)}"
            )
        self.stance = stance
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
        self._feet = {side: self._foot_readers(side) for side in coman.SIDES}
        self._foot_list = [self._feet[side] for side in coman.SIDES]
        self._torso_z = self.data.xmat[self._torso][8:9]
        self._com = self.data.subtree_com[self._base]
        self._com_velocity = self.data.subtree_linvel[self._base]
        self._robot_geoms = {
            g for g in range(model.ngeom) if self._is_robot_body(int(model.geom_bodyid[g]))
        }
        self.servo_home = np.zeros(len(coman.SERVO_JOINTS))
        self._pendulum_readers(pendulum)
        self._state_gathers()
        self._gravity_weight = self._robot_mass * GRAVITY_M_S2  # M g [N]
        self.ball_held = False
        self.reset()

    def _foot_readers(self, side: str) -> dict:
        """Ids, the foot's weight, and views of the MjData rows `state` reads each tick
        for one foot (MuJoCo allocates MjData's buffers once, so the views stay valid;
        re-indexing MjData costs more than the read)."""
        model = self.model
        body = model.body(coman.FOOT_BODY[side]).id
        f = dict(
            body=body,
            weight=np.array([0.0, 0.0, -GRAVITY_M_S2 * float(model.body_mass[body])]),
            site=model.site(coman.ANKLE_FT_SITE[side]).id,
            force_adr=model.sensor_adr[model.sensor(coman.ANKLE_FORCE_SENSOR[side]).id],
            torque_adr=model.sensor_adr[model.sensor(coman.ANKLE_TORQUE_SENSOR[side]).id],
            sole=model.geom(coman.SOLE_GEOM[side]).id,
        )
        f["weight_xyz"] = f["weight"].tolist()
        # sole corners about the sole centre, sole frame: the sole's size is fixed
        f["corner_offsets"] = _CORNER_SIGNS * model.geom_size[f["sole"]]
        d, fa, ta = self.data, int(f["force_adr"]), int(f["torque_adr"])
        f["site_rot"] = d.site_xmat[f["site"]].reshape(3, 3)
        f["force_sensor"] = d.sensordata[fa : fa + 3]
        f["torque_sensor"] = d.sensordata[ta : ta + 3]
        f["ankle_pos"] = d.site_xpos[f["site"]]
        f["foot_com"] = d.xipos[body]
        f["sole_pos"] = d.geom_xpos[f["sole"]]
        f["sole_rot_t"] = d.geom_xmat[f["sole"]].reshape(3, 3).T
        f["sole_normal_z"] = d.geom_xmat[f["sole"]][8:9]
        return f

    def _pendulum_readers(self, pendulum) -> None:
        """Hinge and ball addresses of the pendulum (none without one)."""
        model = self.model
        self._hinge_qpos = self._hinge_dof = None
        self._ball_geom = self._ball_site = -1
        if pendulum is not None:
            hinge = model.joint(pendulum_scene.PENDULUM_HINGE)
            self._hinge_qpos, self._hinge_dof = hinge.qposadr[0], hinge.dofadr[0]
            self._ball_geom = model.geom(pendulum_scene.BALL_GEOM).id
            self._ball_site = model.site(pendulum_scene.BALL_SITE).id
            self._hinge_madr = int(model.dof_Madr[self._hinge_dof])
            self._ball_position = self.data.site_xpos[self._ball_site]  # a view

    def _state_gathers(self) -> None:
        """Slices and gather indices with which `state` copies qpos and qvel at once."""
        ix = self._ix
        self._rotor_qpos = _as_slice(ix.rotor_qpos)
        self._rotor_dof = _as_slice(ix.rotor_dof)
        self._sea_ctrl = _as_slice(ix.sea_actuators)
        # `state` copies qpos and qvel with one gather each: [link q, rotor theta, robot
        # qpos] and [link dq, rotor dtheta, base velocity]; its arrays are views of these
        n_link, n_sea = len(ix.link_qpos), len(ix.rotor_qpos)
        self._pos_gather = np.concatenate(
            [ix.link_qpos, ix.rotor_qpos, np.arange(self._robot_nq())]
        ).astype(np.intp)
        bd = int(self._base_joint_dof)
        self._vel_gather = np.concatenate(
            [ix.link_dof, ix.rotor_dof, np.arange(bd, bd + 6)]
        ).astype(np.intp)
        self._n_link, self._n_sea = n_link, n_sea

    @classmethod
    def pendulum_impact(
        cls,
        config: pendulum_scene.PendulumConfig,
        scene_xml=coman.SCENE_PENDULUM_XML,
        stance: str = coman.DEFAULT_STANCE,
    ) -> World:
        """The pendulum scene of `config` with the robot standing in `stance`."""
        model, geometry = pendulum_scene.build_pendulum_model(config, scene_xml, stance)
        return cls(model, geometry, stance)

    def _is_robot_body(self, body: int) -> bool:
        while body > 0:
            if body == self._base:
                return True
            body = int(self.model.body_parentid[body])
        return False

    # --- lifecycle -------------------------------------------------------------------
    def reset(self, spring_preload: NDArray[np.float64] | None = None) -> None:
        """Reset to the stance's keyframe; the ball held at its release angle.

        spring_preload: (12,) link torques [N m] the SEA springs should carry at rest;
        rotors start at theta = q + tau / K so the robot does not sag at t = 0.
        """
        key = self.model.key(coman.STANCE_KEYS[self.stance]).id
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
        """(theta, dtheta) of the 12 SEA rotors (copies): all the SEA law needs each step."""
        return self.data.qpos[self._rotor_qpos].copy(), self.data.qvel[self._rotor_dof].copy()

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
        self.data.ctrl[self._sea_ctrl] = motor_torque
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
        if not any(numbers.tolist()):  # a list of 7 ints: a third of ndarray.any
            return {}
        return {mujoco.mjtWarning(i).name: int(n) for i, n in enumerate(numbers) if n > 0}

    def is_finite(self) -> bool:
        # ndarray.all costs half of np.all's dispatch
        return bool(np.isfinite(self.data.qpos).all() and np.isfinite(self.data.qvel).all())

    # --- reading ---------------------------------------------------------------------
    def _read_foot(self, f: dict) -> tuple[FootWrench, list, list, list, list, float, float]:
        """(wrench, force, moment about the ankle, ankle, sole corners (4, 3), lowest corner
        height, sole tilt) of one foot; the vectors as Python floats for `state`'s sums."""
        # the corners' NumPy (BLAS) product as always: a Python sum would round apart
        corners = (f["sole_pos"] + f["corner_offsets"] @ f["sole_rot_t"]).tolist()
        sole_z = _min_nan([c[2] for c in corners])
        rot = f["site_rot"]
        # MuJoCo's force/torque sensors report the wrench the child (foot) exerts on its
        # parent, in the site frame; the parent's wrench on the foot is its negative. The
        # rotations stay NumPy products too; the rest is 3-vector arithmetic on Python
        # floats (~5x faster than on arrays, the same IEEE operations).
        f_parent = (rot @ f["force_sensor"]).tolist()
        n_parent = (rot @ f["torque_sensor"]).tolist()
        ankle = f["ankle_pos"].tolist()
        com = f["foot_com"].tolist()
        w = f["weight_xyz"]  # (0, 0, -m g) of the foot
        lever = [com[0] - ankle[0], com[1] - ankle[1], com[2] - ankle[2]]
        # Static balance of the foot: ground + parent + weight = 0 (foot accelerations are
        # negligible while it stands).
        force = [-f_parent[0] - w[0], -f_parent[1] - w[1], -f_parent[2] - w[2]]
        c = _cross3(lever, w)
        moment = [-n_parent[0] - c[0], -n_parent[1] - c[1], -n_parent[2] - c[2]]
        in_contact = bool(force[2] > CONTACT_FORCE_N)
        cop = _cop_on_plane(force, moment, ankle, sole_z) if in_contact else [math.nan] * 3
        # one read-only array for the four vectors, the wrench's fields are views of it
        packed = np.array(force + moment + ankle + cop)
        packed.setflags(write=False)
        wrench = FootWrench(
            force=packed[0:3],
            moment_about_ankle=packed[3:6],
            ankle=packed[6:9],
            cop=packed[9:12],
            in_contact=in_contact,
        )
        return wrench, force, moment, ankle, corners, sole_z, _tilt(f["sole_normal_z"][0])

    def sole_tilt(self, side: str) -> float:
        return _tilt(self._feet[side]["sole_normal_z"][0])

    def state(self) -> RobotState:
        d = self.data
        n_link, n_sea = self._n_link, self._n_sea
        # one gather copy of qpos and one of qvel, read-only; the joint arrays are views
        pos = d.qpos[self._pos_gather]
        pos.setflags(write=False)
        vel = d.qvel[self._vel_gather]
        vel.setflags(write=False)
        q, theta, qpos = pos[:n_link], pos[n_link : n_link + n_sea], pos[n_link + n_sea :]
        dq, dtheta, base_vel = vel[:n_link], vel[n_link : n_link + n_sea], vel[n_link + n_sea :]
        feet = {}
        tilt = {}
        sole_z = []
        loaded_xy: list[tuple[float, float]] = []
        # total wrench about the origin: sum of force and of moment + ankle x force, added
        # up from 0 foot by foot as the np.zeros(3) accumulators did
        fx = fy = fz = nx = ny = nz = 0.0
        for side, f in zip(coman.SIDES, self._foot_list, strict=True):
            fw, force, moment, ankle, corners, z, tilt[side] = self._read_foot(f)
            feet[side] = fw
            sole_z.append(z)
            if fw.in_contact:
                loaded_xy.extend([(c[0], c[1]) for c in corners])
            c = _cross3(ankle, force)
            fx, fy, fz = fx + force[0], fy + force[1], fz + force[2]
            nx, ny, nz = nx + (moment[0] + c[0]), ny + (moment[1] + c[1]), nz + (moment[2] + c[2])
        ground_z = min(sole_z)
        cop = (
            _cop_on_plane((fx, fy, fz), (nx, ny, nz), (0.0, 0.0, 0.0), ground_z)
            if fz > CONTACT_FORCE_N
            else [math.nan] * 3
        )
        polygon = _hull(loaded_xy) if loaded_xy else np.zeros((0, 2))
        mujoco.mj_subtreeVel(self.model, d)  # subtree_linvel is not computed by mj_step
        com = self._com
        bq = int(self._base_joint_qpos)
        stretch = theta - q[:n_sea]
        spring = self._ix.stiffness * stretch
        return RobotState(
            time_s=float(d.time),
            q=q,
            dq=dq,
            theta=theta,
            dtheta=dtheta,
            spring_torque=read_only(spring),
            base_position=qpos[bq : bq + 3],
            base_quat_wxyz=qpos[bq + 3 : bq + 7],
            base_linear_velocity=base_vel[:3],
            base_angular_velocity=base_vel[3:],
            qpos=qpos,
            com=frozen(com),
            com_velocity=frozen(self._com_velocity),
            feet=feet,
            cop=read_only(np.array(cop)),
            support_polygon=read_only(polygon),
            torso_tilt_rad=_tilt(self._torso_z[0]),
            foot_tilt_rad=tilt,
            kinetic_energy_j=self._robot_kinetic_energy(),
            gravity_energy_j=float(self._gravity_weight * com[2]),
            spring_energy_j=float(0.5 * spring @ stretch),
        )

    def _robot_kinetic_energy(self) -> float:
        """MuJoCo's kinetic energy less the pendulum's (the two trees do not couple in M)."""
        kinetic = float(self.data.energy[1])
        if self._hinge_dof is not None:
            inertia = self.data.M[self._hinge_madr]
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
            position=read_only(self._ball_position.copy()),
            velocity=read_only(res[3:].copy()),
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
