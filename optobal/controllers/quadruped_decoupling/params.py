"""The paper-000 controller's parameter sets: Table I (robot), Table II (gains), Table III
(adjusting factors) and section 4.1 (gait), as frozen dataclasses, and the leg order.

Paper 000: "Balance control based on six-dimensional spatial mechanics and velocity
adjustment through region intervention and foot landing for quadruped robot".
Values from the paper are marked "Table ..."; every other number says why it was chosen.
The robot's facts (scene files, MJCF names, masses, lengths) are
`optobal.robots.quadruped_decoupling`; `RobotGeometry`'s defaults are those facts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from optobal.robots import quadruped_decoupling as facts

# Paper leg numbering (sec. 2.2, `facts.LEG_NAMES`): index i here is paper leg i + 1, so
# the trot diagonals are (i, i + 2): legs 1-3 and 2-4, the pairing of eq. 5 ("foot i and
# foot i+2").
DIAGONALS: tuple[tuple[int, int], tuple[int, int]] = ((0, 2), (1, 3))
#: +1 for the left legs (hip offset and L0 towards +y), -1 for the right legs.
LEG_SIDE: tuple[int, int, int, int] = (1, -1, -1, 1)
#: +1 for the front legs, -1 for the hind legs.
LEG_END: tuple[int, int, int, int] = (1, 1, -1, -1)


def _check_positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")


def _check_nonnegative(name: str, value: float) -> None:
    if not (math.isfinite(value) and value >= 0.0):
        raise ValueError(f"{name} must be finite and >= 0, got {value!r}")


@dataclass(frozen=True)
class RobotGeometry:
    """Table I of paper 000 (Spotmini-like robot). Lengths [m], masses [kg].

    Trunk frame: origin at the trunk's CoM, x forward, y left, z up. The hip roll axes
    sit at (+-hip_x, +-hip_y, -hip_z): Table I gives the "distance from hip to CoM" as
    (0.3359, 0.0528, 0.0085) m; that the hips are 0.0085 m *below* the CoM is our
    reading (a body's electronics sit above its leg axes).
    """

    total_mass_kg: float = facts.TOTAL_MASS_KG  # Table I "mass of robot"
    hip_mass_kg: float = facts.HIP_MASS_KG  # Table I, the hip roll link
    upper_leg_mass_kg: float = facts.UPPER_LEG_MASS_KG  # Table I
    lower_leg_mass_kg: float = facts.LOWER_LEG_MASS_KG  # Table I, foot included
    l0_m: float = facts.L0_M  # Table I L0: hip roll axis to hip pitch axis (lateral)
    l1_m: float = facts.L1_M  # Table I L1: upper leg, hip pitch to knee
    l2_m: float = facts.L2_M  # Table I L2: lower leg, knee to foot-sphere centre
    foot_radius_m: float = facts.FOOT_RADIUS_M  # Table I
    com_height_m: float = facts.COM_HEIGHT_M  # Table I "initial height of CoM" (trunk)
    hip_x_m: float = facts.HIP_OFFSET_M[0]  # Table I "distance from hip to CoM"
    hip_y_m: float = facts.HIP_OFFSET_M[1]
    hip_z_m: float = facts.HIP_OFFSET_M[2]
    torque_limit_n_m: float = facts.TORQUE_LIMIT_N_M  # Table I "maximum motor torque"
    speed_limit_rad_s: float = facts.SPEED_LIMIT_RAD_S  # Table I "maximum motor speed"

    def __post_init__(self) -> None:
        for f in fields(self):
            _check_positive(f.name, getattr(self, f.name))
        if self.legs_mass_kg >= self.total_mass_kg:
            raise ValueError(
                f"total_mass_kg={self.total_mass_kg!r} must exceed the legs' "
                f"{self.legs_mass_kg:.3f} kg"
            )

    @property
    def leg_mass_kg(self) -> float:
        return self.hip_mass_kg + self.upper_leg_mass_kg + self.lower_leg_mass_kg

    @property
    def legs_mass_kg(self) -> float:
        """Four legs: 3.748 kg, 8.3 % of the robot (sec. 4.1: "eight percent")."""
        return 4.0 * self.leg_mass_kg

    @property
    def trunk_mass_kg(self) -> float:
        return self.total_mass_kg - self.legs_mass_kg


@dataclass(frozen=True)
class VmcGains:
    """Table II: virtual model gains on the CoM (eq. 3) and on the swing foot (eq. 28).

    k_p*: [N/m], b_p*: [N s/m], k_th*: [N m/rad], b_th*: [N m s/rad].
    """

    k_px: float = 0.0
    k_py: float = 100.0
    k_pz: float = 550.0
    k_thx: float = 500.0
    k_thy: float = 300.0
    k_thz: float = 300.0
    b_px: float = 500.0
    b_py: float = 50.0
    b_pz: float = 450.0
    b_thx: float = 100.0
    b_thy: float = 50.0
    b_thz: float = 80.0
    k_pfx: float = 550.0
    k_pfy: float = 100.0
    k_pfz: float = 900.0
    b_pfx: float = 18.0
    b_pfy: float = 100.0
    b_pfz: float = 16.0

    def __post_init__(self) -> None:
        for f in fields(self):
            _check_nonnegative(f.name, getattr(self, f.name))


@dataclass(frozen=True)
class GaitParams:
    """Trot timing, landing rule (eq. 24, Table III), swing shape (eq. 25-27), RIC (30-32).

    distance_factors: S of Table III (fast, nominal, slow), used by speed band (our
    reading, see ``gait.distance_factor``): below ``slow_fraction`` of the commanded
    speed S = 0.55 (the robot must speed up), up to the commanded speed 0.75, above 0.85.
    """

    period_s: float = 1.0  # sec. 4.1: "the operating period of the legs is 1 s"
    control_period_s: float = facts.TIMESTEP_S  # Table III "control period 1 ms"
    distance_factors: tuple[float, float, float] = (0.85, 0.75, 0.55)  # Table III S
    slow_fraction: float = 0.5  # ours: the S = 0.55 band covers the start-up
    time_factor_q: float = 0.94  # Table III Q (eq. 27), range 0.9..1
    region_dy_m: float = 0.02  # Table III delta y (eq. 30)
    region_dy_prime_m: float = 0.05  # Table III delta y' (N2 area)
    # Not in the paper: the swing foot's lift above its nominal height. 0.06 m is 10 % of
    # the 0.6 m leg, enough to clear the 0.035 m foot over flat ground with the sag of the
    # soft foot VMC (K_pfz 900 N/m x ~5 mm under the leg's own weight).
    lift_height_m: float = 0.06
    start_offset_m: float = 0.03  # sec. 4.1: "CMPG is 0.03 m ahead of MP initially"

    def __post_init__(self) -> None:
        for name in ("period_s", "control_period_s", "region_dy_m", "region_dy_prime_m",
                     "lift_height_m", "slow_fraction"):  # fmt: skip
            _check_positive(name, getattr(self, name))
        _check_nonnegative("start_offset_m", self.start_offset_m)
        if len(self.distance_factors) != 3:
            raise ValueError(
                f"distance_factors must hold 3 values (fast, nominal, slow), got "
                f"{self.distance_factors!r}"
            )
        for s in self.distance_factors:
            _check_nonnegative("distance_factors", s)
        if not (0.5 < self.time_factor_q <= 1.0):
            raise ValueError(f"time_factor_q must be in (0.5, 1], got {self.time_factor_q!r}")
        if not (self.slow_fraction < 1.0):
            raise ValueError(f"slow_fraction must be in (0, 1), got {self.slow_fraction!r}")

    @property
    def stance_s(self) -> float:
        """T_stance = T_fly = half the trot period [s] (diagonal pairs alternate)."""
        return 0.5 * self.period_s
