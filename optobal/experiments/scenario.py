"""A pendulum-impact scenario: one frozen, validated description of one run."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from optobal.errors import ConfigError
from optobal.experiments.identity import ScenarioIdentity
from optobal.robots import coman
from optobal.sim.scene import PendulumConfig

#: Paper 003 section V: releases at 73, 77, 81, 85, 89 cm for an impact at ~68 cm,
#: i.e. drop heights of 5 to 21 cm in 4 cm steps (impact speeds 0.99 to 2.03 m/s).
LEVELS: dict[str, float] = {
    "low": 0.05,
    "low-moderate": 0.09,
    "moderate": 0.13,
    "high-moderate": 0.17,
    "high": 0.21,
}
ROBOTS = ("coman",)
#: Ball variants: the default 6 kg (DESIGN.md: the five levels straddle the limit of a robot
#: standing centred) and the 3.5 kg impactor of the Eurobench "Dysturbance" testbed.
BALL_MASSES_KG = {"default": 6.0, "dysturbance": 3.5}
#: Seeded release variability: a hand-released pendulum repeats its height to a few mm
#: (sigma 2 mm) and the release falls anywhere in a camera frame period (40 ms).
RELEASE_HEIGHT_SIGMA_M = 0.002
RELEASE_PHASE_MAX_S = 0.040
#: Perception estimators (`perception.pipeline.PipelineConfig.estimator`): the constant-
#: acceleration Kalman filter, the paper's five-frame differences, and the pendulum-
#: constrained filter (knows the rod length: `rod_length_m`, like the ball's mass).
ESTIMATORS = ("kf", "finite-diff", "pendulum")


def level_drop_height(level: str) -> float:
    try:
        return LEVELS[level]
    except KeyError:
        raise ConfigError(f"level={level!r}: allowed values are {', '.join(LEVELS)}") from None


@dataclass(frozen=True)
class Scenario(ScenarioIdentity):
    """Everything that defines one pendulum-impact run (SI units).

    hold_s: the ball is held at its release angle this long while the robot settles
    (and, with vision, the background model is learned), then released.
    duration_s: total simulated time, hold included.
    """

    controller: str
    drop_height_m: float
    robot: str = "coman"
    ball_mass_kg: float = BALL_MASSES_KG["default"]
    ball_radius_m: float = 0.1
    rod_length_m: float = 1.0
    azimuth_deg: float = 0.0
    seed: int = 0
    hold_s: float = 0.5
    duration_s: float = 3.5
    level: str | None = field(default=None)
    scene: str | None = None  # pendulum scene file; None = the robot's scene_pendulum.xml
    #: Perception: estimates reach the controller this long after the frame's capture [s]
    #: (default one frame at 25 fps, as the paper's ~35 ms pipeline); frames are dropped
    #: with probability frame_drop; camera_noise applies the depth and RGB noise models.
    latency_s: float = 0.04
    frame_drop: float = 0.0
    camera_noise: bool = True
    #: The pendulum-constrained filter by default: it knows the impactor's rod length as
    #: the controller knows its mass, and it predicts t_B within ~3 ms at 0.3 s to go
    #: where constant acceleration errs by 30-47 ms (docs/perception.md).
    estimator: str = "pendulum"

    def __post_init__(self) -> None:
        if self.robot not in ROBOTS:
            raise ConfigError(f"robot={self.robot!r}: allowed values are {', '.join(ROBOTS)}")
        if not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"seed={self.seed!r}: must be an integer >= 0")
        if not (math.isfinite(self.hold_s) and 0.0 <= self.hold_s <= 10.0):
            raise ConfigError(f"hold_s={self.hold_s!r}: allowed range [0, 10] s")
        if not (math.isfinite(self.duration_s) and self.hold_s < self.duration_s <= 120.0):
            raise ConfigError(
                f"duration_s={self.duration_s!r}: allowed range (hold_s={self.hold_s}, 120] s"
            )
        if self.level is not None and self.level not in LEVELS:
            raise ConfigError(f"level={self.level!r}: allowed values are {', '.join(LEVELS)}")
        if not (math.isfinite(self.latency_s) and 0.0 <= self.latency_s <= 0.5):
            raise ConfigError(f"latency_s={self.latency_s!r}: allowed range [0, 0.5] s")
        if not (math.isfinite(self.frame_drop) and 0.0 <= self.frame_drop < 1.0):
            raise ConfigError(f"frame_drop={self.frame_drop!r}: allowed range [0, 1)")
        if self.estimator not in ESTIMATORS:
            raise ConfigError(
                f"estimator={self.estimator!r}: allowed values are {', '.join(ESTIMATORS)}"
            )
        _ = self.pendulum  # validates the pendulum parameters

    @classmethod
    def at_level(cls, controller: str, level: str, **kwargs) -> Scenario:
        return cls(
            controller=controller, drop_height_m=level_drop_height(level), level=level, **kwargs
        )

    @property
    def scene_path(self) -> Path:
        return Path(self.scene) if self.scene else coman.SCENE_PENDULUM_XML

    @property
    def pendulum(self) -> PendulumConfig:
        return PendulumConfig(
            drop_height_m=self.drop_height_m,
            ball_mass_kg=self.ball_mass_kg,
            ball_radius_m=self.ball_radius_m,
            rod_length_m=self.rod_length_m,
            azimuth_deg=self.azimuth_deg,
        )
