"""Typed, read-only snapshots of the simulated robot and ball."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


def frozen(array: NDArray) -> NDArray:
    """A read-only copy of `array`."""
    out = np.array(array, dtype=np.float64, copy=True)
    out.setflags(write=False)
    return out


def read_only(array: NDArray) -> NDArray:
    """`array` itself, made read-only: for arrays the caller has just created (a copy
    saved); views into the simulator's buffers need `frozen`."""
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class FootWrench:
    """Ground reaction on one foot, from its ankle force/torque sensor (world frame).

    force: (3,) [N]; moment_about_ankle: (3,) [N m] about the ankle sensor point;
    ankle: (3,) sensor point [m]; cop: (3,) centre of pressure on the sole plane [m]
    (NaN when unloaded); in_contact: vertical force above the contact threshold.
    """

    force: NDArray[np.float64]
    moment_about_ankle: NDArray[np.float64]
    ankle: NDArray[np.float64]
    cop: NDArray[np.float64]
    in_contact: bool


@dataclass(frozen=True, eq=False)
class RobotState:
    """What the robot's sensors and the simulator's exact state say at time `time_s`.

    Joint arrays follow `optobal.robots.coman.LINK_JOINTS` (q, dq: 25 link joints) and
    `SEA_JOINTS` (theta, dtheta: 12 rotors). Positions in metres / radians, world frame.
    """

    time_s: float
    q: NDArray[np.float64]  # (25,) link joint positions [rad]
    dq: NDArray[np.float64]  # (25,) [rad/s]
    theta: NDArray[np.float64]  # (12,) SEA rotor positions [rad]
    dtheta: NDArray[np.float64]  # (12,) [rad/s]
    spring_torque: NDArray[np.float64]  # (12,) K (theta - q) on the SEA link joints [N m]
    base_position: NDArray[np.float64]  # (3,) pelvis origin, world [m]
    base_quat_wxyz: NDArray[np.float64]  # (4,) pelvis orientation
    base_linear_velocity: NDArray[np.float64]  # (3,) world frame [m/s]
    base_angular_velocity: NDArray[np.float64]  # (3,) pelvis frame [rad/s]
    qpos: NDArray[np.float64]  # (nq,) the MuJoCo qpos of the robot (free joint + joints)
    com: NDArray[np.float64]  # (3,) centre of mass, world [m]
    com_velocity: NDArray[np.float64]  # (3,) [m/s]
    feet: dict[str, FootWrench]  # by side "r", "l"
    cop: NDArray[np.float64]  # (3,) combined centre of pressure on the ground [m]
    support_polygon: NDArray[np.float64]  # (k, 2) convex hull of loaded soles, CCW [m]
    torso_tilt_rad: float  # angle of the torso's z axis from vertical
    foot_tilt_rad: dict[str, float]  # angle of each sole's normal from vertical
    kinetic_energy_j: float  # kinetic energy of the robot (rotors included) [J]
    gravity_energy_j: float  # M g z_CoM [J]
    spring_energy_j: float  # sum 1/2 K (theta - q)^2 of the SEA springs [J]


@dataclass(frozen=True, eq=False)
class BallState:
    """Ground truth of the pendulum ball (for scoring perception, never as its input)."""

    time_s: float
    position: NDArray[np.float64]  # (3,) centre, world [m]
    velocity: NDArray[np.float64]  # (3,) [m/s]
    in_contact_with_robot: bool
