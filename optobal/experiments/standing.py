"""Keep the humanoid standing with the fixed-high controller (no balancing logic).

One implementation used by the world tests (``tests/world/world_fixtures.py``) and by the
recording job (``optobal.experiments.recording``), which needs the robot upright while the
head camera films the pendulum.
"""

from __future__ import annotations

import numpy as np

from optobal.balance.fixed_gain import fixed_high
from optobal.control.base import BalanceController
from optobal.control.sea import SEAController
from optobal.model.shared import robot_model
from optobal.robots import coman
from optobal.sim.scene import PendulumConfig
from optobal.sim.state import RobotState
from optobal.sim.world import World

__all__ = ["StandingRobot", "control_step", "standing_world"]


def _sea_controller() -> SEAController:
    return SEAController(
        np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS]),
        np.array([coman.torque_limit(j) for j in coman.SEA_JOINTS]),
    )


def standing_world(
    drop_height_m: float = 0.13, **pendulum: float
) -> tuple[World, BalanceController, SEAController]:
    """A pendulum world reset with the fixed-high controller's spring preload.

    pendulum: further ``PendulumConfig`` fields (ball_mass_kg, ball_radius_m,
    rod_length_m, azimuth_deg). Returns (world, controller, SEA controller).
    """
    robot = StandingRobot.pendulum(PendulumConfig(drop_height_m, **pendulum))
    return robot.world, robot.controller, robot.sea


def control_step(world: World, controller: BalanceController, sea: SEAController) -> RobotState:
    """One 1 ms physics step under the controller; returns the state it acted on."""
    state = world.state()
    world.step(sea.command(controller.step(state), state.theta, state.dtheta))
    return state


class StandingRobot:
    """A World held upright by the fixed-high controller: ``step()`` advances 1 ms."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.controller = fixed_high()
        preload = self.controller.reset(world.state(), robot_model())
        world.reset(spring_preload=preload)
        self.sea = _sea_controller()

    @classmethod
    def pendulum(cls, config: PendulumConfig) -> StandingRobot:
        """The pendulum-impact world of ``config`` with the robot standing."""
        return cls(World.pendulum_impact(config))

    def step(self, world: World | None = None) -> RobotState:
        """One physics step (``world`` is accepted for use as a step callback)."""
        return control_step(self.world, self.controller, self.sea)
