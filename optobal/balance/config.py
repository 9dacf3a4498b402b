"""The parameters of paper 003's scheme (`SchemeConfig`), shared by its parts.

`optobal.balance.scheme` composes the energy monitor (`energy_monitor`), the stiffness
schedule (`stiffness_schedule`) and the lean planner (`lean_planner`); each reads the
fields it needs. The t_res calibration is keyed on these values (`dataclasses.asdict`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from optobal.balance.fixed_gain import K_P_HIGH
from optobal.errors import ConfigError


@dataclass(frozen=True)
class SchemeConfig:
    """Parameters of the scheme (SI units)."""

    #: Stiffest sagittal drive when standing and leaning [N m/rad]: the fixed-high gain, so
    #: the vision robot stands exactly as stiff as the fixed-high baseline until it leans.
    k_p_nominal: float = K_P_HIGH
    #: Upper clamp of k_P,max (eq. 20-22, which is unbounded at zero error) [N m/rad].
    k_p_ceiling: float = K_P_HIGH
    #: Keep the leaned CoM this far inside the toe edge [m] (2 cm of the 13 cm toe). Only a
    #: strong predicted impact asks for the full lean (`LeanPlanner.plan`): along the
    #: LIPM-shaped reference the closed loop of eq. 5 on the SEAs overshoots a lean by ~60 %
    #: (measured standing: 1.7 cm for 3 cm, 3.2 cm for 5 cm, over the toe for 6.5 cm; the sway
    #: mode is damped only through the springs, raising K_D does not help), and only the
    #: impact it braces for stops it.
    lean_margin_m: float = 0.02
    #: The post-impact capture point must stay this far inside the back edge [m].
    capture_margin_m: float = 0.02
    #: CoP offset behind the start that the lean reference asks for while it accelerates the
    #: CoM toward the ball [m] (`lipm_lean_fraction`): the start CoP is at the polygon centre,
    #: 10 cm ahead of the heel; 9 cm, 1 cm inside the heel, is the fastest lean the support
    #: allows (vision leaves ~0.35 s between the first estimate and the impact).
    lean_push_m: float = 0.09
    #: Damping ratio xi_d of eq. 20 and 29 (1 in the convergent case).
    xi_d: float = 1.0
    #: "Position error equal to zero" of eq. 19: ||theta - theta_d|| over the six sagittal
    #: drives [rad]. 0.02 rad is ~1 cm of CoM, the lean tolerance; after an impact the feet
    #: may have slid and the soft hip drives keep a residual of ~0.01 rad. What a rise at that
    #: error injects is bounded per tick by the eq. 10 limiter
    #: (`StiffnessSchedule.rise_allowance_j`).
    rise_tolerance_rad: float = 0.02
    #: A path within this distance of the CoM axis reaches the robot [m]: the ball centre
    #: is 0.2 m from it at contact (torso half-depth 0.07 + radius 0.1 + pelvis offset).
    threat_radius_m: float = 0.35
    #: How far ahead the threat test looks [s].
    threat_horizon_s: float = 2.0
    #: Effective stiffness at the impact point, K_s of eq. 12 [N/m]: a half-sine contact of
    #: the 6 kg ball lasting t_c ~ 20 ms (MuJoCo's pelvis contact, solref 0.005 s) has
    #: K_s = m (pi / t_c)^2 = 1.5e5 N/m. Only the printed eq. 14 (telemetry) uses it: it
    #: saturates at the polygon edge for any such value (docs/balance.md).
    impact_stiffness_n_per_m: float = 1.5e5
    #: k_P,min keeps the closed-loop stiffness's smallest eigenvalue this fraction of alpha
    #: above zero (eq. 7 in matrix form): 10 % covers the foot and contact compliance the
    #: rigid-sole model of the Hessian leaves out.
    stiffness_margin_fraction: float = 0.1
    #: Supervisor tick and energy sample period [s].
    tick_s: float = 0.005
    energy_period_s: float = 0.01
    #: Operating range of alpha (eq. 4): sagittal lean d and knee offset [rad].
    alpha_lean_range_rad: tuple[float, float] = (-0.15, 0.35)
    alpha_knee_range_rad: tuple[float, float] = (-0.1, 0.1)

    def __post_init__(self) -> None:
        for name in (
            "k_p_nominal",
            "k_p_ceiling",
            "lean_margin_m",
            "xi_d",
            "stiffness_margin_fraction",
            "rise_tolerance_rad",
            "threat_radius_m",
            "threat_horizon_s",
            "impact_stiffness_n_per_m",
            "tick_s",
            "energy_period_s",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"SchemeConfig.{name}={value!r}: must be finite and > 0")
