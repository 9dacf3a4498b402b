"""Optical impedance balancing of paper 003 as small pure functions, and the scheme.

Equations: :mod:`~optobal.balance.lyapunov` (eq. 4, 6-9, 18, 26-27),
:mod:`~optobal.control.impact` (eq. 12-14), :mod:`~optobal.control.trigger`
(eq. 15-17), :mod:`~optobal.balance.impedance` (eq. 10, 19-25, 28-29).
The scheme (:mod:`~optobal.balance.scheme`) composes the supervisor (sec. III-IV), the
energy monitor (:mod:`~optobal.balance.energy_monitor`, eq. 8, 18), the stiffness schedule
(:mod:`~optobal.balance.stiffness_schedule`, eq. 7, 10, 19-25) and the lean planner
(:mod:`~optobal.balance.lean_planner`, eq. 12-14); its parameters are
:class:`~optobal.balance.config.SchemeConfig`. Readings of the ambiguous equations are in
``docs/balance.md``.
"""

from optobal.balance.impedance import (
    DEFAULT_MIN_WEIGHT,
    ImpedanceGains,
    KpMax,
    KpMin,
    StiffnessBand,
    StiffnessStep,
    convergent_gains,
    damping_weights,
    divergent_gains,
    k_d_max,
    k_d_min,
    k_p_max_from_saturation,
    k_p_min_from_eigenvalue_bound,
    rate_limited_stiffness,
    stiffness_band,
    stiffness_may_rise,
    stiffness_weights,
)
from optobal.balance.lyapunov import (
    LyapunovEnergy,
    block_inertia,
    closed_loop_stiffness,
    double_support_selection,
    energy_sign,
    gravity_jacobian_fd,
    gravity_stiffness_bound,
    gravity_stiffness_bound_from_fn,
    h_matrix,
    k_t_matrix,
    link_side_stiffness,
    lyapunov_energy,
    min_eigenvalue,
    operating_range_samples,
    t_d_matrix,
)
from optobal.control.impact import (
    CoMTarget,
    ImpactPrediction,
    com_acceleration,
    com_target,
    com_velocity_after_impact,
    compression,
    contact_time,
    impact_point_stiffness,
    predict_impact,
)
from optobal.control.trigger import (
    first_arrival_time,
    reaches_in_time,
    time_to_impact,
    time_to_impact_from_trajectory,
    trigger_condition,
    validate_gamma_m,
)

__all__ = [
    "DEFAULT_MIN_WEIGHT",
    "CoMTarget",
    "ImpactPrediction",
    "ImpedanceGains",
    "KpMax",
    "KpMin",
    "LyapunovEnergy",
    "StiffnessBand",
    "StiffnessStep",
    "block_inertia",
    "closed_loop_stiffness",
    "com_acceleration",
    "com_target",
    "com_velocity_after_impact",
    "compression",
    "contact_time",
    "convergent_gains",
    "damping_weights",
    "divergent_gains",
    "double_support_selection",
    "energy_sign",
    "first_arrival_time",
    "gravity_jacobian_fd",
    "gravity_stiffness_bound",
    "gravity_stiffness_bound_from_fn",
    "h_matrix",
    "impact_point_stiffness",
    "k_d_max",
    "k_d_min",
    "k_p_max_from_saturation",
    "k_p_min_from_eigenvalue_bound",
    "k_t_matrix",
    "link_side_stiffness",
    "lyapunov_energy",
    "min_eigenvalue",
    "operating_range_samples",
    "predict_impact",
    "rate_limited_stiffness",
    "reaches_in_time",
    "stiffness_band",
    "stiffness_may_rise",
    "stiffness_weights",
    "t_d_matrix",
    "time_to_impact",
    "time_to_impact_from_trajectory",
    "trigger_condition",
    "validate_gamma_m",
]
