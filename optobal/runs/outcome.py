"""Outcome of a run: survived, fell or diverged. Every threshold lives here, for every robot.

A diverged run (non-finite state or any MuJoCo warning) is never a survived run, and
a fall is decided from the state alone, never from the controller's opinion. The verdict
is a function of numbers (`fall_reason`, `divergence_reason`): each robot's runner reads
its trunk height, trunk tilt and sole tilts from its MuJoCo state and asks here.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum
from typing import Protocol

import numpy as np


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
#: Simulated time kept after a fall is decided [s], so figures show how it went on.
AFTER_FALL_S = 0.2


def fall_reason(
    drop_m: float,
    tilt_rad: float,
    sole_tilt_rad: Mapping[str, float] | None = None,
    drop_body: str = "pelvis",
    tilt_body: str = "torso",
) -> str | None:
    """Why a robot has fallen (None: it has not), from its trunk's drop below its reference
    height, its trunk's tilt from vertical and, for robots on soles, each sole's tilt."""
    if drop_m > FALL_PELVIS_DROP_M:
        return f"{drop_body} dropped {drop_m:.3f} m > {FALL_PELVIS_DROP_M} m"
    if tilt_rad > FALL_TORSO_TILT_RAD:
        return f"{tilt_body} tilted {tilt_rad:.2f} rad > {FALL_TORSO_TILT_RAD} rad"
    if sole_tilt_rad:
        side, tilt = max(sole_tilt_rad.items(), key=lambda kv: kv[1])
        if tilt > FALL_FOOT_TILT_RAD:
            return f"{side} foot tipped {tilt:.2f} rad > {FALL_FOOT_TILT_RAD} rad"
    return None


def divergence_reason(warnings: Mapping[str, int], finite: bool) -> str | None:
    """Why a simulation has diverged (None: it has not): a non-finite state or any MuJoCo
    warning (name -> count)."""
    if not finite:
        return "non-finite state"
    if warnings:
        return "MuJoCo warning: " + ", ".join(f"{k} x{v}" for k, v in warnings.items())
    return None


class StandingState(Protocol):
    """What `OutcomeDetector.check` reads of a robot state (`optobal.sim.state.RobotState`)."""

    time_s: float
    qpos: np.ndarray
    com: np.ndarray
    base_position: np.ndarray
    torso_tilt_rad: float
    foot_tilt_rad: Mapping[str, float]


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

    def diverged(self, time_s: float, warnings: Mapping[str, int], finite: bool) -> Verdict | None:
        if self.verdict is not None:
            return self.verdict
        reason = divergence_reason(warnings, finite)
        if reason is not None:
            self.verdict = Verdict(Outcome.DIVERGED, reason, time_s)
        return self.verdict

    def check(self, state: StandingState) -> Verdict | None:
        if self.verdict is not None:
            return self.verdict
        if not (np.isfinite(state.qpos).all() and np.isfinite(state.com).all()):
            self.verdict = Verdict(Outcome.DIVERGED, "non-finite state", state.time_s)
            return self.verdict
        drop = self.pelvis_height_ref_m - state.base_position[2]
        reason = fall_reason(drop, state.torso_tilt_rad, state.foot_tilt_rad)
        if reason is None:
            return None
        self.verdict = Verdict(Outcome.FELL, reason, state.time_s)
        return self.verdict

    def final(self, time_s: float) -> Verdict:
        return self.verdict or Verdict(Outcome.SURVIVED, "standing at the end", time_s)
