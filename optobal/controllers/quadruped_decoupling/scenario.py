"""One trot run of the paper-000 quadruped, described by a frozen, validated scenario.

`TrotConfig` embeds the shared disturbance vocabulary (`optobal.runs.disturbance`):
``none``, ``push`` (a constant force on the trunk CoM for ``push_duration_s``, pushing
away from ``azimuth_deg``) or ``ball`` (the scaled pendulum ball coming from
``azimuth_deg``, put at the bottom of its swing beside the trunk at ``onset_s``, moving
at sqrt(2 g dh): `optobal.sim.disturbance.PendulumBall`). The controller is one axis:
``decoupling-ric`` (the paper's method) or ``decoupling`` (without region intervention
control). Every default and range of this robot's runs lives in this module.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

from optobal.errors import invalid
from optobal.robots import quadruped_decoupling as facts
from optobal.runs.disturbance import Disturbance
from optobal.runs.identity import ScenarioIdentity

from .controller import CONTROLLER_NO_RIC, CONTROLLER_RIC

ROBOT = facts.ROBOT
#: Ours (issue 20): the paper's RIC trot plus paper 003's perception trigger, which moves
#: the eq. 24 landing point so the CMPG leads the support toward the ball (`vision`).
CONTROLLER_VISION = "decoupling-ric-vision"
#: Controller name -> one line (`Job.controllers`); the first is the default.
CONTROLLERS: dict[str, str] = {
    CONTROLLER_RIC: "paper 000: 6x6 GRF decoupling + region intervention control (RIC)",
    CONTROLLER_NO_RIC: "paper 000's decoupling without region intervention control",
    CONTROLLER_VISION: "ours: decoupling-ric + head camera trigger, CMPG led toward the ball",
}
#: Controller name -> region intervention control on (how the runner builds it).
RIC_BY_CONTROLLER: dict[str, bool] = {
    CONTROLLER_RIC: True,
    CONTROLLER_NO_RIC: False,
    CONTROLLER_VISION: True,
}
#: The metric `compare` and `report` show first: the paper's headline is the average
#: speed (0.50 m/s with RIC, 0.43 without, sec. 4.2-4.4).
HEADLINE_METRIC = "average_speed_m_s"

# ---- disturbances -------------------------------------------------------------------
#: A push without a size is this impulse [N s]: 15 N s changes the 45 kg robot's speed
#: by 0.33 m/s, scaled from the humanoid's ~9 N s backward limit for 31 kg by mass and a
#: margin.
DEFAULT_PUSH_IMPULSE_N_S = 15.0
#: Pushes are a constant force on the trunk CoM over this long [s] (a shove).
DEFAULT_PUSH_DURATION_S = 0.1
#: Default drop height [m]: the humanoid's "moderate" level (impact at 1.6 m/s).
DEFAULT_DROP_HEIGHT_M = 0.13
#: Default onset [s]: mid-way through the paper's 20 s run, well into the steady trot.
DEFAULT_ONSET_S = 10.0

# ---- ranges ---------------------------------------------------------------------------
MAX_SPEED_M_S = 1.0  # the Table III S values were tuned around 0.5 m/s
MAX_DURATION_S = 120.0
MAX_JOINT_NOISE_RAD = 0.05
#: Seeded set-up error of every leg joint at the start [rad]: a robot put down by hand
#: or by a homing routine is not placed more precisely than about a milliradian.
DEFAULT_JOINT_NOISE_RAD = 0.001


@dataclass(frozen=True)
class TrotConfig(Disturbance, ScenarioIdentity):
    """One trot run (SI units). Frozen and validated; ``hash()`` is stable.

    The disturbance fields come from `optobal.runs.disturbance.Disturbance` (module
    docstring); here ``disturbance`` defaults to ``none`` and ``onset_s`` to 10 s; a push
    given neither an impulse nor a force is `DEFAULT_PUSH_IMPULSE_N_S`; the ball's mass
    defaults to the humanoid's scaled to this robot (`facts.BALL_MASS_KG`, 8.65 kg); a
    ``bottom`` ball (default) is placed, never released, so ``release_jitter`` needs
    ``swing`` (the cross-robot protocol's release, `swing`).
    controller: ``decoupling-ric``, ``decoupling`` or ``decoupling-ric-vision`` (`CONTROLLERS`).
    speed_m_s: commanded average speed V_exp, [0, 1] m/s (paper: 0.5).
    duration_s: simulated time, (0, 120] s; a disturbance's onset_s lies before its end.
    seed: seeds the start posture's joint noise (numpy Generator), integer >= 0.
    joint_noise_rad: standard deviation of the seeded start-posture error, [0, 0.05] rad.
    """

    DISTURBANCES: ClassVar[tuple[str, ...]] = ("none", "push", "ball")
    #: How its world puts the ball in (`optobal.runs.disturbance`).
    BALL_RELEASES: ClassVar[tuple[str, ...]] = ("bottom", "swing")

    controller: str = CONTROLLER_RIC
    speed_m_s: float = 0.5
    duration_s: float = 20.0
    seed: int = 0
    joint_noise_rad: float = DEFAULT_JOINT_NOISE_RAD
    robot: str = ROBOT
    disturbance: str = field(default="none", kw_only=True)
    onset_s: float = field(default=DEFAULT_ONSET_S, kw_only=True)
    drop_height_m: float = field(default=DEFAULT_DROP_HEIGHT_M, kw_only=True)
    ball_mass_kg: float = field(default=facts.BALL_MASS_KG, kw_only=True)
    ball_radius_m: float = field(default=facts.SCENE_BALL_RADIUS_M, kw_only=True)
    rod_length_m: float = field(default=facts.SCENE_ROD_LENGTH_M, kw_only=True)
    push_duration_s: float = field(default=DEFAULT_PUSH_DURATION_S, kw_only=True)

    def __post_init__(self) -> None:
        if (
            self.disturbance == "push"
            and self.push_impulse_n_s is None
            and self.push_force_n is None
        ):
            object.__setattr__(self, "push_impulse_n_s", DEFAULT_PUSH_IMPULSE_N_S)
        self.validate_disturbance()
        if self.robot != ROBOT:
            raise invalid("robot", self.robot, f"allowed value is {ROBOT}")
        if self.controller not in CONTROLLERS:
            raise invalid(
                "controller", self.controller, f"allowed values are {', '.join(CONTROLLERS)}"
            )
        if not (isinstance(self.speed_m_s, int | float) and math.isfinite(self.speed_m_s)):
            raise invalid("speed_m_s", self.speed_m_s, f"allowed range [0, {MAX_SPEED_M_S}] m/s")
        if not 0.0 <= self.speed_m_s <= MAX_SPEED_M_S:
            raise invalid("speed_m_s", self.speed_m_s, f"allowed range [0, {MAX_SPEED_M_S}] m/s")
        if not (math.isfinite(self.duration_s) and 0.0 < self.duration_s <= MAX_DURATION_S):
            raise invalid("duration_s", self.duration_s, f"allowed range (0, {MAX_DURATION_S}] s")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise invalid("seed", self.seed, "must be an integer >= 0")
        noise = self.joint_noise_rad
        if not (math.isfinite(noise) and 0.0 <= noise <= MAX_JOINT_NOISE_RAD):
            raise invalid("joint_noise_rad", noise, f"allowed range [0, {MAX_JOINT_NOISE_RAD}] rad")
        if self.disturbance != "none" and self.onset_s >= self.duration_s:
            raise invalid(
                "onset_s", self.onset_s, f"allowed range [0, duration_s={self.duration_s})"
            )
        if self.release_jitter and self.ball_release != "swing":
            raise invalid(
                "release_jitter",
                self.release_jitter,
                "a ball_release='bottom' ball is placed at the bottom of its swing, never "
                "released: allowed value is false (true needs ball_release='swing')",
            )
