"""Paper 000: quadruped trot by six-dimensional force decoupling with region intervention.

Modules: ``params`` (Table I-III, names), ``kinematics`` (eq. 7-8, Jacobians),
``decoupling`` (eq. 3, 6, 9-13, 31), ``gait`` (eq. 24-30), ``controller`` (the control
loop on MuJoCo), ``trot`` (config, run, outcome, metrics, disturbances).
"""

from .controller import DecouplingTrotController, TrotTelemetry
from .params import GaitParams, RobotGeometry, VmcGains
from .trot import (
    CONTROLLERS,
    DISTURBANCES,
    PARAMETERS,
    ROBOT,
    TrotConfig,
    TrotResult,
    evaluation_index,
    run_job,
    run_trot,
    scenario_from_dict,
)

__all__ = [
    "CONTROLLERS",
    "DISTURBANCES",
    "PARAMETERS",
    "ROBOT",
    "DecouplingTrotController",
    "GaitParams",
    "RobotGeometry",
    "TrotConfig",
    "TrotResult",
    "TrotTelemetry",
    "VmcGains",
    "evaluation_index",
    "run_job",
    "run_trot",
    "scenario_from_dict",
]
