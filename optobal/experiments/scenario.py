"""A pendulum-impact scenario: one frozen, validated description of one run."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from optobal.errors import ConfigError
from optobal.experiments.controllers import CONTROLLERS
from optobal.robots import coman
from optobal.runs.disturbance import Disturbance
from optobal.runs.identity import ScenarioIdentity
from optobal.sim.scene import PendulumConfig

#: Paper 003 sec. V-A: "ball heights of 73, 77, 81, 85, 89 cm" for an impact "at the robot's
#: CoM (at approximately 68 cm)". Two readings (docs/balance.md, "The two readings of sec. V-A"):
#: A: 68 cm is the impact height, the drops are 5 to 21 cm (impact speeds 0.99-2.03 m/s);
#: B: the heights are the ball's above the floor and the impact is at our model's CoM,
#: ~0.54 m (0.538 centred, 0.543 at zero), so the drops are 19 to 35 cm (1.93-2.62 m/s).
LEVEL_NAMES = ("low", "low-moderate", "moderate", "high-moderate", "high")
PAPER_RELEASE_HEIGHTS_M = (0.73, 0.77, 0.81, 0.85, 0.89)
PAPER_IMPACT_HEIGHT_M = 0.68
MODEL_IMPACT_HEIGHT_M = 0.54
READINGS: dict[str, float] = {"A": PAPER_IMPACT_HEIGHT_M, "B": MODEL_IMPACT_HEIGHT_M}
LEVELS_BY_READING: dict[str, dict[str, float]] = {
    reading: {
        name: round(h - impact, 3)
        for name, h in zip(LEVEL_NAMES, PAPER_RELEASE_HEIGHTS_M, strict=True)
    }
    for reading, impact in READINGS.items()
}
#: Reading A's drop heights by level: the default (0.05, 0.09, 0.13, 0.17, 0.21 m).
LEVELS: dict[str, float] = LEVELS_BY_READING["A"]
#: The level of a run that names neither a level nor a drop height (the middle one).
DEFAULT_LEVEL = "moderate"
ROBOTS = ("coman",)

#: Where each controller stands with `stance="paper"` (docs/balance.md, "Stances", quotes
#: the lines): the fixed-gain robots "in a fixed pose about the zero position" (sec. V-A,
#: Fig. 6-7); the scheme from the same pose, leaning when triggered (sec. V-A, Fig. 8);
#: blind balancing with its CoP "equidistant from both of the support polygon's edges"
#: (sec. III-B).
PAPER_STANCE: dict[str, str] = {
    "vision": "zero",
    "oracle": "zero",
    "blind": "centred",
    "fixed-high": "zero",
    "fixed-low": "zero",
}
#: `stance` values: "paper" (per controller, above) or one of the robot's stances for all.
STANCES = ("paper", *coman.STANCE_KEYS)


@dataclass(frozen=True)
class PendulumPreset:
    """A named pendulum: rod, ball, and why (`PENDULUM_PRESETS`)."""

    rod_length_m: float
    ball_mass_kg: float
    ball_radius_m: float
    about: str

    def fields(self) -> dict[str, float]:
        """The Scenario fields this preset sets."""
        return {
            "rod_length_m": self.rod_length_m,
            "ball_mass_kg": self.ball_mass_kg,
            "ball_radius_m": self.ball_radius_m,
        }


#: Ceiling height of the paper's lab [m]: "a ball pendulum attached to the lab's ceiling"
#: (sec. V-A) gives no height; 2.5 m is the usual minimum clear height of a laboratory or
#: work room (the issue's 2.5-2.6 m), and with the ball at the robot's CoM (~0.54 m) the rod
#: is 2.0 m: the pivot is reported with every run (2.54 m).
PAPER_CEILING_HEIGHT_M = 2.54
PAPER_ROD_LENGTH_M = 2.0
#: The paper preset's ball [kg]: the smallest mass on a 0.5 kg grid at which fixed-high,
#: standing at `zero`, falls at the low level in the majority of 5 seeds (the paper's own
#: constraint: fixed gains fall "even at low magnitude impacts"), with the 2.0 m rod and
#: reading A. Chosen by `scripts/reproduce_paper003.py`'s map (docs/results_paper003.md
#: shows the map and checks this value against it); never by the scheme's success.
PAPER_BALL_MASS_KG = 10.0
PENDULUM_PRESETS: dict[str, PendulumPreset] = {
    "paper": PendulumPreset(
        PAPER_ROD_LENGTH_M,
        PAPER_BALL_MASS_KG,
        0.1,
        "paper 003 sec. V-A: a ceiling pivot (2.54 m), rod 2.0 m, the smallest ball that "
        "fells fixed-high at the low level",
    ),
    "dysturbance": PendulumPreset(
        1.0, 3.5, 0.1, "the Eurobench Dysturbance pendulum impactor: rod 1.0 m, 3.5 kg"
    ),
    "rod1m-6kg": PendulumPreset(
        1.0, 6.0, 0.1, "optobal's first default: rod 1.0 m, 6 kg (docs/results_paper003.md)"
    ),
}
DEFAULT_PRESET = "paper"
#: optobal's first default scenario (before the paper preset): rod 1 m, 6 kg, every
#: controller centred. Kept for comparison (docs/results_paper003.md's last section).
PREVIOUS_DEFAULT: dict[str, float | str] = {
    **PENDULUM_PRESETS["rod1m-6kg"].fields(),
    "stance": "centred",
}

#: Perception estimators (`perception.pipeline.PipelineConfig.estimator`): the constant-
#: acceleration Kalman filter, the paper's five-frame differences, and the pendulum-
#: constrained filter (knows the rod length: `rod_length_m`, like the ball's mass).
ESTIMATORS = ("kf", "finite-diff", "pendulum")


def level_drop_height(level: str, reading: str = "A") -> float:
    """The drop height [m] of a paper level under a reading of sec. V-A."""
    if reading not in LEVELS_BY_READING:
        raise ConfigError(f"reading={reading!r}: allowed values are {', '.join(READINGS)}")
    try:
        return LEVELS_BY_READING[reading][level]
    except KeyError:
        raise ConfigError(f"level={level!r}: allowed values are {', '.join(LEVELS)}") from None


def preset_of(scenario: Scenario) -> str | None:
    """The name of the pendulum preset `scenario`'s rod and ball match, if any."""
    for name, preset in PENDULUM_PRESETS.items():
        if all(getattr(scenario, k) == v for k, v in preset.fields().items()):
            return name
    return None


@dataclass(frozen=True)
class Scenario(Disturbance, ScenarioIdentity):
    """Everything that defines one pendulum-impact run (SI units).

    The disturbance fields come from `optobal.runs.disturbance.Disturbance`.
    duration_s: total simulated time, the hold before the release (onset_s) included.
    """

    #: The humanoid's disturbance is the ball pendulum (`Disturbance`): the drop height
    #: is required (or a paper level sets it, `at_level`); the preset gives the ball.
    DISTURBANCES: ClassVar[tuple[str, ...]] = ("ball",)
    #: How its world puts the ball in (`optobal.runs.disturbance`).
    BALL_RELEASES: ClassVar[tuple[str, ...]] = ("swing",)
    ball_release: str = field(default="swing", kw_only=True)

    controller: str
    drop_height_m: float = field(kw_only=True)
    robot: str = "coman"
    ball_mass_kg: float = field(
        default=PENDULUM_PRESETS[DEFAULT_PRESET].ball_mass_kg, kw_only=True
    )
    ball_radius_m: float = field(
        default=PENDULUM_PRESETS[DEFAULT_PRESET].ball_radius_m, kw_only=True
    )
    rod_length_m: float = field(
        default=PENDULUM_PRESETS[DEFAULT_PRESET].rod_length_m, kw_only=True
    )
    #: The ball is held at its release angle this long while the robot settles (and,
    #: with vision, the background model is learned), then released: the onset [s].
    onset_s: float = field(default=0.5, kw_only=True)
    #: A hand-released pendulum: `RELEASE_HEIGHT_SIGMA_M`, `RELEASE_PHASE_MAX_S`.
    release_jitter: bool = field(default=True, kw_only=True)
    seed: int = 0
    duration_s: float = 3.5
    level: str | None = field(default=None)
    scene: str | None = None  # pendulum scene file; None = the robot's scene_pendulum.xml
    #: Perception: estimates reach the controller this long after the frame's capture [s]
    #: (default one frame at 25 fps, as the paper's ~35 ms pipeline); frames are dropped
    #: with probability frame_drop; camera_noise applies the depth and RGB noise models.
    latency_s: float = coman.CAMERA_FRAME_PERIOD_S
    frame_drop: float = 0.0
    camera_noise: bool = True
    #: The pendulum-constrained filter by default: it knows the impactor's rod length as
    #: the controller knows its mass, and it predicts t_B within ~3 ms at 0.3 s to go
    #: where constant acceleration errs by 30-47 ms (docs/perception.md).
    estimator: str = "pendulum"
    #: Where the robot stands: "paper" (each controller where paper 003 puts it,
    #: `PAPER_STANCE`), or "zero" / "centred" for every controller (`coman.STANCE_KEYS`).
    stance: str = "paper"
    #: Which reading of sec. V-A's heights `level` refers to (`LEVELS_BY_READING`).
    reading: str = "A"

    def __post_init__(self) -> None:
        if self.robot not in ROBOTS:
            raise ConfigError(f"robot={self.robot!r}: allowed values are {', '.join(ROBOTS)}")
        if self.controller not in CONTROLLERS:
            raise ConfigError(
                f"controller={self.controller!r}: allowed values are {', '.join(CONTROLLERS)}"
            )
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"seed={self.seed!r}: must be an integer >= 0")
        if self.stance not in STANCES:
            raise ConfigError(f"stance={self.stance!r}: allowed values are {', '.join(STANCES)}")
        if self.reading not in READINGS:
            raise ConfigError(f"reading={self.reading!r}: allowed values are {', '.join(READINGS)}")
        self.validate_disturbance()
        if not (math.isfinite(self.onset_s) and 0.0 <= self.onset_s <= 10.0):
            raise ConfigError(f"onset_s={self.onset_s!r}: allowed range [0, 10] s")
        if not (math.isfinite(self.duration_s) and self.onset_s < self.duration_s <= 120.0):
            raise ConfigError(
                f"duration_s={self.duration_s!r}: allowed range (onset_s={self.onset_s}, 120] s"
            )
        if self.level is not None:
            expected = level_drop_height(self.level, self.reading)
            if not math.isclose(self.drop_height_m, expected, abs_tol=1e-9):
                raise ConfigError(
                    f"level={self.level!r}: its drop height under reading {self.reading} is "
                    f"{expected:g} m, not drop_height_m={self.drop_height_m!r}"
                )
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
        """The scenario of a paper level (under ``reading``, default A)."""
        drop = level_drop_height(level, kwargs.get("reading", "A"))
        return cls(controller=controller, drop_height_m=drop, level=level, **kwargs)

    @property
    def robot_stance(self) -> str:
        """The stance the robot stands in for this run (`coman.STANCE_KEYS`)."""
        return PAPER_STANCE[self.controller] if self.stance == "paper" else self.stance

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
