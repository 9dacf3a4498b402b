"""The planner's parameters for the paper-002 quadruped (Khorram & Moosavian 2015).

`RobotGeometry` is the planner's model of the robot (its defaults are the robot's facts,
`optobal.robots.quadruped_zmp3d`, Table 1); `GaitParams` the trot and optimiser settings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from optobal.robots import quadruped_zmp3d as facts
from optobal.runs.units import GRAVITY_M_S2

# Trot diagonals in leg indices (`optobal.robots.quadruped_zmp3d.LEG_NAMES` order: paper
# legs 1..4 = LF, LH, RH, RF): legs 1-3 (LF-RH) and 2-4 (LH-RF).
DIAGONAL_13: tuple[int, int] = (0, 2)
DIAGONAL_24: tuple[int, int] = (1, 3)
DIAGONALS: tuple[tuple[int, int], tuple[int, int]] = (DIAGONAL_13, DIAGONAL_24)


SWING_PROFILES: tuple[str, str] = ("spline", "constant_velocity")


def _positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")


@dataclass(frozen=True)
class RobotGeometry:
    """Geometry and masses of the Table 1 quadruped (values from Table 1 unless noted).

    Body frame: origin at the body's centre (= its CoM), x forward, z up. Hips sit at
    the body's four corners at mid-height (paper Fig. 5 shows the legs at the corners;
    the height of the hip axes inside the body is not given: mid-height is our choice).
    """

    body_mass_kg: float = facts.BODY_MASS_KG
    body_length_m: float = facts.BODY_LENGTH_M
    body_width_m: float = facts.BODY_WIDTH_M
    body_height_m: float = facts.BODY_HEIGHT_M
    thigh_length_m: float = facts.THIGH_LENGTH_M
    thigh_mass_kg: float = facts.THIGH_MASS_KG
    thigh_com_m: float = facts.THIGH_COM_M
    shank_length_m: float = facts.SHANK_LENGTH_M
    shank_mass_kg: float = facts.SHANK_MASS_KG
    shank_com_m: float = facts.SHANK_COM_M
    # Not in the paper: a 2 cm foot sphere, small beside the 1 m leg; the shank length
    # runs from the knee axis to the sphere's centre.
    foot_radius_m: float = facts.FOOT_RADIUS_M
    knee_fold_limit_rad: float = facts.KNEE_FOLD_LIMIT_RAD
    reach_fraction: float = facts.REACH_FRACTION

    def __post_init__(self) -> None:
        for name in (
            "body_mass_kg",
            "body_length_m",
            "body_width_m",
            "body_height_m",
            "thigh_length_m",
            "thigh_mass_kg",
            "shank_length_m",
            "shank_mass_kg",
            "foot_radius_m",
            "knee_fold_limit_rad",
            "reach_fraction",
        ):
            _positive(name, getattr(self, name))
        if not 0.0 <= self.thigh_com_m <= self.thigh_length_m:
            raise ValueError(
                f"thigh_com_m must lie in [0, thigh_length_m={self.thigh_length_m}], "
                f"got {self.thigh_com_m}"
            )
        if not 0.0 <= self.shank_com_m <= self.shank_length_m:
            raise ValueError(
                f"shank_com_m must lie in [0, shank_length_m={self.shank_length_m}], "
                f"got {self.shank_com_m}"
            )

    @property
    def leg_length_m(self) -> float:
        """Hip-to-foot-centre length with the knee straight [m]."""
        return self.thigh_length_m + self.shank_length_m

    @property
    def reach_min_m(self) -> float:
        """Nearest hip-to-foot-centre distance the knee's range allows [m] (full fold)."""
        l1, l2 = self.thigh_length_m, self.shank_length_m
        return float(np.sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * np.cos(self.knee_fold_limit_rad)))

    @property
    def reach_max_m(self) -> float:
        """Farthest hip-to-foot-centre distance a plan may use [m]."""
        return self.reach_fraction * self.leg_length_m

    @property
    def total_mass_kg(self) -> float:
        return self.body_mass_kg + 4.0 * (self.thigh_mass_kg + self.shank_mass_kg)

    def hip_offsets_m(self) -> np.ndarray:
        """Hip positions in the body frame, (4, 3), legs in paper order LF, LH, RH, RF."""
        hx = 0.5 * self.body_length_m
        hy = 0.5 * self.body_width_m
        return np.array([[hx, hy, 0.0], [-hx, hy, 0.0], [-hx, -hy, 0.0], [hx, -hy, 0.0]])


@dataclass(frozen=True)
class GaitParams:
    """Trot and CoG-optimiser settings.

    Table 1 gives q_weight, r_weight and swing_height_m; the paper text gives the
    0.4 s step; cog_height_m = 0.7 m reproduces omega = 0.0714 s^2 of eq. 36
    (omega = h / g with zero initial CoG acceleration). The other values are ours:
    sample_time_s (the paper's simulation value is not given; its experiment used
    33 ms), dwell_s (the four-support phases at start and end, length not given),
    stride_m (Fig. 8: about 0.2 m/s, i.e. 0.08 m of body travel per 0.4 s step, so a
    0.16 m swing) and min_clearance_m.
    """

    step_time_s: float = 0.4
    swing_height_m: float = 0.1
    stride_m: float = 0.16
    n_steps: int = 8
    dwell_s: float = 1.0
    sample_time_s: float = 0.01
    q_weight: float = 1.0
    r_weight: float = 1e-6
    cog_height_m: float = facts.STANCE_HEIGHT_M
    min_clearance_m: float = 0.02
    gravity_m_s2: float = GRAVITY_M_S2
    # Options beyond the paper's regular plan (all off by default = the paper's scheme):
    # edge_margin_m: footholds are moved (by up to EDGE_SEARCH_M, gait.py) until the
    # terrain within this horizontal distance is planar (no step edge, no kink).
    edge_margin_m: float = 0.0
    # max_foothold_slope_deg: with edge_margin_m > 0, footholds are also moved off ground
    # steeper than this within edge_margin_m (90 = no slope rule); foothold_search_m:
    # how far (along x) a foothold may be moved.
    max_foothold_slope_deg: float = 90.0
    foothold_search_m: float = 0.12
    # vertical_landing: the last swing waypoint before touch-down sits straight above
    # the foothold, so that a foot arriving early still lands on its foothold.
    vertical_landing: bool = False
    # swing_profile: "spline" (eq. 29-34) or "constant_velocity" (Table 2, method 2:
    # the same path, traversed at constant speed between the first and last quarter).
    swing_profile: str = "spline"

    def __post_init__(self) -> None:
        for name in (
            "step_time_s",
            "swing_height_m",
            "dwell_s",
            "sample_time_s",
            "q_weight",
            "r_weight",
            "cog_height_m",
            "gravity_m_s2",
        ):
            _positive(name, getattr(self, name))
        if not (math.isfinite(self.stride_m) and self.stride_m >= 0.0):
            raise ValueError(f"stride_m must be a finite number >= 0, got {self.stride_m!r}")
        if not (math.isfinite(self.min_clearance_m) and self.min_clearance_m >= 0.0):
            raise ValueError(
                f"min_clearance_m must be a finite number >= 0, got {self.min_clearance_m!r}"
            )
        if not (math.isfinite(self.edge_margin_m) and 0.0 <= self.edge_margin_m <= 0.2):
            raise ValueError(f"edge_margin_m must lie in [0, 0.2] m, got {self.edge_margin_m!r}")
        if not (
            math.isfinite(self.max_foothold_slope_deg) and 0.0 < self.max_foothold_slope_deg <= 90.0
        ):
            raise ValueError(
                f"max_foothold_slope_deg must lie in (0, 90], got {self.max_foothold_slope_deg!r}"
            )
        if not (math.isfinite(self.foothold_search_m) and 0.0 <= self.foothold_search_m <= 0.5):
            raise ValueError(
                f"foothold_search_m must lie in [0, 0.5] m, got {self.foothold_search_m!r}"
            )
        if not isinstance(self.vertical_landing, bool):
            raise ValueError(
                f"vertical_landing must be True or False, got {self.vertical_landing!r}"
            )
        if self.swing_profile not in SWING_PROFILES:
            raise ValueError(
                f"swing_profile must be one of {SWING_PROFILES}, got {self.swing_profile!r}"
            )
        if not (isinstance(self.n_steps, int) and self.n_steps >= 2):
            raise ValueError(f"n_steps must be an integer >= 2, got {self.n_steps!r}")
        ratio = self.step_time_s / self.sample_time_s
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 4:
            raise ValueError(
                f"step_time_s / sample_time_s must be an integer >= 4, got {ratio:.6g}"
            )
        ratio = self.dwell_s / self.sample_time_s
        if abs(ratio - round(ratio)) > 1e-9:
            raise ValueError(f"dwell_s / sample_time_s must be an integer, got {ratio:.6g}")

    @property
    def omega_s2(self) -> float:
        """omega of eq. 10 for a CoG cog_height_m above the ZMP at rest [s^2] (eq. 36)."""
        return self.cog_height_m / self.gravity_m_s2
