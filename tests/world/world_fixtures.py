"""Shared helpers for the world tests: a standing run with the fixed-high controller."""

from __future__ import annotations

import numpy as np

from optobal.balance.fixed_gain import fixed_high
from optobal.control.sea import SEAController
from optobal.experiments.runner import robot_model
from optobal.robots import coman
from optobal.sim.scene import PendulumConfig
from optobal.sim.world import World


def standing_world(drop_height_m: float = 0.13, **pendulum) -> tuple[World, object, SEAController]:
    world = World.pendulum_impact(PendulumConfig(drop_height_m, **pendulum))
    controller = fixed_high()
    preload = controller.reset(world.state(), robot_model())
    world.reset(spring_preload=preload)
    sea = SEAController(
        np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS]),
        np.array([coman.torque_limit(j) for j in coman.SEA_JOINTS]),
    )
    return world, controller, sea


def control_step(world: World, controller, sea: SEAController):
    state = world.state()
    world.step(sea.command(controller.reference(state), state.theta, state.dtheta))
    return state
