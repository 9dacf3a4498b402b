"""The energy monitor of paper 003: V_T (eq. 8) sampled, its sign E_SGN (eq. 18), re-referenced.

V_T is evaluated for the whole robot, as the energy of the closed loop of eq. 1, 2, 5:

    H = T + U_g + sum 1/2 K (theta - q)^2 + sum 1/2 K_P (theta - theta_d)^2 - tau_hold . theta,

whose rate is -(D + K_D) dtheta^2 - link friction + external power (eq. 9): for the 3-DoF
reduction this is eq. 8 up to a constant (U_g expanded about q_d, eq. 8's linear term; a
test checks H - V_T is constant against `lyapunov.lyapunov_energy`, the reference
implementation of eq. 8). Changes of the reference or of K_P move H by definition: those
jumps, evaluated at the present state, are booked into the previous sample
(re-referencing), so E_SGN sees only the dynamics; a gain rise is also charged by eq. 10's
rate limit (`stiffness_schedule`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from optobal.balance.lyapunov import energy_sign
from optobal.sim.state import RobotState


def closed_loop_energy(
    kinetic_j: float,
    gravity_j: float,
    spring_j: float,
    theta: NDArray[np.float64],
    theta_d: NDArray[np.float64],
    k_p: NDArray[np.float64],
    tau_hold: NDArray[np.float64],
) -> float:
    """H of the module docstring [J] (eq. 8 up to a constant): the kinetic, gravity and SEA
    spring energies, plus the motor position loops' 1/2 K_P (theta - theta_d)^2, minus the
    work tau_hold . theta of the hold torques (diagonal K_P, all (n,))."""
    e = theta - theta_d
    return kinetic_j + gravity_j + spring_j + 0.5 * float(k_p @ (e * e)) - float(tau_hold @ theta)


class EnergyMonitor:
    """V_T every `period_s` and E_SGN of eq. 18 with a deadband (`energy_sign`)."""

    def __init__(self, period_s: float, deadband_j: float) -> None:
        self.period_s = period_s
        self.deadband_j = deadband_j
        self.v_t_j = 0.0  # the last sample of V_T [J]
        self.e_sgn = 0  # E_SGN of the last sample
        #: the last non-zero E_SGN (what eq. 19's gate asks); -1 (converging) before any
        self.last_e_sgn = -1
        self._v_prev: float | None = None  # the previous sample, re-referenced since [J]
        self._next_sample_s = -math.inf

    def reset(self) -> None:
        """Forget the samples: a new run."""
        self.v_t_j, self.e_sgn, self.last_e_sgn = 0.0, 0, -1
        self._v_prev = None
        self._next_sample_s = -math.inf

    @property
    def sampling(self) -> bool:
        """Whether there is a previous sample that changes of H are booked into."""
        return self._v_prev is not None

    @staticmethod
    def energy(
        state: RobotState,
        theta_d: NDArray[np.float64],
        k_p: NDArray[np.float64],
        tau_hold: NDArray[np.float64],
    ) -> float:
        """H at `state` for the reference theta_d, tau_hold and the gains K_P [J]."""
        return closed_loop_energy(
            state.kinetic_energy_j,
            state.gravity_energy_j,
            state.spring_energy_j,
            state.theta,
            theta_d,
            k_p,
            tau_hold,
        )

    def sample(
        self,
        state: RobotState,
        theta_d: NDArray[np.float64],
        k_p: NDArray[np.float64],
        tau_hold: NDArray[np.float64],
    ) -> int | None:
        """E_SGN of eq. 18 when a sample is due at `state` (0 for the first), else None."""
        t = state.time_s
        if t < self._next_sample_s:
            return None
        self._next_sample_s = t + self.period_s - 1e-9
        v = self.energy(state, theta_d, k_p, tau_hold)
        e_sgn = 0
        if self._v_prev is not None:
            e_sgn = energy_sign(v, self._v_prev, self.deadband_j)
        self._v_prev = v
        if e_sgn != 0:
            self.last_e_sgn = e_sgn
        self.v_t_j, self.e_sgn = v, e_sgn
        return e_sgn

    def rebook(self, jump_j: float) -> None:
        """The reference moved H by `jump_j` at the present state: book it into the previous
        sample, so that E_SGN does not see it."""
        if self._v_prev is not None:
            self._v_prev += jump_j

    def rebook_gains(
        self,
        theta: NDArray[np.float64],
        theta_d: NDArray[np.float64],
        k_before: NDArray[np.float64],
        k_after: NDArray[np.float64],
    ) -> None:
        """K_P changed from `k_before` to `k_after`: book the jump of H's K_P term,
        1/2 (K_P,after - K_P,before) . (theta - theta_d)^2."""
        if self._v_prev is None or (k_before == k_after).all():  # np.array_equal, same shapes
            return
        e = theta - theta_d
        self._v_prev += 0.5 * float((k_after - k_before) @ (e * e))
