"""What the E-FSM controller reads of its robot: a typed, read-only state per control
period, and the fixed facts of the world it runs in. The runner builds both from MuJoCo
(`optobal.controllers.biped_efsm.world`); the controller never sees MuJoCo objects.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


def _frozen(values) -> Array:  # noqa: ANN001 - any array-like
    out = np.array(values, dtype=float)
    out.flags.writeable = False
    return out


@dataclass(frozen=True)
class BipedState:
    """The robot at one instant: the floating base (the simulator's pose and velocity,
    standing in for the paper's IMU-based estimate) and the 12 joint encoders.

    time_s: simulation time [s]; base_position (3,) world [m]; base_quaternion (4,)
    w, x, y, z (world from base); base_linear_velocity (3,) world frame [m/s];
    base_angular_velocity (3,) base frame [rad/s]; joint_position, joint_velocity (12,)
    in `optobal.robots.biped_efsm.JOINTS` order [rad, rad/s]. Arrays are read-only copies.
    """

    time_s: float
    base_position: Array
    base_quaternion: Array
    base_linear_velocity: Array
    base_angular_velocity: Array
    joint_position: Array
    joint_velocity: Array

    def __post_init__(self) -> None:
        for name in (
            "base_position", "base_quaternion", "base_linear_velocity",
            "base_angular_velocity", "joint_position", "joint_velocity",
        ):  # fmt: skip
            object.__setattr__(self, name, _frozen(getattr(self, name)))


@dataclass(frozen=True)
class BipedSetup:
    """The world's fixed facts the controller needs: its control period [s] (one physics
    step) and each joint's torque limit [N m] (12,), `JOINTS` order."""

    control_period_s: float
    torque_limit_n_m: Array

    def __post_init__(self) -> None:
        object.__setattr__(self, "torque_limit_n_m", _frozen(self.torque_limit_n_m))
