"""Paper 000: quadruped trot by six-dimensional force decoupling with region intervention.

Modules: ``params`` (Table I-III), ``kinematics`` (eq. 7-8, Jacobians), ``decoupling``
(eq. 3, 6, 9-13, 31), ``gait`` (eq. 24-30), ``state`` (the typed robot state the
controller reads), ``controller`` (one control period), ``scenario`` (`TrotConfig`, the
controllers), ``metrics`` (sec. 4, eq. 33), ``trot`` (the run: scene, disturbances,
episode hooks, outcome), ``job`` and ``command`` (the framework's job, ``trot``), and
``figures``. The robot's facts: `optobal.robots.quadruped_decoupling`.
"""

from .controller import DecouplingTrotController, TrotTelemetry
from .metrics import evaluation_index
from .params import GaitParams, RobotGeometry, VmcGains
from .scenario import CONTROLLERS, ROBOT, TrotConfig
from .state import StateReader, TrotState
from .trot import TrotResult, run_trot
from .vision import VisionTrotRun  # registers decoupling-ric-vision's run

__all__ = [
    "CONTROLLERS",
    "ROBOT",
    "DecouplingTrotController",
    "GaitParams",
    "RobotGeometry",
    "StateReader",
    "TrotConfig",
    "TrotResult",
    "TrotState",
    "TrotTelemetry",
    "VisionTrotRun",
    "VmcGains",
    "evaluation_index",
    "run_trot",
]
