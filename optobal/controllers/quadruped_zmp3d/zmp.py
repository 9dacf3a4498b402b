"""3D ZMP of a point mass and the optimal CoG tracking of paper 002 (eq. 10-15, 25-28).

Pure functions: arrays in, arrays out. Units: m, s; omega in s^2.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from optobal.runs.units import GRAVITY_M_S2


def omega_from_state(
    cog_z_m: float, zmp_z_m: float, cog_acc_z_m_s2: float = 0.0, g: float = GRAVITY_M_S2
) -> float:
    """omega = (P_Gz - p_ZMPz) / (g + P''_Gz) [s^2] (eq. 10; eq. 36 at rest)."""
    denom = g + cog_acc_z_m_s2
    if denom <= 0.0:
        raise ValueError(f"g + P''_Gz must be > 0 (no flight phase), got {denom}")
    return (cog_z_m - zmp_z_m) / denom


def zmp_from_cog(
    cog_m: np.ndarray, cog_acc_m_s2: np.ndarray, omega_s2: float, g: float = GRAVITY_M_S2
) -> np.ndarray:
    """3D ZMP of a point mass (eq. 11 and 14), shape (..., 3).

    p_x = P_Gx - omega P''_Gx, p_y = P_Gy - omega P''_Gy,
    p_z = P_Gz - omega (g + P''_Gz). With omega from eq. 10 this is the point of the
    gravito-inertial line of action through the CoG at height p_z, so the moment of
    gravity and inertia about it vanishes (eq. 6).
    """
    cog = np.asarray(cog_m, dtype=float)
    acc = np.asarray(cog_acc_m_s2, dtype=float)
    zmp = cog - omega_s2 * acc
    zmp[..., 2] -= omega_s2 * g
    return zmp


def cart_table_matrices(
    sample_time_s: float, omega_s2: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Discrete ZMP model of eq. 15: X = [P, P', P''], U = P''' held over one sample.

    A_d = [[1, T, T^2/2], [0, 1, T], [0, 0, 1]], B_d = [T^3/6, T^2/2, T]^T,
    C_d = [1, 0, -omega]. Exact discretisation of the triple integrator under
    piecewise-constant jerk. Returns A_d (3, 3), B_d (3,), C_d (3,).
    """
    if sample_time_s <= 0.0:
        raise ValueError(f"sample_time_s must be > 0, got {sample_time_s}")
    t = sample_time_s
    a = np.array([[1.0, t, t * t / 2.0], [0.0, 1.0, t], [0.0, 0.0, 1.0]])
    b = np.array([t**3 / 6.0, t * t / 2.0, t])
    c = np.array([1.0, 0.0, -omega_s2])
    return a, b, c


class TrackingSolution(NamedTuple):
    """Result of ``optimal_zmp_tracking`` along one axis.

    states: (N, 3) X_1..X_N = [P, P', P''] at t_i = (i - 1) T;
    jerk: (N,) u_1..u_N [m/s^3] (u_N = 0: it does not act within the horizon);
    output: (N,) Y_i = C_d X_i, the ZMP [m];
    cost: J of eq. 25.
    """

    states: np.ndarray
    jerk: np.ndarray
    output: np.ndarray
    cost: float


def tracking_cost(
    output: np.ndarray, reference: np.ndarray, jerk: np.ndarray, q: float, r: float
) -> float:
    """J = 1/2 sum_i (Q (Y_i - y_ref,i)^2 + R u_i^2) (eq. 25)."""
    e = np.asarray(output) - np.asarray(reference)
    return 0.5 * float(q * e @ e + r * np.asarray(jerk) @ np.asarray(jerk))


def optimal_zmp_tracking(
    x0: np.ndarray,
    reference: np.ndarray,
    y_final: float,
    a_d: np.ndarray,
    b_d: np.ndarray,
    c_d: np.ndarray,
    q: float = 1.0,
    r: float = 1e-6,
) -> TrackingSolution:
    """Finite-horizon optimal ZMP tracking of eq. 25-28, solved exactly.

    minimise 1/2 sum_{i=1}^N (Q (C X_i - y_ref,i)^2 + R u_i^2)
    subject to X_{i+1} = A X_i + B u_i, X_1 = X_0 and Y_N = C X_N = y_f.

    Solver: one sparse KKT system in (X_1..X_N, u_1..u_{N-1}, multipliers), factorised
    by SuperLU. It gives the same minimiser as the paper's backward recursion (eq.
    26-28, after Park et al.), which is a Riccati factorisation of this same system;
    cost O(N). u_N is zero (it acts after the horizon).

    x0: (3,) initial state; reference: (N,) ZMP reference [m]; y_final: terminal ZMP.
    """
    ref = np.asarray(reference, dtype=float)
    n = ref.size
    if n < 2:
        raise ValueError(f"reference needs at least 2 samples, got {n}")
    if q <= 0.0 or r <= 0.0:
        raise ValueError(f"weights must be > 0, got Q={q}, R={r}")
    nx = 3 * n  # states X_1..X_N
    nu = n - 1  # inputs u_1..u_{N-1}
    nz = nx + nu
    # Hessian: Q C^T C per state block, R per input.
    cc = q * np.outer(c_d, c_d)
    hess = sp.block_diag([sp.kron(sp.identity(n), sp.csr_matrix(cc)), r * sp.identity(nu)])
    grad = np.zeros(nz)
    grad[:nx] = (q * ref[:, None] * c_d[None, :]).ravel()  # right-hand side Q C^T y_ref
    # Equalities: X_1 = x0; X_{i+1} - A X_i - B u_i = 0; C X_N = y_f.
    rows, cols, vals = [], [], []
    for k in range(3):
        rows.append(k)
        cols.append(k)
        vals.append(1.0)
    for i in range(n - 1):
        r0 = 3 + 3 * i
        for k in range(3):
            rows.append(r0 + k)
            cols.append(3 * (i + 1) + k)
            vals.append(1.0)
            for j in range(3):
                if a_d[k, j] != 0.0:
                    rows.append(r0 + k)
                    cols.append(3 * i + j)
                    vals.append(-a_d[k, j])
            rows.append(r0 + k)
            cols.append(nx + i)
            vals.append(-b_d[k])
    last = 3 * n
    for j in range(3):
        rows.append(last)
        cols.append(3 * (n - 1) + j)
        vals.append(c_d[j])
    ne = 3 * n + 1
    eq = sp.csr_matrix((vals, (rows, cols)), shape=(ne, nz))
    rhs_eq = np.zeros(ne)
    rhs_eq[:3] = np.asarray(x0, dtype=float)
    rhs_eq[last] = y_final
    kkt = sp.bmat([[hess, eq.T], [eq, None]], format="csc")
    sol = spla.spsolve(kkt, np.concatenate([grad, rhs_eq]))
    if not np.all(np.isfinite(sol)):
        raise ValueError("the KKT system of the tracking problem is singular")
    states = sol[:nx].reshape(n, 3)
    jerk = np.concatenate([sol[nx:nz], [0.0]])
    output = states @ c_d
    return TrackingSolution(states, jerk, output, tracking_cost(output, ref, jerk, q, r))


def condensed_prediction(
    a_d: np.ndarray, b_d: np.ndarray, c_d: np.ndarray, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """Y = Phi X_1 + Gamma U for U = u_1..u_{N-1}: Phi (N, 3), Gamma (N, N-1).

    Dense; used to cross-check the KKT solver and to test optimality.
    """
    phi = np.zeros((n, 3))
    gamma = np.zeros((n, n - 1))
    a_pow = np.eye(3)
    markov = np.zeros(n)  # C A^k B
    ak = np.eye(3)
    for k in range(n):
        phi[k] = c_d @ a_pow
        a_pow = a_d @ a_pow
        markov[k] = c_d @ ak @ b_d
        ak = a_d @ ak
    for i in range(1, n):
        gamma[i, :i] = markov[i - 1 :: -1][:i]
    return phi, gamma
