"""Outcome of a run: survived, fell or diverged. Every threshold lives here.

A diverged run (non-finite state or any MuJoCo warning) is never a survived run, and
a fall is decided from the state alone, never from the controller's opinion.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from optobal.sim.state import RobotState


class Outcome(StrEnum):
    SURVIVED = "survived"
    FELL = "fell"
    DIVERGED = "diverged"


#: Pelvis drop below its height at release [m]. Standing, the pelvis moves a few cm at
#: most; 0.15 m needs the knees folded from 0.3 to ~1.3 rad: the robot is collapsing.
FALL_PELVIS_DROP_M = 0.15
#: Torso tilt from vertical [rad]. At 0.5 rad the CoM (0.54 m high) projects ~0.26 m from
#: the ankles, twice the toe length: no ankle or hip strategy brings it back.
FALL_TORSO_TILT_RAD = 0.5
#: Sole tilt from horizontal [rad]. Rotating about an edge the whole robot tips; its static
#: tipping angle about the heel is atan(0.07 / 0.54) = 0.13 rad (toe: 0.18 rad), so
#: past 0.25 rad the CoM is beyond the edge and still gaining speed: a fall.
FALL_FOOT_TILT_RAD = 0.25


@dataclass(frozen=True)
class Verdict:
    outcome: Outcome
    reason: str
    time_s: float


class OutcomeDetector:
    """Watches states; the first fall or divergence decides the run."""

    def __init__(self, pelvis_height_ref_m: float) -> None:
        self.pelvis_height_ref_m = pelvis_height_ref_m
        self.verdict: Verdict | None = None

    def diverged(self, time_s: float, warnings: dict[str, int], finite: bool) -> Verdict | None:
        if self.verdict is not None:
            return self.verdict
        if not finite:
            self.verdict = Verdict(Outcome.DIVERGED, "non-finite state", time_s)
        elif warnings:
            names = ", ".join(f"{k} x{v}" for k, v in warnings.items())
            self.verdict = Verdict(Outcome.DIVERGED, f"MuJoCo warning: {names}", time_s)
        return self.verdict

    def check(self, state: RobotState) -> Verdict | None:
        if self.verdict is not None:
            return self.verdict
        # ndarray.all: half the cost of np.all's dispatch
        if not (np.isfinite(state.qpos).all() and np.isfinite(state.com).all()):
            self.verdict = Verdict(Outcome.DIVERGED, "non-finite state", state.time_s)
            return self.verdict
        drop = self.pelvis_height_ref_m - state.base_position[2]
        if drop > FALL_PELVIS_DROP_M:
            reason = f"pelvis dropped {drop:.3f} m > {FALL_PELVIS_DROP_M} m"
        elif state.torso_tilt_rad > FALL_TORSO_TILT_RAD:
            reason = f"torso tilted {state.torso_tilt_rad:.2f} rad > {FALL_TORSO_TILT_RAD} rad"
        else:
            side, tilt = max(state.foot_tilt_rad.items(), key=lambda kv: kv[1])
            if tilt <= FALL_FOOT_TILT_RAD:
                return None
            reason = f"{side} foot tipped {tilt:.2f} rad > {FALL_FOOT_TILT_RAD} rad"
        self.verdict = Verdict(Outcome.FELL, reason, state.time_s)
        return self.verdict

    def final(self, time_s: float) -> Verdict:
        return self.verdict or Verdict(Outcome.SURVIVED, "standing at the end", time_s)
