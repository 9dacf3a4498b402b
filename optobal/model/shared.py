"""One Pinocchio model per robot file and process (building one takes ~50 ms)."""

from __future__ import annotations

from functools import lru_cache

from optobal.model.pinocchio_model import RobotModel
from optobal.robots import coman


@lru_cache(maxsize=2)
def robot_model(robot: str = "coman") -> RobotModel:
    """The Pinocchio model of `robot`, built once per process."""
    if robot != "coman":
        raise ValueError(f"robot={robot!r}: only the humanoid has a Pinocchio model")
    return RobotModel(coman.ROBOT_XML)
