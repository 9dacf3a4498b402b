"""The biped's MuJoCo world for one walk: the scene compiled for the scenario (the ball's
mass, radius, rod and direction set before compiling), the state the controller reads,
and what the runner measures (ankle F/T wrenches, the measured CoP, contact forces,
tilts). Elements are found by name (`optobal.robots.biped_efsm`), never by index.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from optobal.controllers.biped_efsm.actuator import TorqueLoop
from optobal.controllers.biped_efsm.params import BLOCK_DAMPING_N_S_M, BLOCK_STIFFNESS_N_M
from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.controllers.biped_efsm.state import Array, BipedSetup, BipedState
from optobal.controllers.biped_efsm.swing import SwingRelease, swing_release
from optobal.controllers.biped_efsm.wbc import cross3
from optobal.errors import SceneError
from optobal.robots import biped_efsm as facts
from optobal.runs.disturbance import azimuth_direction
from optobal.sim.scene import BALL_PARK_M

#: Vertical force above which a foot counts as loaded for the measured CoP [N].
CONTACT_FORCE_N = 50.0
EZ = np.array([0.0, 0.0, 1.0])


def ball_rest_distance_m(direction: Array, radius_m: float) -> float:
    """How far from the upper body's vertical axis, along the horizontal unit vector
    `direction`, a ball of `radius_m` at the CoM height touches the upper body's collision
    box [m] (its horizontal distance to the box equals the radius). Along an axis it is
    the half size plus the radius: 0.15 + 0.15 = 0.30 m ahead for the default ball."""
    a, b = facts.UPPER_BODY_HALF_DEPTH_M, facts.UPPER_BODY_HALF_WIDTH_M
    c, s = abs(float(direction[0])), abs(float(direction[1]))
    if c > 0.0 and (a + radius_m) * s <= b * c:  # it touches the face toward +-x
        return (a + radius_m) / c
    if s > 0.0 and (b + radius_m) * c <= a * s:  # the face toward +-y
        return (b + radius_m) / s
    # a vertical edge: (d c - a)^2 + (d s - b)^2 = r^2, the far root
    p = a * c + b * s
    return p + math.sqrt(p * p - (a * a + b * b - radius_m * radius_m))


def place_ball(spec: mujoco.MjSpec, scenario: WalkScenario) -> None:
    """Set the pendulum of the scene from the scenario: at rest the ball centre is at the
    standing CoM height and the ball touches the upper body on the side it comes from;
    the rod hangs `rod_length_m` from the pivot to the ball centre."""
    d = azimuth_direction(scenario.azimuth_deg)
    radius, length = scenario.ball_radius_m, scenario.rod_length_m
    rest = ball_rest_distance_m(d, radius) * d
    rest[2] = facts.STANDING_COM_HEIGHT_M
    spec.body(facts.PENDULUM_PIVOT_BODY).pos = rest + np.array([0.0, 0.0, length])
    # a positive rotation swings the ball away from the robot, toward where it comes from
    spec.joint(facts.PENDULUM_JOINT).axis = np.cross(EZ, d)
    ball = spec.geom(facts.BALL_GEOM)
    ball.pos = [0.0, 0.0, -length]
    ball.size = [radius, 0.0, 0.0]
    ball.mass = scenario.ball_mass_kg
    spec.geom(facts.ROD_GEOM).fromto = [0.0, 0.0, 0.0, 0.0, 0.0, -(length - radius)]
    spec.site(facts.BALL_SITE).pos = [0.0, 0.0, -length]


def compile_scene(scenario: WalkScenario) -> mujoco.MjModel:
    """The scenario's scene (`WalkScenario.scene`), its ball set from the scenario."""
    path = facts.SCENE_XML[scenario.scene]
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except Exception as err:  # mujoco raises ValueError with the parser's message
        raise SceneError(f"scene file {path} is not valid MJCF: {err}") from err
    if scenario.scene == "pendulum":
        for kind, name in (("body", facts.PENDULUM_PIVOT_BODY), ("joint", facts.PENDULUM_JOINT),
                           ("geom", facts.BALL_GEOM), ("geom", facts.ROD_GEOM),
                           ("site", facts.BALL_SITE)):  # fmt: skip
            if getattr(spec, kind)(name) is None:
                raise SceneError(f"scene file {path} has no {kind} named {name!r}")
        place_ball(spec, scenario)
    try:
        return spec.compile()
    except Exception as err:
        raise SceneError(f"scene file {path} does not compile: {err}") from err


def _tilt(xmat: Array) -> float:
    """Angle between a frame's z axis and the world vertical [rad] (0: level)."""
    return math.acos(float(np.clip(xmat[8], -1.0, 1.0)))


class WalkWorld:
    """The model and data of one walk, started in the home pose with the seeded joint
    perturbation (and the ball at its release angle), with every address looked up."""

    def __init__(self, scenario: WalkScenario) -> None:
        model = self.model = compile_scene(scenario)
        data = self.data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key(facts.HOME_KEY).id)
        rng = np.random.default_rng(scenario.seed)
        self.joint_q = np.array([model.joint(n).qposadr[0] for n in facts.JOINTS])
        self.joint_v = np.array([model.joint(n).dofadr[0] for n in facts.JOINTS])
        data.qpos[self.joint_q] += rng.normal(
            scale=scenario.initial_perturbation_rad, size=self.joint_q.size
        )
        self.ball_q = self.ball_v = None
        self.release_angle_rad = 0.0
        self.release: SwingRelease | None = None
        self.ball_parked = False
        if scenario.disturbance == "ball":
            j = model.joint(facts.PENDULUM_JOINT)
            self.ball_q, self.ball_v = j.qposadr[0], j.dofadr[0]
            # the realised release (jitter, catch: swing.py); the ball is released on the
            # side it comes from (a negative hinge angle)
            self.release = swing_release(scenario)
            self.release_angle_rad = self.release.angle_rad
            data.qpos[self.ball_q] = self.release_angle_rad
        mujoco.mj_forward(model, data)
        self.ub = model.body(facts.UPPER_BODY).id
        root = model.body(facts.UPPER_BODY).jntadr[0]
        self.root_q, self.root_v = model.jnt_qposadr[root], model.jnt_dofadr[root]
        self.act_ids = np.array([model.actuator(n).id for n in facts.JOINTS])
        self.sole = {s: model.site(facts.sole_site(s)).id for s in facts.SIDES}
        self.foot_geoms = {model.geom(facts.foot_geom(s)).id for s in facts.SIDES}
        self.obstacle = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, facts.OBSTACLE_GEOM)
        self.ball = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, facts.BALL_GEOM)
        self._sensor = {
            side: (
                model.sensor(facts.ankle_force_sensor(side)).adr[0],
                model.sensor(facts.ankle_torque_sensor(side)).adr[0],
                model.site(facts.ankle_site(side)).id,
                model.site(facts.sole_site(side)).id,
                model.body(facts.foot_body(side)).id,
            )
            for side in facts.SIDES
        }
        self._foot_mass = {
            side: float(model.body_subtreemass[self._sensor[side][4]]) for side in facts.SIDES
        }
        self._contact_force = np.zeros(6)
        self.torque_loop = None
        if scenario.torque_bandwidth_hz is not None:
            self.torque_loop = TorqueLoop(
                len(facts.JOINTS), scenario.torque_bandwidth_hz, scenario.torque_damping_ratio,
                scenario.torque_delay_s, float(model.opt.timestep),
            )  # fmt: skip
        self._loop_started = False
        self.applied_torque = np.zeros(len(facts.JOINTS))

    # --- what the controller reads ------------------------------------------------------
    def setup(self) -> BipedSetup:
        return BipedSetup(
            control_period_s=float(self.model.opt.timestep),
            torque_limit_n_m=self.model.actuator_forcerange[self.act_ids, 1],
        )

    def state(self) -> BipedState:
        """The robot now (MuJoCo's free joint: world position, quaternion w x y z, world
        linear velocity, body angular velocity)."""
        qpos, qvel, rq, rv = self.data.qpos, self.data.qvel, self.root_q, self.root_v
        return BipedState(
            time_s=float(self.data.time),
            base_position=qpos[rq : rq + 3],
            base_quaternion=qpos[rq + 3 : rq + 7],
            base_linear_velocity=qvel[rv : rv + 3],
            base_angular_velocity=qvel[rv + 3 : rv + 6],
            joint_position=qpos[self.joint_q],
            joint_velocity=qvel[self.joint_v],
        )

    def actuate(self, torque_n_m: Array) -> None:
        """The controller's joint torques (12,), `JOINTS` order, to the actuators: as
        they are (ideal), or through the scenario's torque loop (started at rest at the
        first reference)."""
        if self.torque_loop is not None:
            if not self._loop_started:
                self.torque_loop.reset(torque_n_m)
                self._loop_started = True
            torque_n_m = self.torque_loop.step(torque_n_m)
        self.applied_torque = np.asarray(torque_n_m, dtype=float).copy()
        self.data.ctrl[self.act_ids] = torque_n_m

    # --- disturbances ---------------------------------------------------------------
    def hold_ball(self) -> None:
        """Keep the ball at its release angle, at rest (before the onset)."""
        self.data.qpos[self.ball_q], self.data.qvel[self.ball_v] = self.release_angle_rad, 0.0

    def pendulum(self, t_s: float) -> None:
        """The ball at `t_s`: held at its release angle until the release, then parked
        far away once the protocol's catch is due (`SwingRelease`)."""
        if self.release.held(t_s):
            self.hold_ball()
        elif self.release.due_for_withdrawal(t_s) and not self.ball_parked:
            pivot = self.model.body(facts.PENDULUM_PIVOT_BODY).id
            self.model.body_pos[pivot] = BALL_PARK_M  # a fixed body: its place is the model's
            self.data.qpos[self.ball_q], self.data.qvel[self.ball_v] = 0.0, 0.0
            self.ball_parked = True

    def push_upper_body(self, force_n: Array) -> None:
        """A force (3,) [N] on the upper body's CoM, nothing else (xfrc_applied)."""
        self.data.xfrc_applied[self.ub, :] = 0.0
        self.data.xfrc_applied[self.ub, :3] = force_n

    def upper_body_com(self) -> tuple[Array, Array]:
        """The upper body's CoM position and its velocity, world (3,), (3,) [m, m/s]:
        the free joint's origin velocity plus omega x (CoM - origin)."""
        data, rv = self.data, self.root_v
        com = data.xipos[self.ub].copy()
        omega = data.xmat[self.ub].reshape(3, 3) @ data.qvel[rv + 3 : rv + 6]
        vel = data.qvel[rv : rv + 3] + cross3(omega, com - data.xpos[self.ub])
        return com, vel

    def blocking_force(self, anchor_xy: Array, fraction: float) -> Array:
        """The blocking hand's force on the upper body's CoM, world (3,) [N]: a horizontal
        spring-damper (`BLOCK_STIFFNESS_N_M`, `BLOCK_DAMPING_N_S_M`) toward `anchor_xy`,
        its gains scaled by `fraction` (the hand's profile, 0..1)."""
        com, vel = self.upper_body_com()
        force = np.zeros(3)
        force[:2] = fraction * (
            BLOCK_STIFFNESS_N_M * (anchor_xy - com[:2]) - BLOCK_DAMPING_N_S_M * vel[:2]
        )
        return force

    # --- measurements (after a physics step) -----------------------------------------
    def foot_wrenches(self) -> dict[str, Array]:
        """Ground wrench on each foot [f; n about the sole centre] (world) from its ankle
        F/T sensor: quasi-static balance of the foot below the sensor (the sensor reads the
        wrench of the ankle link on the foot, in the site frame)."""
        model, data = self.model, self.data
        out = {}
        g = -model.opt.gravity[2]
        for side, (fa, ta, site, sole, body) in self._sensor.items():
            r = data.site_xmat[site].reshape(3, 3)
            f_par = r @ data.sensordata[fa : fa + 3]
            n_par = r @ data.sensordata[ta : ta + 3]
            weight = np.array([0.0, 0.0, -self._foot_mass[side] * g])
            sole_p = data.site_xpos[sole]
            f = -f_par - weight
            n = (
                -n_par
                - cross3(data.site_xpos[site] - sole_p, f_par)
                - cross3(data.xipos[body] - sole_p, weight)
            )
            out[side] = np.concatenate([f, n])
        return out

    def measured_cop(self) -> Array:
        """The CoP of the loaded feet from the ankle F/T sensors, world xy (2,) [m]
        (nan when no foot carries `CONTACT_FORCE_N`)."""
        wr = self.foot_wrenches()
        loaded = [s for s in facts.SIDES if wr[s][2] > CONTACT_FORCE_N]
        if not loaded:
            return np.full(2, np.nan)
        f_tot = sum(wr[s][:3] for s in loaded)
        m_tot = sum(
            cross3(self.data.site_xpos[self.sole[s]], wr[s][:3]) + wr[s][3:] for s in loaded
        )
        return np.array([-m_tot[1] / f_tot[2], m_tot[0] / f_tot[2]])

    def contact_forces_n(self) -> tuple[float, float]:
        """|force| of the feet on the obstacle and of the ball on the robot [N]."""
        model, data, force = self.model, self.data, self._contact_force
        obstacle_f = ball_f = 0.0
        for i in range(data.ncon):
            con = data.contact[i]
            pair = {con.geom1, con.geom2}
            if self.obstacle >= 0 and self.obstacle in pair and pair & self.foot_geoms:
                mujoco.mj_contactForce(model, data, i, force)
                obstacle_f += float(np.linalg.norm(force[:3]))
            if self.ball >= 0 and self.ball in pair:
                mujoco.mj_contactForce(model, data, i, force)
                ball_f += float(np.linalg.norm(force[:3]))
        return obstacle_f, ball_f

    def sole_position(self, side: str) -> Array:
        return self.data.site_xpos[self.sole[side]].copy()

    def sole_tilt_rad(self, side: str) -> float:
        """Angle between a sole's normal and the world vertical [rad] (0: the foot is flat)."""
        return _tilt(self.data.site_xmat[self.sole[side]])

    def upper_body_height_m(self) -> float:
        return float(self.data.qpos[self.root_q + 2])

    def upper_body_tilt_rad(self) -> float:
        return _tilt(self.data.xmat[self.ub])

    def finite(self) -> bool:
        return bool(np.all(np.isfinite(self.data.qpos)))

    def warnings(self) -> dict[str, int]:
        """MuJoCo warnings so far: name -> count (only those that occurred)."""
        return {
            mujoco.mjtWarning(i).name: int(n) for i, n in enumerate(self.data.warning.number) if n
        }
