"""Small analytic models the balance tests check the paper-003 functions against."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

G = 9.81  # [m/s^2]; any positive value works for these identities


@dataclass(frozen=True)
class PlanarChain:
    """Inverted 3-link planar chain (shank, thigh, trunk) on a fixed ankle.

    ``q = [ankle, knee, hip]`` [rad] are relative angles; the absolute angle of link
    ``i`` from the vertical is ``q_0 + ... + q_i``. Each link is a point mass at
    ``com_fraction * length`` from its proximal joint. ``U_g = g sum m_i z_i`` and
    ``tau_g = -dU_g/dq`` (paper 003 eq. 4's sign), destabilising about upright.
    """

    masses_kg: np.ndarray = field(default_factory=lambda: np.array([2.0, 5.0, 22.0]))
    lengths_m: np.ndarray = field(default_factory=lambda: np.array([0.29, 0.226, 0.30]))
    com_fraction: np.ndarray = field(default_factory=lambda: np.array([0.5, 0.5, 0.6]))

    def _points(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions (3, 2) and mass positions (3, 2) as (x, z)."""
        phi = np.cumsum(q)
        direction = np.column_stack([np.sin(phi), np.cos(phi)])  # (3, 2)
        joints = np.zeros((3, 2))
        for i in range(1, 3):
            joints[i] = joints[i - 1] + self.lengths_m[i - 1] * direction[i - 1]
        masses = joints + (self.com_fraction * self.lengths_m)[:, None] * direction
        return joints, masses

    def potential(self, q: np.ndarray) -> float:
        _, masses = self._points(np.asarray(q, dtype=float))
        return float(G * self.masses_kg @ masses[:, 1])

    def tau_g(self, q: np.ndarray) -> np.ndarray:
        """``tau_a = g sum_{i >= a} m_i (x_i - x_joint_a)`` [N m]."""
        joints, masses = self._points(np.asarray(q, dtype=float))
        return np.array([G * self.masses_kg[a:] @ (masses[a:, 0] - joints[a, 0]) for a in range(3)])

    def tau_g_jacobian(self, q: np.ndarray) -> np.ndarray:
        """Analytic ``dtau_a/dq_b = g sum_{i >= c} m_i (z_i - z_joint_c)``, c = max(a, b)."""
        joints, masses = self._points(np.asarray(q, dtype=float))
        out = np.zeros((3, 3))
        for a in range(3):
            for b in range(3):
                c = max(a, b)
                out[a, b] = G * self.masses_kg[c:] @ (masses[c:, 1] - joints[c, 1])
        return out


@dataclass(frozen=True)
class SeaPendulum:
    """One link (inverted point-mass pendulum) driven by two SEAs, paper 003 eq. 1, 2, 5.

    The j = 1, n = 2 analogue of the double-support reduction; gravity compensation
    ``u_gc`` puts the equilibrium at ``q_d``.
    """

    mass_kg: float = 30.0
    length_m: float = 0.5
    spring: np.ndarray = field(default_factory=lambda: np.array([395.0, 395.0]))
    k_p: np.ndarray = field(default_factory=lambda: np.array([300.0, 250.0]))
    k_d: np.ndarray = field(default_factory=lambda: np.array([12.0, 10.0]))
    motor_inertia: np.ndarray = field(default_factory=lambda: np.array([0.1387, 0.1387]))
    motor_damping: np.ndarray = field(default_factory=lambda: np.array([0.5, 0.5]))
    q_d: float = 0.05

    @property
    def s_m(self) -> np.ndarray:
        return np.ones((2, 1))

    @property
    def link_inertia(self) -> float:
        return self.mass_kg * self.length_m**2

    @property
    def alpha(self) -> float:
        """Exact sup of |dtau_g/dq| = m g l |cos q|."""
        return self.mass_kg * G * self.length_m

    def potential(self, q: float) -> float:
        return self.mass_kg * G * self.length_m * np.cos(q)

    def tau_g(self, q: float) -> float:
        return self.mass_kg * G * self.length_m * np.sin(q)

    @property
    def theta_d(self) -> np.ndarray:
        """Motor equilibrium: ``S_m^T K (theta_d - S_m q_d) = -tau_g(q_d)``, split evenly."""
        return self.q_d - self.tau_g(self.q_d) / (2.0 * self.spring)

    @property
    def u_gc(self) -> np.ndarray:
        return (self.spring + self.k_p) * (self.theta_d - self.q_d)

    def derivative(self, state: np.ndarray, tau_ex: float) -> np.ndarray:
        """``d/dt [q, dq, theta(2), dtheta(2), work]``; work integrates the power
        ``dq tau_ex - dtheta^T (D + K_D) dtheta`` that eq. (9) says V_T changes by."""
        q, dq = state[0], state[1]
        th, dth = state[2:4], state[4:6]
        spring_torque = self.spring * (th - q)  # (2,)
        ddq = (spring_torque.sum() + self.tau_g(q) + tau_ex) / self.link_inertia
        tau_m = self.k_p * (self.q_d - th) - self.k_d * dth + self.u_gc
        ddth = (tau_m - self.motor_damping * dth - spring_torque) / self.motor_inertia
        power = dq * tau_ex - dth @ ((self.motor_damping + self.k_d) * dth)
        return np.concatenate([[dq, ddq], dth, ddth, [power]])
