"""The biped's typed, read-only state: what the controller reads each tick.

`StateReader` resolves the robot's names (``optobal.robots.biped_force_distribution``)
once per model and builds a `BipedState` from MuJoCo data whose position- and velocity-
dependent quantities are current (after ``mj_step1`` or ``mj_forward``). The force/torque
sensors are read as last computed: one physics step old after ``mj_step1``, like a
sampled sensor. Every array is a copy marked read-only.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from optobal.robots import biped_force_distribution as facts


def _frozen(values: np.ndarray) -> np.ndarray:
    out = np.array(values, dtype=float)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class FootReading:
    """One foot: its sole, its ankle force/torque sensor and its sole-site Jacobian."""

    sole_m: np.ndarray  # (3,) sole centre, world [m]
    ankle_force_n: np.ndarray  # (3,) sensor force, in the sensor site's frame [N]
    ankle_torque_n_m: np.ndarray  # (3,) sensor torque, site frame [N m]
    ankle_rotation: np.ndarray  # (3, 3) sensor site orientation in the world
    ankle_m: np.ndarray  # (3,) sensor site position, world [m]
    foot_com_m: np.ndarray  # (3,) CoM of the body below the sensor, world [m]
    jacobian: np.ndarray  # (6, nv) sole-site Jacobian [translation; rotation]


@dataclass(frozen=True, eq=False)
class BipedState:
    """The robot at `time_s` (world frame, SI units); feet in `facts.FEET` order."""

    time_s: float
    qpos: np.ndarray  # (nq,) MuJoCo positions (free joint first)
    qvel: np.ndarray  # (nv,)
    com_m: np.ndarray  # (3,) centre of mass (the trunk's subtree), world [m]
    com_velocity_m_s: np.ndarray  # (3,) [m/s]
    imu_quat: np.ndarray  # (4,) trunk attitude, w x y z (imu_quat sensor)
    imu_gyro_rad_s: np.ndarray  # (3,) body rate in the IMU frame (imu_gyro sensor)
    imu_rotation: np.ndarray  # (3, 3) IMU site orientation in the world
    bias_force: np.ndarray  # (nv,) gravity + Coriolis generalised force (qfrc_bias)
    feet: tuple[FootReading, ...]

    @property
    def support_origin_m(self) -> np.ndarray:
        """Origin of the support frame: the midpoint of the two sole centres [m]."""
        return 0.5 * (self.feet[0].sole_m + self.feet[1].sole_m)

    @property
    def body_rate_rad_s(self) -> np.ndarray:
        """Body angular velocity in world axes [rad/s]."""
        return self.imu_rotation @ self.imu_gyro_rad_s


class StateReader:
    """Builds `BipedState` from MuJoCo data of one compiled model of the biped."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.trunk = model.body(facts.TRUNK_BODY).id
        self.soles = [model.site(facts.sole_site(s)).id for s in facts.FEET]
        self.ankles = [model.site(facts.ankle_site(s)).id for s in facts.FEET]
        self.foot_bodies = [model.body(facts.foot_body(s)).id for s in facts.FEET]
        self.force_adr = [int(model.sensor(facts.ankle_force_sensor(s)).adr[0]) for s in facts.FEET]
        self.torque_adr = [
            int(model.sensor(facts.ankle_torque_sensor(s)).adr[0]) for s in facts.FEET
        ]
        self.quat_adr = int(model.sensor(facts.IMU_QUAT_SENSOR).adr[0])
        self.gyro_adr = int(model.sensor(facts.IMU_GYRO_SENSOR).adr[0])
        self.imu_site = int(model.sensor(facts.IMU_GYRO_SENSOR).objid[0])
        self._jac_com = np.zeros((3, model.nv))
        self._jacp = np.zeros((3, model.nv))
        self._jacr = np.zeros((3, model.nv))

    def _foot(self, data: mujoco.MjData, i: int) -> FootReading:
        mujoco.mj_jacSite(self.model, data, self._jacp, self._jacr, self.soles[i])
        fa, ta, site = self.force_adr[i], self.torque_adr[i], self.ankles[i]
        return FootReading(
            sole_m=_frozen(data.site_xpos[self.soles[i]]),
            ankle_force_n=_frozen(data.sensordata[fa : fa + 3]),
            ankle_torque_n_m=_frozen(data.sensordata[ta : ta + 3]),
            ankle_rotation=_frozen(data.site_xmat[site].reshape(3, 3)),
            ankle_m=_frozen(data.site_xpos[site]),
            foot_com_m=_frozen(data.xipos[self.foot_bodies[i]]),
            jacobian=_frozen(np.vstack([self._jacp, self._jacr])),
        )

    def read(self, data: mujoco.MjData) -> BipedState:
        """The state in `data` now."""
        mujoco.mj_jacSubtreeCom(self.model, data, self._jac_com, self.trunk)
        return BipedState(
            time_s=float(data.time),
            qpos=_frozen(data.qpos),
            qvel=_frozen(data.qvel),
            com_m=_frozen(data.subtree_com[self.trunk]),
            com_velocity_m_s=_frozen(self._jac_com @ data.qvel),
            imu_quat=_frozen(data.sensordata[self.quat_adr : self.quat_adr + 4]),
            imu_gyro_rad_s=_frozen(data.sensordata[self.gyro_adr : self.gyro_adr + 3]),
            imu_rotation=_frozen(data.site_xmat[self.imu_site].reshape(3, 3)),
            bias_force=_frozen(data.qfrc_bias),
            feet=tuple(self._foot(data, i) for i in range(len(facts.FEET))),
        )
