"""One standing run of paper 004's biped: the scenario (a frozen, validated dataclass).

Disturbances (paper sec. 4, Fig. 7-8: "imposed on the front ... on the back", Fig. 8(b)
"on the side"; the paper gives no magnitude) use the shared vocabulary
(`optobal.runs.disturbance.Disturbance`): ``azimuth_deg`` is where the disturbance comes
from (0 = the front, +x; 180 = the back; 90 = the robot's left, +y, the paper's side),
``onset_s`` when it starts.

- ``push``: a constant force for ``push_duration_s`` on the body that a ray at the CoM
  height along the approach direction hits first (the trunk), pushing away from
  ``azimuth_deg``: ``push_impulse_n_s / push_duration_s`` [N] (default
  `PAPER_PUSH_IMPULSE_N_S` when neither an impulse nor a force is given), or
  ``push_force_n``. No ramps.
- ``ball``: the humanoid's pendulum ball scaled to body mass. At ``onset_s`` the ball is
  put at the bottom of its swing, centre at the CoM height, just touching the robot,
  moving toward it at sqrt(2 g dh) for the drop height dh (the state a pendulum released
  from dh reaches at its lowest point), and withdrawn 0.5 s later (caught after one hit):
  no swing, so no release to jitter (``release_jitter`` must stay false).
- ``none``: quiet standing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

from optobal.errors import invalid
from optobal.robots import biped_force_distribution as facts
from optobal.runs.disturbance import Disturbance
from optobal.runs.identity import ScenarioIdentity
from optobal.sim.scene import DEFAULT_BALL_RADIUS_M, DEFAULT_ROD_LENGTH_M

from .controller import CONTROLLERS, DEFAULT_CONTROLLER
from .params import SWING_HOLD_S

ROBOTS = (facts.ROBOT,)
#: The disturbance kinds this robot supports (of `optobal.runs.disturbance`).
DISTURBANCES = ("none", "push", "ball")

#: The paper's push [N s], as we read it, and the default impulse. Sec. 4 gives no size for
#: the disturbances of Fig. 7 ("imposed on the front ... on the back"); it states only
#: what they did: the CoM stayed within +-0.03 m and the body angles within +-0.04 rad.
#: We read the disturbance as the largest push those bounds allow, so the bound is tested
#: at its limit: the largest 0.1 s push from the front and from the back that keeps both
#: bounds (bisected by ``scripts/reproduce_paper004.py``, which checks and reports that
#: this value still is that limit), rounded down to `PAPER_PUSH_RESOLUTION_N_S`.
#: (69 N for 0.1 s: 0.32 m/s of CoM speed for this 21.4 kg robot, a firm shove by hand.)
PAPER_PUSH_IMPULSE_N_S = 6.9
#: The rounding of `PAPER_PUSH_IMPULSE_N_S` below the bisected limit [N s].
PAPER_PUSH_RESOLUTION_N_S = 0.1
#: Duration of a push's constant force [s] (a shove by hand), and its upper bound.
DEFAULT_PUSH_DURATION_S = 0.1
MAX_PUSH_DURATION_S = 1.0
#: Default drop height [m]: the humanoid's "low" level (impact at 0.99 m/s).
DEFAULT_DROP_HEIGHT_M = 0.05
#: Paper Fig. 5-7 span 8 s; the disturbances came at 4 s (back) and 5 s (front).
DEFAULT_DURATION_S = 8.0
DEFAULT_ONSET_S = 4.0
MAX_DURATION_S = 120.0
#: Seeded start-posture error of every leg joint [rad] (std): a robot put down by hand
#: or a homing routine is not placed better than a few milliradians (1 mm at the hip).
DEFAULT_JOINT_NOISE_RAD = 0.002
MAX_JOINT_NOISE_RAD = 0.05

_FLOAT_FIELDS = ("azimuth_deg", "onset_s", "drop_height_m", "ball_mass_kg", "ball_radius_m",
                 "rod_length_m", "push_duration_s", "duration_s", "joint_noise_rad")  # fmt: skip


def _finite_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


@dataclass(frozen=True)
class StandConfig(Disturbance, ScenarioIdentity):
    """One standing run of the paper-004 biped (SI units). Frozen, validated (every error a
    `ConfigError` naming the field and its range); ``hash()`` is stable.

    controller: one of `CONTROLLERS` (each is one scenario axis).
    duration_s: simulated time, (0, 120] s; the onset lies before its end (but for none).
    seed: seeds the start posture's joint noise (numpy Generator), integer >= 0.
    joint_noise_rad: standard deviation of that noise on the 12 leg joints, [0, 0.05] rad.
    The disturbance fields (module docstring) default to quiet standing, the humanoid's
    "low" ball level (0.05 m), its ball scaled to this robot (`facts.DEFAULT_BALL_MASS_KG`)
    on its 1.0 m rod, and the paper's push (`PAPER_PUSH_IMPULSE_N_S` over 0.1 s) at 4 s.
    """

    DISTURBANCES: ClassVar[tuple[str, ...]] = DISTURBANCES
    #: How its world puts the ball in (`optobal.runs.disturbance`).
    BALL_RELEASES: ClassVar[tuple[str, ...]] = ("bottom", "swing")  # swing: `swing.py`

    controller: str = DEFAULT_CONTROLLER
    duration_s: float = DEFAULT_DURATION_S
    seed: int = 0
    joint_noise_rad: float = DEFAULT_JOINT_NOISE_RAD
    robot: str = facts.ROBOT
    disturbance: str = field(default="none", kw_only=True)
    onset_s: float = field(default=DEFAULT_ONSET_S, kw_only=True)
    drop_height_m: float = field(default=DEFAULT_DROP_HEIGHT_M, kw_only=True)
    ball_mass_kg: float = field(default=facts.DEFAULT_BALL_MASS_KG, kw_only=True)
    ball_radius_m: float = field(default=DEFAULT_BALL_RADIUS_M, kw_only=True)
    rod_length_m: float = field(default=DEFAULT_ROD_LENGTH_M, kw_only=True)
    push_duration_s: float = field(default=DEFAULT_PUSH_DURATION_S, kw_only=True)

    def __post_init__(self) -> None:
        given = (self.push_impulse_n_s, self.push_force_n)
        if self.disturbance == "push" and given == (None, None):
            object.__setattr__(self, "push_impulse_n_s", PAPER_PUSH_IMPULSE_N_S)
        self.validate_disturbance()
        self._check_robot_fields()
        for name in _FLOAT_FIELDS:
            object.__setattr__(self, name, float(getattr(self, name)))
        for name in ("push_impulse_n_s", "push_force_n"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, float(getattr(self, name)))

    def _check_robot_fields(self) -> None:
        if self.robot not in ROBOTS:
            raise invalid("robot", self.robot, f"allowed values are {', '.join(ROBOTS)}")
        if self.controller not in CONTROLLERS:
            raise invalid(
                "controller", self.controller, f"allowed values are {', '.join(CONTROLLERS)}"
            )
        if not (_finite_number(self.duration_s) and 0.0 < self.duration_s <= MAX_DURATION_S):
            raise invalid("duration_s", self.duration_s, f"allowed range (0, {MAX_DURATION_S}] s")
        if self.push_duration_s > MAX_PUSH_DURATION_S:
            raise invalid(
                "push_duration_s",
                self.push_duration_s,
                f"allowed range (0, {MAX_PUSH_DURATION_S}] s",
            )
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise invalid("seed", self.seed, "must be an integer >= 0")
        noise = self.joint_noise_rad
        if not (_finite_number(noise) and 0.0 <= noise <= MAX_JOINT_NOISE_RAD):
            raise invalid("joint_noise_rad", noise, f"allowed range [0, {MAX_JOINT_NOISE_RAD}] rad")
        if self.disturbance != "none" and self.onset_s >= self.duration_s:
            raise invalid(
                "onset_s", self.onset_s, f"allowed range [0, duration_s={self.duration_s:g}) s"
            )
        if self.ball_release == "swing" and self.onset_s < SWING_HOLD_S:
            raise invalid(
                "onset_s",
                self.onset_s,
                f"at least {SWING_HOLD_S:g} s for a swing release (held in view until then)",
            )
        if self.release_jitter and self.ball_release == "bottom":
            raise invalid(
                "release_jitter",
                self.release_jitter,
                "must be false: this robot's ball is put at the bottom of its swing, not released",
            )

    @property
    def disturbed(self) -> bool:
        """Whether anything disturbs the robot (a push or a ball)."""
        return self.disturbance != "none"
