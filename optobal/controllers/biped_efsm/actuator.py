"""The joint torque loop between the E-FSM controller and the joints (issue 19, ours).

Paper 001 sec. VI-D-1: without epsilon "the discontinuous reference torque ... affects the
torque controller and generates torque oscillation", and the robot falls after ~1 s. Ideal
torque actuators (every run before this module) cannot show that. `TorqueLoop` stands in
for the drive: the reference is delayed by whole control periods, then passes a
second-order loop per joint,

    tau'' = omega_n^2 (tau_ref(t - delay) - tau) - 2 zeta omega_n tau',

discretised exactly for a reference held over each period (zero-order hold). Its unit
step response rises to the reference with the overshoot exp(-pi zeta / sqrt(1 - zeta^2))
(37 % at zeta = 0.3): a reference step rings at about the natural frequency.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np
from scipy.linalg import expm

from optobal.controllers.biped_efsm.state import Array
from optobal.errors import invalid


def step_overshoot(damping_ratio: float) -> float:
    """Overshoot of a second-order step response, exp(-pi zeta / sqrt(1 - zeta^2))
    (0 for zeta >= 1): the fraction by which the torque passes a stepped reference."""
    if damping_ratio >= 1.0:
        return 0.0
    return math.exp(-math.pi * damping_ratio / math.sqrt(1.0 - damping_ratio**2))


class TorqueLoop:
    """Delay, then a second-order torque loop per joint; `step(tau_ref) -> tau`.

    n_joints: joints; natural_frequency_hz > 0; damping_ratio > 0; delay_s >= 0 (rounded to
    whole periods); period_s: the control period [s]. Starts at rest with the torque
    given to `reset` (the first reference, so that the loop does not start with a step).
    """

    def __init__(
        self,
        n_joints: int,
        natural_frequency_hz: float,
        damping_ratio: float,
        delay_s: float,
        period_s: float,
    ) -> None:
        for name, value in (("natural_frequency_hz", natural_frequency_hz),
                            ("damping_ratio", damping_ratio), ("period_s", period_s)):  # fmt: skip
            if not (math.isfinite(value) and value > 0.0):
                raise invalid(name, value, "must be finite and > 0")
        if not (math.isfinite(delay_s) and delay_s >= 0.0):
            raise invalid("delay_s", delay_s, "must be finite and >= 0")
        w = 2.0 * math.pi * natural_frequency_hz
        # state (tau, tau'): x' = a x + b u, exact for u held over the period
        a = np.array([[0.0, 1.0], [-w * w, -2.0 * damping_ratio * w]])
        b = np.array([0.0, w * w])
        aug = np.zeros((3, 3))
        aug[:2, :2], aug[:2, 2] = a * period_s, b * period_s
        phi = expm(aug)
        self.a_d, self.b_d = phi[:2, :2], phi[:2, 2]  # (2, 2), (2,)
        self.delay_periods = int(round(delay_s / period_s))
        self.n = n_joints
        self.x = np.zeros((2, n_joints))
        self.queue: deque[Array] = deque()

    def reset(self, tau0: Array) -> None:
        """At rest at tau0 (n,), the delay line filled with it."""
        tau0 = np.asarray(tau0, dtype=float)
        self.x = np.vstack([tau0, np.zeros(self.n)])
        self.queue = deque([tau0.copy() for _ in range(self.delay_periods)])

    def step(self, tau_ref: Array) -> Array:
        """The joint torques (n,) over the next period for the reference of this one."""
        self.queue.append(np.asarray(tau_ref, dtype=float).copy())
        u = self.queue.popleft()
        self.x = self.a_d @ self.x + np.outer(self.b_d, u)
        return self.x[0].copy()
