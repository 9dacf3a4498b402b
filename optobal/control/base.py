"""The interface every humanoid balance controller implements, and its ball-aware extension.

A controller reads the typed `RobotState` and returns a `JointReference` for the SEA
controller (eq. 5); it never touches MuJoCo. The protocol is the project's one controller
protocol: `reset` once on a standing state, then `step` on each control step. `reset`
returns the spring preload the world should start with, so a run begins at rest in the
controller's posture.

A controller that also wants the approach geometry and ball estimates (paper 003's scheme)
is a `BallAwareController`: the runner calls `configure` before `reset` and, when
`uses_ball_estimates(controller)`, feeds it each estimate with `observe` before the `step`
of that control step.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from optobal.control.sea import JointReference
from optobal.model import RobotModel
from optobal.robots import coman
from optobal.sim.state import RobotState
from perception.tracker import BallEstimate

N_SEA = len(coman.SEA_JOINTS)


def hold_torque(model: RobotModel, state: RobotState) -> NDArray[np.float64]:
    """Contact-consistent gravity torques (12,) of the SEA joints at `state`'s posture."""
    q = model.configuration(state.base_position, state.base_quat_wxyz, state.q)
    return model.contact_consistent_gravity(q)[:N_SEA]


class BalanceController(ABC):
    """reset once on a standing state, then one `step` per control step."""

    name: str = "abstract"

    @abstractmethod
    def reset(self, state: RobotState, model: RobotModel) -> NDArray[np.float64]:
        """Prepare for a run from `state` (home); return the spring preload (12,) [N m]."""

    @abstractmethod
    def step(self, state: RobotState) -> JointReference:
        """The SEA reference for this control step."""

    def telemetry(self) -> dict[str, float]:
        """Scalars worth logging each step (gains, energies, supervisor state)."""
        return {}


@dataclass(frozen=True)
class ObjectModel:
    """What the robot assumes about the incoming object (paper 003: m_o is known)."""

    mass_kg: float
    radius_m: float


@dataclass(frozen=True)
class ImpactGeometry:
    """The approach seen from the robot: unit direction toward the ball (horizontal) and the
    plane its centre crosses at contact (point on it, normal = direction)."""

    direction: NDArray[np.float64]  # (3,)
    contact_plane_point: NDArray[np.float64]  # (3,)


@runtime_checkable
class BallAwareController(Protocol):
    """A balance controller that is told the approach and may be fed ball estimates."""

    #: Whether the runner should feed this controller ball estimates (`observe`): True for
    #: the scheme with vision or the oracle, False for blind balancing.
    uses_ball_estimates: bool

    def configure(self, geometry: ImpactGeometry, obj: ObjectModel) -> None:
        """The approach and the object, once, before `reset`."""

    def observe(self, time_s: float, estimate: BallEstimate | None, state: RobotState) -> None:
        """A ball estimate delivered at `time_s` (after the perception latency), with the
        robot's state at that moment; None: the perception saw no ball."""


def uses_ball_estimates(controller: object) -> bool:
    """Whether `controller` is a `BallAwareController` that wants ball estimates."""
    return isinstance(controller, BallAwareController) and bool(controller.uses_ball_estimates)
