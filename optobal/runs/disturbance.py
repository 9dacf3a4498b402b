"""One disturbance vocabulary for every robot, embedded in every robot's scenario.

`Disturbance` is a frozen keyword-only dataclass mixin: each robot's scenario inherits it,
so these fields are columns of every row (``scenario.drop_height_m``, ...) and sweeps,
comparisons and reports read every robot alike. A robot re-declares a field to give it
its own default (``ball_mass_kg: float = field(default=2.08, kw_only=True)``, stated in
its facts module) and narrows `DISTURBANCES` to the kinds it supports.

Kinds:

- ``ball``: a ball pendulum. ``drop_height_m`` is the ball's release height above its
  lowest point (its impact speed is sqrt(2 g dh), `impact_speed_m_s`); ``ball_mass_kg``,
  ``ball_radius_m``, ``rod_length_m`` (pivot to ball centre); ``release_jitter``: the
  release repeats its height and phase only as well as a hand does (the robot's runner
  states the sigmas), else exactly. ``ball_release``: ``swing`` releases the ball at rest
  from its drop height, so it swings in (and a camera sees it coming); ``bottom`` puts
  it at the bottom of its swing moving at the impact speed (`optobal.sim.disturbance`).
  A robot narrows `BALL_RELEASES` to what its world does.
- ``push``: a force on the trunk for ``push_duration_s``, given as an impulse
  ``push_impulse_n_s`` [N s] (a constant force impulse / duration) or as a force
  ``push_force_n`` [N] (the robot's runner states its profile); exactly one of the two.
- ``block``: a hand holds the trunk where it is for ``push_duration_s`` (a constraint,
  not a given force: its force is measured; the robot's runner states its model). Paper
  001's Experiment #3; a robot that does not model it leaves it out of `DISTURBANCES`.
- ``none``.

``azimuth_deg`` is where the disturbance comes from, in the world frame: 0 = ahead
(+x, a frontal hit), 90 = the left (+y); a push pushes away from there. ``onset_s`` is
when it starts (the ball's release or placement, the push's first instant).

Scene files carry no disturbance masses: the mass is always this scenario value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from optobal.errors import invalid
from optobal.runs.units import GRAVITY_M_S2

#: Every disturbance kind a scenario can name.
DISTURBANCE_KINDS = ("ball", "push", "block", "none")
#: Every way a ball can be put in (module docstring).
BALL_RELEASE_KINDS = ("bottom", "swing")


def _finite_at_least(name: str, value: object, low: float, unit: str) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise invalid(name, value, f"a number >= {low:g} {unit}")
    if not (math.isfinite(value) and value >= low):
        raise invalid(name, value, f"a finite number >= {low:g} {unit}")


@dataclass(frozen=True, kw_only=True)
class Disturbance:
    """The disturbance fields of a scenario (module docstring). Validated by
    `validate_disturbance`, which each robot's ``__post_init__`` calls."""

    #: The kinds this robot supports (a robot narrows it).
    DISTURBANCES: ClassVar[tuple[str, ...]] = DISTURBANCE_KINDS
    #: The ball releases this robot's world does (a robot narrows it).
    BALL_RELEASES: ClassVar[tuple[str, ...]] = BALL_RELEASE_KINDS

    disturbance: str = "ball"
    azimuth_deg: float = 0.0
    onset_s: float = 0.5
    drop_height_m: float = 0.13
    ball_mass_kg: float = 6.0
    ball_radius_m: float = 0.1
    rod_length_m: float = 1.0
    release_jitter: bool = False
    ball_release: str = "bottom"
    push_impulse_n_s: float | None = None
    push_force_n: float | None = None
    push_duration_s: float = 0.1

    def validate_disturbance(self) -> None:
        """Raise ConfigError naming the first field out of its range."""
        if self.disturbance not in self.DISTURBANCES:
            raise invalid(
                "disturbance",
                self.disturbance,
                f"allowed values are {', '.join(self.DISTURBANCES)}",
            )
        if self.ball_release not in self.BALL_RELEASES:
            raise invalid(
                "ball_release",
                self.ball_release,
                f"allowed values are {', '.join(self.BALL_RELEASES)}",
            )
        if not (isinstance(self.azimuth_deg, int | float) and math.isfinite(self.azimuth_deg)):
            raise invalid("azimuth_deg", self.azimuth_deg, "a finite angle [deg]")
        _finite_at_least("onset_s", self.onset_s, 0.0, "s")
        _finite_at_least("drop_height_m", self.drop_height_m, 0.0, "m")
        for name in ("ball_mass_kg", "ball_radius_m", "rod_length_m", "push_duration_s"):
            value = getattr(self, name)
            _finite_at_least(name, value, 0.0, "")
            if value == 0.0:
                raise invalid(name, value, "must be > 0")
        if self.drop_height_m > self.rod_length_m:
            raise invalid(
                "drop_height_m",
                self.drop_height_m,
                f"at most the rod length rod_length_m={self.rod_length_m:g} m",
            )
        if not isinstance(self.release_jitter, bool):
            raise invalid("release_jitter", self.release_jitter, "true or false")
        given = [n for n in ("push_impulse_n_s", "push_force_n") if getattr(self, n) is not None]
        for name in given:
            _finite_at_least(name, getattr(self, name), 0.0, "")
        if self.disturbance == "push" and len(given) != 1:
            raise invalid(
                "push_impulse_n_s",
                self.push_impulse_n_s,
                "a push needs exactly one of push_impulse_n_s [N s] and push_force_n [N] "
                f"(given: {', '.join(given) or 'neither'})",
            )

    @property
    def impact_speed_m_s(self) -> float:
        """The ball's speed at the bottom of its swing, sqrt(2 g dh) [m/s]."""
        return math.sqrt(2.0 * GRAVITY_M_S2 * self.drop_height_m)

    @property
    def push_force_profile_n(self) -> float:
        """The push's constant force [N]: push_force_n, or impulse / duration."""
        if self.push_force_n is not None:
            return float(self.push_force_n)
        return float(self.push_impulse_n_s or 0.0) / self.push_duration_s

    @property
    def source_direction(self) -> np.ndarray:
        """Unit vector (3,) from the robot toward where the disturbance comes from."""
        return azimuth_direction(self.azimuth_deg)


def azimuth_direction(azimuth_deg: float) -> np.ndarray:
    """Unit vector (3,) in the horizontal plane at `azimuth_deg` from +x toward +y. At a
    multiple of 90 degrees it is an exact axis (no 6e-17 residue from cos(pi/2))."""
    quarter = azimuth_deg / 90.0
    if float(quarter).is_integer():
        x, y = ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[int(quarter) % 4]
        return np.array([x, y, 0.0])
    a = math.radians(azimuth_deg)
    return np.array([math.cos(a), math.sin(a), 0.0])
