"""What the paper-000 controller reads of the robot: a typed, read-only state per tick.

`StateReader` resolves the MJCF names of `optobal.robots.quadruped_decoupling` once and
`read(data)` copies, from MuJoCo's data after the position and velocity stage, exactly
the numbers the controller uses: trunk position, orientation and linear velocity, the
IMU's quaternion and gyro, the twelve joint angles and speeds. The controller never
sees MuJoCo objects.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from optobal.robots import quadruped_decoupling as facts
from optobal.sim.state import frozen

LEGS = range(4)


@dataclass(frozen=True, eq=False)
class TrotState:
    """The robot at one control tick (world frame, SI units); every array read-only.

    time_s: simulation time [s].
    trunk_position_m: (3,) trunk CoM (the paper's CoM: its rigid-body model).
    trunk_rotation: (3, 3) trunk orientation, body to world.
    trunk_velocity_m_s: (3,) world-frame linear velocity of the trunk (free joint).
    imu_quat_wxyz: (4,) the IMU's orientation quaternion.
    imu_gyro_rad_s: (3,) the IMU's angular velocity, trunk axes.
    joint_angles_rad: (4, 3) per paper leg (lf, rf, rh, lh): hip roll, hip pitch, knee.
    joint_velocities_rad_s: (4, 3) the same joints' speeds.
    """

    time_s: float
    trunk_position_m: np.ndarray
    trunk_rotation: np.ndarray
    trunk_velocity_m_s: np.ndarray
    imu_quat_wxyz: np.ndarray
    imu_gyro_rad_s: np.ndarray
    joint_angles_rad: np.ndarray
    joint_velocities_rad_s: np.ndarray


class StateReader:
    """Reads `TrotState` from a model of the robot (any scene that includes robot.xml).

    Raises:
        KeyError: the model lacks one of the named elements.
    """

    def __init__(self, model: mujoco.MjModel) -> None:
        self.trunk = int(model.body(facts.TRUNK_BODY).id)
        self._quat = int(model.sensor(facts.IMU_QUAT_SENSOR).adr[0])
        self._gyro = int(model.sensor(facts.IMU_GYRO_SENSOR).adr[0])
        self._root = int(model.joint(facts.ROOT_JOINT).dofadr[0])
        names = [[facts.joint_name(leg, r) for r in facts.JOINT_ROLES] for leg in LEGS]
        #: (4, 3) qpos / qvel addresses and actuator ids of the leg joints, paper order.
        self.qadr = np.array([[model.joint(n).qposadr[0] for n in row] for row in names])
        self.dadr = np.array([[model.joint(n).dofadr[0] for n in row] for row in names])
        self.actuators = np.array([[model.actuator(n).id for n in row] for row in names])

    def read(self, data: mujoco.MjData) -> TrotState:
        """The state in `data` (kinematics and sensors current: after mj_step1 or
        mj_forward)."""
        return TrotState(
            time_s=float(data.time),
            trunk_position_m=frozen(data.xpos[self.trunk]),
            trunk_rotation=frozen(data.xmat[self.trunk].reshape(3, 3)),
            trunk_velocity_m_s=frozen(data.qvel[self._root : self._root + 3]),
            imu_quat_wxyz=frozen(data.sensordata[self._quat : self._quat + 4]),
            imu_gyro_rad_s=frozen(data.sensordata[self._gyro : self._gyro + 3]),
            joint_angles_rad=frozen(data.qpos[self.qadr]),
            joint_velocities_rad_s=frozen(data.qvel[self.dadr]),
        )

    def home_joint_angles(self, model: mujoco.MjModel) -> np.ndarray:
        """(4, 3) joint angles of the `home` keyframe (the balanced posture, eq. 1).

        Raises:
            ValueError: the model has no such keyframe.
        """
        try:
            key = model.key(facts.HOME_KEY)
        except KeyError as err:
            raise ValueError(f"model has no keyframe named {facts.HOME_KEY!r}") from err
        return frozen(key.qpos[self.qadr])
