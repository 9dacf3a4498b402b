"""SEA joint control with gravity compensation (paper 003 eq. 1, 2, 5).

    tau_m = K_P (S_m q_d - theta) - K_D dtheta + u_gc                      (eq. 5)

For the leg SEAs S_m is the identity (one motor per joint). u_gc holds the robot at
q_d: with link torque tau_g(q_d) needed in double support, the springs must carry
K (theta_d - q_d) = tau_g, i.e. theta_d = q_d + K^-1 tau_g, and the motor must
supply tau_g at theta_d; so u_gc = tau_g + K_P K^-1 tau_g = (I + K_P K^-1) tau_g(q_d)
(gravity compensation on the motor side, the reference [15] of paper 003:
Albu-Schaeffer, Ott, Hirzinger). Then q = q_d, theta = theta_d is an equilibrium of
eq. 1-2 for any K_P, K_D; its stability needs lambda_m(T_D) >= alpha (eq. 7).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from optobal.errors import ConfigError


@dataclass(frozen=True, eq=False)
class JointReference:
    """What a balance controller asks of the 12 leg SEAs (SEA_JOINTS order).

    q_d: (12,) link reference [rad]; k_p: (12,) motor stiffness [N m/rad];
    k_d: (12,) motor damping [N m s/rad]; tau_hold: (12,) link torques [N m] that hold
    the robot at q_d in double support (contact-consistent gravity, from the model).
    Immutable by contract: make a new reference instead of writing into its arrays
    (`SEAController` computes u_gc once per reference object).
    """

    q_d: NDArray[np.float64]
    k_p: NDArray[np.float64]
    k_d: NDArray[np.float64]
    tau_hold: NDArray[np.float64]

    def __post_init__(self) -> None:
        n = len(self.q_d)
        for name in ("k_p", "k_d", "tau_hold"):
            value = np.asarray(getattr(self, name))
            if value.shape != (n,):
                raise ConfigError(f"JointReference.{name} has shape {value.shape}: expected ({n},)")
        # ndarray.any: half the cost of np.any's dispatch
        if (np.asarray(self.k_p) < 0).any() or (np.asarray(self.k_d) < 0).any():
            raise ConfigError("JointReference.k_p and k_d must be >= 0 (positive semi-definite)")


def gravity_feedforward(
    tau_hold: NDArray[np.float64], k_p: NDArray[np.float64], k_spring: NDArray[np.float64]
) -> NDArray[np.float64]:
    """u_gc = (I + K_P K^-1) tau_hold (eq. 5, motor-side gravity compensation) [N m]."""
    return (1.0 + k_p / k_spring) * tau_hold


def sea_motor_torque(
    ref: JointReference,
    theta: NDArray[np.float64],
    dtheta: NDArray[np.float64],
    k_spring: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Motor torques tau_m (12,) of eq. 5 before saturation [N m]."""
    u_gc = gravity_feedforward(ref.tau_hold, ref.k_p, k_spring)
    return ref.k_p * (ref.q_d - theta) - ref.k_d * dtheta + u_gc


def spring_equilibrium_theta(
    q_d: NDArray[np.float64], tau_hold: NDArray[np.float64], k_spring: NDArray[np.float64]
) -> NDArray[np.float64]:
    """theta_d = q_d + K^-1 tau_hold: the rotor positions at which the springs hold q_d."""
    return q_d + tau_hold / k_spring


class SEAController:
    """Eq. 5 with the actuators' torque saturation; counts saturated steps."""

    def __init__(self, k_spring: NDArray[np.float64], tau_max: NDArray[np.float64]) -> None:
        self.k_spring = np.asarray(k_spring, dtype=np.float64)
        self.tau_max = np.asarray(tau_max, dtype=np.float64)
        if np.any(self.k_spring <= 0) or np.any(self.tau_max <= 0):
            raise ConfigError("SEAController: spring stiffness and torque limits must be > 0")
        self._tau_min = -self.tau_max
        self.saturated_steps = 0
        self._ref: JointReference | None = None
        self._u_gc = np.zeros_like(self.k_spring)
        self._tau = np.zeros_like(self.k_spring)  # scratch buffers of `command`
        self._damp = np.zeros_like(self.k_spring)

    def command(
        self, ref: JointReference, theta: NDArray[np.float64], dtheta: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Eq. 5 clipped to +-tau_max. Runs every physics step on a reference that changes
        every few steps: u_gc is computed once per reference (the same arithmetic as
        `sea_motor_torque`, so the torques are identical to the last bit)."""
        if ref is not self._ref:
            self._ref = ref
            self._u_gc = gravity_feedforward(ref.tau_hold, ref.k_p, self.k_spring)
        # tau = K_P (q_d - theta) - K_D dtheta + u_gc, the same operations in the same order,
        # in two scratch buffers (a fresh array per operation costs more than the arithmetic)
        tau, damp = self._tau, self._damp
        np.subtract(ref.q_d, theta, out=tau)
        np.multiply(ref.k_p, tau, out=tau)
        np.multiply(ref.k_d, dtheta, out=damp)
        np.subtract(tau, damp, out=tau)
        np.add(tau, self._u_gc, out=tau)
        clipped = np.maximum(tau, self._tau_min)  # a fresh array: the caller may keep it
        np.minimum(clipped, self.tau_max, out=clipped)
        if np.count_nonzero(clipped != tau):  # any(): count_nonzero costs half as much
            self.saturated_steps += 1
        return clipped
