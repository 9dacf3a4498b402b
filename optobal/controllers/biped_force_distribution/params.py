"""Parameters of paper 004's controller: Table 1 and the servo layers below it (ours).

Both are frozen, validated dataclasses; a bad value raises `ConfigError` (a ValueError)
naming the field.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from optobal.errors import ConfigError
from optobal.runs.units import GRAVITY_M_S2

# Table 1 of paper 004: the weights w1..w12 of W (eq. 52), in the order of u.
TABLE1_WEIGHTS: tuple[float, ...] = (
    1.0, 1.0, 1.0, 0.25, 0.25, 0.01,  # right foot: f_x, f_y, f_z, n_x, n_y, n_z
    1.0, 1.0, 1.0, 0.25, 0.25, 0.01,  # left foot
)  # fmt: skip
N_FOOT_WRENCH = 12  # two feet x (3 force + 3 moment)

# Floor of the CoM height fed to the posture law [m]: keeps step() finite while a fallen
# robot lies on the floor (the runner, not the controller, declares the fall).
MIN_CONTROL_COM_HEIGHT_M = 0.05


def _check_positive(name: str, value: float) -> None:
    if not np.isfinite(value) or value <= 0.0:
        raise ConfigError(f"{name} must be finite and > 0, got {value!r}")


def _check_nonnegative(name: str, value: float) -> None:
    if not np.isfinite(value) or value < 0.0:
        raise ConfigError(f"{name} must be finite and >= 0, got {value!r}")


def validate_weights(weights: np.ndarray | tuple[float, ...]) -> np.ndarray:
    """Check the 12 weights w1..w12 of W (eq. 52) and return them as an array.

    Raises:
        ConfigError: wrong count, or a weight that is not finite and > 0 (named ``w<i>``).
    """
    w = np.asarray(weights, dtype=float).reshape(-1)
    if w.shape != (N_FOOT_WRENCH,):
        raise ConfigError(f"weights must hold {N_FOOT_WRENCH} values w1..w12, got {w.size}")
    for i, value in enumerate(w, start=1):
        if not np.isfinite(value) or value <= 0.0:
            raise ConfigError(f"weight w{i} must be finite and > 0, got {value!r}")
    return w


@dataclasses.dataclass(frozen=True)
class ForceDistributionParams:
    """Posture controller parameters, Table 1 of paper 004 (defaults as printed).

    Gains follow eq. 38-43: K_i1 multiplies a position/angle error, K_i2 a velocity.
    """

    mass_kg: float = 21.446  # m
    inertia_x_kg_m2: float = 1.0  # J_x, body roll inertia of the reduced model
    inertia_y_kg_m2: float = 1.5  # J_y, pitch
    inertia_z_kg_m2: float = 1.5  # J_z, yaw
    k11: float = 1.0  # CoM x  [1/s^2]
    k12: float = 2.0  # CoM x  [1/s]
    k21: float = 4.0  # CoM y  [1/s^2]
    k22: float = 4.0  # CoM y  [1/s]
    k31: float = 100.0  # CoM z [1/s^2]
    k32: float = 20.0  # CoM z [1/s]
    k41: float = 100.0  # roll  [1/s^2]
    k42: float = 20.0  # roll  [1/s]
    k51: float = 10.0  # pitch [1/s^2]
    k52: float = 20.0  # pitch [1/s]
    k61: float = 25.0  # yaw   [1/s^2]
    k62: float = 10.0  # yaw   [1/s]
    zmp_x_limits_m: tuple[float, float] = (-0.071, 0.071)  # (ZMP_lx, ZMP_ux), eq. 44
    zmp_y_limits_m: tuple[float, float] = (-0.148, 0.148)  # (ZMP_ly, ZMP_uy), eq. 45
    weights: tuple[float, ...] = TABLE1_WEIGHTS  # w1..w12, eq. 52
    gravity_m_s2: float = GRAVITY_M_S2
    # Not in the paper: floor of the commanded f_Cz as a fraction of m g. The ground can
    # only push, and eq. 38-39 divide by f_Cz; 0.05 keeps the ZMP lever bounded in a bounce.
    f_cz_min_fraction: float = 0.05

    def __post_init__(self) -> None:
        _check_positive("mass_kg", self.mass_kg)
        if not (np.isfinite(self.f_cz_min_fraction) and 0.0 < self.f_cz_min_fraction <= 1.0):
            raise ConfigError(
                f"f_cz_min_fraction must be in (0, 1], got {self.f_cz_min_fraction!r}"
            )
        _check_positive("inertia_x_kg_m2", self.inertia_x_kg_m2)
        _check_positive("inertia_y_kg_m2", self.inertia_y_kg_m2)
        _check_positive("inertia_z_kg_m2", self.inertia_z_kg_m2)
        _check_positive("gravity_m_s2", self.gravity_m_s2)
        for name in ("k11", "k12", "k21", "k22", "k31", "k32",
                     "k41", "k42", "k51", "k52", "k61", "k62"):  # fmt: skip
            _check_nonnegative(name, getattr(self, name))
        for name in ("zmp_x_limits_m", "zmp_y_limits_m"):
            lo, hi = getattr(self, name)
            if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                raise ConfigError(
                    f"{name} must be finite (lower, upper) with lower < upper, got {(lo, hi)!r}"
                )
        validate_weights(self.weights)


@dataclasses.dataclass(frozen=True)
class ServoGains:
    """Gains of the force-control and joint-servo layers (ours, not in the paper).

    The admittance compliances are chosen so that the force loop is ~10x slower than the
    joint servo: with a foot-space stiffness of the PD-held leg of order 1e3-1e4 N/m the
    force error decays at C k ~ 2-20 1/s.
    """

    leg_kp_n_m_per_rad: float = 400.0  # joint PD stiffness, legs
    leg_kd_n_m_s_per_rad: float = 8.0  # k_D dt / (armature 0.02) = 0.4 < 1: stable at 1 kHz
    arm_kp_n_m_per_rad: float = 20.0
    arm_kd_n_m_s_per_rad: float = 1.0
    force_compliance_m_per_n_s: float = 0.002  # foot position rate per N of force error
    moment_compliance_rad_per_n_m_s: float = 0.02  # foot angle rate per N m of moment error
    admittance_leak_1_s: float = 0.5  # pulls the offsets back to the home posture [1/s]
    max_position_offset_m: float = 0.03  # |foot position offset| per axis
    max_angle_offset_rad: float = 0.15  # |foot angle offset| per axis

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            name = field.name
            value = getattr(self, name)
            if name.startswith("max_"):
                _check_positive(name, value)
            else:
                _check_nonnegative(name, value)


# ---- the vision-triggered variant (issue 20, ours: `vision.py`, `lean.py`) --------------
#: The shortest hold of a swing release [s]: the ball hangs at its release point for at
#: least five frames of the 25 fps head camera before it swings (background learning).
SWING_HOLD_S = 0.2
#: K_s of paper 003's eq. 12 at the trunk [N/m]: a ball of mass m on a spring K stays in
#: contact for pi sqrt(m / K); the protocol's 6.9 kg ball stays on this robot's trunk for
#: ~40 ms at every level (blind runs), so K_s = 6.9 (pi / 0.040)^2 ~ 4e4 N/m. Eq. 14's
#: target saturates at the clamp for any K_s above ~50 N/m (a_CoM > 1.3 m/s^2 even at the
#: low level), so the exact value does not move the lean.
IMPACT_STIFFNESS_N_PER_M = 4.0e4
#: The lean's static ZMP (under the CoM) stays this far inside the support's edge along
#: the approach [m]: the CoM target is at most 0.04 m ahead of the support centre, 0.03 m
#: inside eq. 44's ZMP bound (0.071 m). The closed loop needs that room: on its way to
#: the lean the measured ZMP swings back toward the heel to start the CoM and then forward
#: past the target to stop it; with the target at eq. 44's bound the ramp below throws
#: the robot over its toes.
LEAN_MARGIN_M = 0.05
#: The lean's references ramp (quintic, rest to rest) over this time [s]: about the
#: linear inverted pendulum's time scale sqrt(l / g) = 0.24 s, and slow enough that the
#: measured ZMP of the ramp's start stays inside the heel (a step reference puts it past).
LEAN_RAMP_S = 0.3
#: The references hold the lean until this long after the predicted impact [s], while
#: the posture loop stops the CoM the impact has set moving (the ball is withdrawn
#: `BALL_WITHDRAW_S` = 0.5 s after its arrival, as a caught pendulum), then return to
#: nominal over `LEAN_RETURN_RAMP_S`: the time scale of Table 1's CoM loop (1 rad/s).
LEAN_RETURN_AFTER_S = 0.5
LEAN_RETURN_RAMP_S = 1.0
#: t_res (eq. 16-17): the closed loop has reached the lean when its CoM and its capture
#: point are both within this distance of the target [m] (an eighth of the lean).
LEAN_REACHED_M = 0.005
#: The calibration run: quiet standing before the lean starts, and its longest wait [s].
CALIBRATION_SETTLE_S = 0.2
CALIBRATION_TIMEOUT_S = 2.0
