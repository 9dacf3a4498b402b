"""Pinocchio model of the robot file (rotor joints excluded): gravity, CoM, Jacobians."""

from optobal.model.pinocchio_model import RobotModel

__all__ = ["RobotModel"]
