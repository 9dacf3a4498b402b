"""The interface every humanoid balance controller implements.

A controller reads the typed `RobotState` and returns a `JointReference` for the SEA
controller (eq. 5); it never touches MuJoCo. `reset` returns the spring preload the
world should start with, so a run begins at rest in the controller's posture.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
from numpy.typing import NDArray

from optobal.control.sea import JointReference
from optobal.model import RobotModel
from optobal.robots import coman
from optobal.sim.state import RobotState

N_SEA = len(coman.SEA_JOINTS)


def hold_torque(model: RobotModel, state: RobotState) -> NDArray[np.float64]:
    """Contact-consistent gravity torques (12,) of the SEA joints at `state`'s posture."""
    q = model.configuration(state.base_position, state.base_quat_wxyz, state.q)
    return model.contact_consistent_gravity(q)[:N_SEA]


class BalanceController(ABC):
    """reset once on a standing state, then one `reference` per control step (1 kHz)."""

    name: str = "abstract"

    @abstractmethod
    def reset(self, state: RobotState, model: RobotModel) -> NDArray[np.float64]:
        """Prepare for a run from `state` (home); return the spring preload (12,) [N m]."""

    @abstractmethod
    def reference(self, state: RobotState) -> JointReference:
        """The SEA reference for this control step."""

    def telemetry(self) -> dict[str, float]:
        """Scalars worth logging each step (gains, energies, supervisor state)."""
        return {}
