"""Fixed-gain baselines of paper 003 (Fig. 6-7): constant gains, constant reference.

The reference is the home posture the robot stands in; gravity is compensated at it
(eq. 5). Gains are stated per joint as motor stiffness K_P and derived damping.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from optobal.control.base import BalanceController, hold_torque
from optobal.control.sea import JointReference
from optobal.model import RobotModel
from optobal.robots import coman
from optobal.sim.state import RobotState

#: Motor stiffness of the fixed-high controller [N m/rad]: a stiff motor position loop,
#: 2.5x the sagittal spring, so the joint stiffness approaches K (395 -> 283 in series).
K_P_HIGH = 1000.0
#: Motor stiffness of the fixed-low controller [N m/rad]: the series joint stiffness at
#: each ankle, K K_P / (K + K_P) = 133 N m/rad, keeps ~1.6x the gravity stiffness the
#: ankle must beat standing (m g z_CoM / 2 = 31.2 * 9.81 * 0.54 / 2 = 83 N m/rad).
K_P_LOW = 200.0
#: Damping ratio of the rotor mode (J theta'' = -(K_P + K) theta - K_D theta').
DAMPING_RATIO = 0.7


def rotor_damping(k_p: NDArray[np.float64], k_spring: NDArray[np.float64], zeta: float) -> NDArray:
    """K_D = 2 zeta sqrt(J (K_P + K)) [N m s/rad]: damps the rotor against both springs."""
    return 2.0 * zeta * np.sqrt(coman.ROTOR_INERTIA * (k_p + k_spring))


class FixedGainController(BalanceController):
    def __init__(self, name: str, k_p: float) -> None:
        if not (math.isfinite(k_p) and k_p > 0):
            raise ValueError(f"k_p={k_p!r}: must be finite and > 0 [N m/rad]")
        self.name = name
        self.k_p_value = k_p
        self._ref: JointReference | None = None

    def reset(self, state: RobotState, model: RobotModel) -> NDArray[np.float64]:
        k_spring = np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS])
        k_p = np.full(len(coman.SEA_JOINTS), self.k_p_value)
        tau_hold = hold_torque(model, state)
        self._ref = JointReference(
            q_d=np.array(state.q[: len(coman.SEA_JOINTS)]),
            k_p=k_p,
            k_d=rotor_damping(k_p, k_spring, DAMPING_RATIO),
            tau_hold=tau_hold,
        )
        return tau_hold

    def step(self, state: RobotState) -> JointReference:
        assert self._ref is not None, "reset() first"
        return self._ref

    def telemetry(self) -> dict[str, float]:
        return {"k_p_mean": self.k_p_value}


def fixed_high() -> FixedGainController:
    return FixedGainController("fixed-high", K_P_HIGH)


def fixed_low() -> FixedGainController:
    return FixedGainController("fixed-low", K_P_LOW)
