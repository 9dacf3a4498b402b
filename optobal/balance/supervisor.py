"""The supervisor of paper 003 (sections III-IV): one small state machine.

    idle -> tracking -> leaning -> braced -> absorbing -> recovering -> settled

- idle: balanced posture (CoP at the polygon centre), nominal stiffness.
- tracking: a ball estimate whose predicted path reaches the robot (threat test); each
  estimate gives t_B (eq. 15) and the CoM target (eq. 12-14); the lean is triggered at
  the first estimate where t_res >= gamma_M t_B (eq. 16-17, READINGS.md).
- leaning: the reference is the lean posture, nominal stiffness (fast, as calibrated).
- braced: the lean is reached; stiffness drops to k_P,min (eq. 24-25): lowering gains
  never injects energy (eq. 10).
- absorbing: E_SGN > 0 (eq. 18): the impact is pushing energy in; stiffness stays low.
- recovering: E_SGN < 0: the reference returns to the balanced posture and stiffness
  rises toward k_P,max (eq. 20-22) only where the error is near zero (eq. 19), at a rate
  that keeps eq. 10 (the caller applies `rate_limited_stiffness`).
- settled: the stiffness is back and the CoM is still.

Blind balancing runs the same machine without ball input: idle -> absorbing on E_SGN > 0.
A track lost before the impact falls back to blind (logged). Every transition is logged
with its time and cause. The supervisor decides *what*; the scheme controller
(`optobal.balance.scheme`) turns it into joint references and gains.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum

from optobal.control.trigger import trigger_condition, validate_gamma_m
from optobal.errors import ConfigError


class Mode(StrEnum):
    IDLE = "idle"
    TRACKING = "tracking"
    LEANING = "leaning"
    BRACED = "braced"
    ABSORBING = "absorbing"
    RECOVERING = "recovering"
    SETTLED = "settled"


class Posture(StrEnum):
    BALANCED = "balanced"
    LEAN = "lean"


class Stiffness(StrEnum):
    NOMINAL = "nominal"  # the standing stiffness
    LOW = "low"  # k_P,min
    RISING = "rising"  # toward k_P,max, rate limited


@dataclass(frozen=True)
class SupervisorConfig:
    """Thresholds of the state machine (SI units), each justified where it is set."""

    #: Safety margin of eq. 17, 0 < gamma_M < 1: trigger when t_res >= gamma_M t_B.
    gamma_m: float = 0.8
    #: Lean reached when the CoM is this close to its target [m] (1 cm: 5 % of the sole).
    lean_reached_m: float = 0.01
    #: |dV_T| per energy sample below this counts as no change [J]: quiet standing drifts
    #: by < 1 mJ per 10 ms; a pendulum impact puts in joules within tens of ms.
    energy_deadband_j: float = 0.02
    #: Consecutive converging samples (E_SGN < 0) before recovering starts.
    converging_samples: int = 3
    #: Settled when the CoM moves slower than this [m/s] with the stiffness restored.
    settled_speed_mps: float = 0.02
    #: A track that gives no estimate for this long is lost [s] (five camera frames).
    track_timeout_s: float = 0.2
    #: The lean is over when the predicted impact is this long past without an energy rise
    #: [s]: a slow ball hitting a robot that moves toward it takes energy out (E_SGN < 0),
    #: so the impact is not always seen in V_T; the contact itself lasts tens of ms.
    impact_grace_s: float = 0.15

    def __post_init__(self) -> None:
        try:
            validate_gamma_m(self.gamma_m)
        except ValueError as err:
            raise ConfigError(str(err)) from err
        for name in ("lean_reached_m", "energy_deadband_j", "settled_speed_mps", "track_timeout_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"SupervisorConfig.{name}={value!r}: must be finite and > 0")
        if self.converging_samples < 1:
            raise ConfigError(
                f"SupervisorConfig.converging_samples={self.converging_samples!r}: must be >= 1"
            )


@dataclass(frozen=True)
class Transition:
    time_s: float
    source: Mode
    target: Mode
    cause: str


@dataclass(frozen=True)
class Threat:
    """What the scheme computed from one ball estimate (all along the approach axis)."""

    time_to_impact_s: float  # t_B, eq. 15 [s] (inf: never arrives)
    t_res_s: float  # calibrated time to reach the lean posture [s]
    reaches_robot: bool  # the predicted path passes through the robot


@dataclass
class Supervisor:
    config: SupervisorConfig = field(default_factory=SupervisorConfig)
    vision: bool = True
    mode: Mode = Mode.IDLE
    posture: Posture = Posture.BALANCED
    stiffness: Stiffness = Stiffness.NOMINAL
    transitions: list[Transition] = field(default_factory=list)
    blind_fallback: bool = False
    trigger_time_s: float = math.nan
    expected_impact_s: float = math.inf
    _converging: int = 0
    _last_estimate_s: float = -math.inf

    def _go(self, time_s: float, target: Mode, cause: str) -> None:
        self.transitions.append(Transition(time_s, self.mode, target, cause))
        self.mode = target

    @property
    def predicts(self) -> bool:
        """Whether a threat's time to impact can still matter: before the impact (IDLE
        to BRACED). From ABSORBING on, `on_threat` only notes that an estimate came."""
        return self.mode in (Mode.IDLE, Mode.TRACKING, Mode.LEANING, Mode.BRACED)

    def on_threat(self, time_s: float, threat: Threat | None) -> None:
        """One ball estimate (vision or oracle) was delivered at `time_s`; None = no ball."""
        if not self.vision or self.blind_fallback:
            return
        if threat is not None:
            self._last_estimate_s = time_s
        if (
            self.mode in (Mode.LEANING, Mode.BRACED)
            and threat is not None
            and math.isfinite(threat.time_to_impact_s)
        ):
            self.expected_impact_s = time_s + threat.time_to_impact_s
        if self.mode is Mode.IDLE and threat is not None and threat.reaches_robot:
            self._go(time_s, Mode.TRACKING, "ball on a path that reaches the robot")
        if self.mode is not Mode.TRACKING or threat is None:
            return
        if not threat.reaches_robot:
            self._go(time_s, Mode.IDLE, "predicted path no longer reaches the robot")
        elif threat.t_res_s > 0.0 and trigger_condition(
            threat.t_res_s, threat.time_to_impact_s, self.config.gamma_m
        ):  # t_res = 0: the impact needs no lean (eq. 12-14 target = balanced): no trigger
            self.trigger_time_s = time_s
            self.expected_impact_s = time_s + threat.time_to_impact_s
            self.posture = Posture.LEAN
            self._go(
                time_s,
                Mode.LEANING,
                f"trigger: t_res {threat.t_res_s:.3f} s >= gamma_M {self.config.gamma_m} x "
                f"t_B {threat.time_to_impact_s:.3f} s",
            )

    def on_tick(
        self,
        time_s: float,
        e_sgn: int,
        lean_error_m: float,
        com_speed_mps: float,
        stiffness_restored: bool,
    ) -> None:
        """One supervisor tick: energy sign (eq. 18), lean error, CoM speed, gain state.

        lean_error_m: distance of the CoM *and* of its capture point (CoM + v / omega) from
        the lean target, the larger of the two: the lean is reached only where the robot can
        come to rest, not while it still travels toward the toe.
        """
        c = self.config
        if e_sgn < 0:
            self._converging += 1
        elif e_sgn > 0:
            self._converging = 0
        lost = time_s - self._last_estimate_s > c.track_timeout_s
        before_impact = time_s < self.expected_impact_s
        if self.mode in (Mode.TRACKING, Mode.LEANING) and lost and before_impact and e_sgn <= 0:
            self.blind_fallback = True
            self.posture = Posture.BALANCED
            self.stiffness = Stiffness.NOMINAL
            self._go(time_s, Mode.IDLE, "track lost before the impact: falling back to blind")
            return
        if self.mode in (Mode.IDLE, Mode.TRACKING, Mode.LEANING, Mode.BRACED, Mode.SETTLED) and (
            e_sgn > 0
        ):
            self.stiffness = Stiffness.LOW
            self._go(time_s, Mode.ABSORBING, "E_SGN > 0: energy rising (impact)")
            return
        if (
            self.mode in (Mode.LEANING, Mode.BRACED)
            and time_s > self.expected_impact_s + c.impact_grace_s
        ):
            self.posture = Posture.BALANCED
            self.stiffness = Stiffness.RISING
            self._go(time_s, Mode.RECOVERING, "predicted impact passed without an energy rise")
        elif self.mode is Mode.LEANING and lean_error_m <= c.lean_reached_m:
            self.stiffness = Stiffness.LOW
            self._go(time_s, Mode.BRACED, f"lean reached within {lean_error_m * 1000:.0f} mm")
        elif self.mode is Mode.ABSORBING and self._converging >= c.converging_samples:
            self.posture = Posture.BALANCED
            self.stiffness = Stiffness.RISING
            self._go(time_s, Mode.RECOVERING, f"E_SGN < 0 for {self._converging} samples")
        elif (
            self.mode is Mode.RECOVERING
            and stiffness_restored
            and com_speed_mps < c.settled_speed_mps
        ):
            self.stiffness = Stiffness.NOMINAL
            self._go(time_s, Mode.SETTLED, "stiffness restored and CoM still")

    def log(self) -> list[dict]:
        return [
            {"time_s": t.time_s, "from": str(t.source), "to": str(t.target), "cause": t.cause}
            for t in self.transitions
        ]
