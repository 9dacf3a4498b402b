"""The CoG path of paper 002: optimal tracking of the 3D ZMP reference (eq. 12-15,
25-28), and the zero-height-ZMP method it is compared with (Kalakrishnan et al.).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .footholds import FootstepPlan
from .params import GaitParams
from .zmp import cart_table_matrices, optimal_zmp_tracking
from .zmp_reference import Timeline, zmp_reference


@dataclass(frozen=True)
class CogPlan:
    """CoG path from optimal ZMP tracking, sampled every sample_time_s.

    t_s: (N,); position_m, velocity_m_s, acceleration_m_s2: (N, 3) of the CoG;
    jerk_m_s3: (N, 3), held constant over [t_i, t_i + T); zmp_reference_m and
    zmp_m: (N, 3), the reference and the model's ZMP (eq. 14 with eq. 11).
    """

    t_s: np.ndarray
    position_m: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray
    jerk_m_s3: np.ndarray
    zmp_reference_m: np.ndarray
    zmp_m: np.ndarray
    omega_s2: float
    sample_time_s: float

    def state_at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Exact CoG position, velocity, acceleration at time t [s] (constant jerk
        between samples)."""
        i = int(np.clip(np.floor(t / self.sample_time_s + 1e-9), 0, self.t_s.size - 1))
        tau = float(np.clip(t - self.t_s[i], 0.0, None))
        p, v, a, j = (
            self.position_m[i],
            self.velocity_m_s[i],
            self.acceleration_m_s2[i],
            self.jerk_m_s3[i],
        )
        if i == self.t_s.size - 1:
            j = np.zeros(3)
        return (
            p + v * tau + a * tau**2 / 2 + j * tau**3 / 6,
            v + a * tau + j * tau**2 / 2,
            a + j * tau,
        )


def _sampled_zmp_reference(
    plan: FootstepPlan, gait: GaitParams
) -> tuple[Timeline, np.ndarray, np.ndarray]:
    """The step timeline, the sample times (gait.sample_time_s apart, end included) and the
    3D ZMP reference (eq. 20-24) at them."""
    timeline = Timeline(gait.dwell_s, gait.step_time_s, plan.n_steps)
    n = int(round(timeline.duration_s / gait.sample_time_s)) + 1
    t = np.arange(n) * gait.sample_time_s
    return timeline, t, zmp_reference(plan, timeline).sample(t)


def plan_cog(
    plan: FootstepPlan, gait: GaitParams, cog_start_m: np.ndarray | None = None
) -> CogPlan:
    """CoG path whose 3D ZMP tracks the footstep plan's reference (eq. 12-15, 25-28).

    x and y use the cart-table model directly; z uses the virtual CoG
    P_Gz,v = P_Gz - omega g (eq. 12), whose ZMP relation (eq. 13) has the same form.
    The CoG starts at rest at cog_start_m (default: cog_height_m above the first ZMP
    reference point) and the terminal ZMP equals the last reference value (Y_N = y_f).
    """
    _, t, ref = _sampled_zmp_reference(plan, gait)
    t_step, n = gait.sample_time_s, len(t)
    omega = gait.omega_s2
    g = gait.gravity_m_s2
    if cog_start_m is None:
        cog_start_m = ref[0] + np.array([0.0, 0.0, omega * g])
    a_d, b_d, c_d = cart_table_matrices(t_step, omega)
    pos = np.zeros((n, 3))
    vel = np.zeros((n, 3))
    acc = np.zeros((n, 3))
    jerk = np.zeros((n, 3))
    zmp = np.zeros((n, 3))
    for axis in range(3):
        offset = omega * g if axis == 2 else 0.0  # virtual CoG along z (eq. 12)
        x0 = np.array([cog_start_m[axis] - offset, 0.0, 0.0])
        sol = optimal_zmp_tracking(
            x0, ref[:, axis], ref[-1, axis], a_d, b_d, c_d, gait.q_weight, gait.r_weight
        )
        pos[:, axis] = sol.states[:, 0] + offset
        vel[:, axis] = sol.states[:, 1]
        acc[:, axis] = sol.states[:, 2]
        jerk[:, axis] = sol.jerk
        zmp[:, axis] = sol.output
    return CogPlan(t, pos, vel, acc, jerk, ref, zmp, omega, t_step)


def _smoothstep5(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quintic 10 s^3 - 15 s^4 + 6 s^5 on [0, 1] and its first two derivatives in s."""
    s = np.clip(s, 0.0, 1.0)
    return (
        s**3 * (10.0 - 15.0 * s + 6.0 * s * s),
        30.0 * s * s * (1.0 - s) ** 2,
        60.0 * s * (1.0 - s) * (1.0 - 2.0 * s),
    )


def plan_cog_ground(
    plan: FootstepPlan, gait: GaitParams, cog_start_m: np.ndarray | None = None
) -> CogPlan:
    """CoG path of the zero-height-ZMP method (Kalakrishnan et al., paper ref. 13).

    The ZMP is assumed on the ground plane z = 0 (P_zmp,z = 0): x and y track the
    x-y part of the same diagonal reference (eq. 20-24) on the cart-table model of
    eq. 15 with the same omega; the CoG height is prescribed, not planned: cog_height_m
    above the mean of the four footholds, blended between the stances before and after
    each step by a quintic smoothstep (continuous to the acceleration). zmp_m is the
    point mass's real ZMP on z = 0 (where its gravito-inertial line meets the plane);
    zmp_reference_m has z = 0.
    """
    timeline, t, ref = _sampled_zmp_reference(plan, gait)
    t_step, n = gait.sample_time_s, len(t)
    ref[:, 2] = 0.0
    omega = gait.omega_s2
    g = gait.gravity_m_s2
    h = gait.cog_height_m
    mean_z = plan.footholds[:, :, 2].mean(axis=1)  # (n_steps + 1,)
    if cog_start_m is None:
        cog_start_m = np.array([ref[0, 0], ref[0, 1], h + mean_z[0]])
    a_d, b_d, c_d = cart_table_matrices(t_step, omega)
    pos = np.zeros((n, 3))
    vel = np.zeros((n, 3))
    acc = np.zeros((n, 3))
    jerk = np.zeros((n, 3))
    for axis in range(2):
        x0 = np.array([cog_start_m[axis], 0.0, 0.0])
        sol = optimal_zmp_tracking(
            x0, ref[:, axis], ref[-1, axis], a_d, b_d, c_d, gait.q_weight, gait.r_weight
        )
        pos[:, axis], vel[:, axis], acc[:, axis] = sol.states.T
        jerk[:, axis] = sol.jerk
    z0 = float(cog_start_m[2]) - h - mean_z[0]
    pos[:, 2] = h + mean_z[0] + z0
    for k in range(1, plan.n_steps + 1):
        t0 = timeline.step_start_s(k)
        s = (t - t0) / gait.step_time_s
        w, dw, ddw = _smoothstep5(s)
        dz = mean_z[k] - mean_z[k - 1]
        pos[:, 2] += dz * w
        inside = (s > 0.0) & (s < 1.0)
        vel[inside, 2] += dz * dw[inside] / gait.step_time_s
        acc[inside, 2] += dz * ddw[inside] / gait.step_time_s**2
    jerk[:-1, 2] = np.diff(acc[:, 2]) / t_step
    lam = pos[:, 2] / (g + acc[:, 2])
    zmp = pos - lam[:, None] * acc
    zmp[:, 2] = 0.0
    return CogPlan(t, pos, vel, acc, jerk, ref, zmp, omega, t_step)
