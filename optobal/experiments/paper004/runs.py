"""The runs of the paper-004 reproduction: the headline runs and the bisections.

`run_cases` runs quiet standing and the paper's disturbances (and their variants) on the
paper's timing; `run_limits` bisects the largest disturbance that passes each criterion
(majority of seeds per step). Both return the runs' results for `summary` and `document`.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable

from optobal.controllers.biped_force_distribution.scenario import (
    PAPER_PUSH_IMPULSE_N_S,
    StandConfig,
)
from optobal.controllers.biped_force_distribution.stand import StandResult, run_stand
from optobal.experiments.paper004.summary import (
    ABOVE_FACTOR,
    PAPER_TIMES_S,
    Limits,
    harder_label,
)

#: Where the paper's disturbances came from, as azimuths [deg]: front +x, back -x, side +y.
AZIMUTH_DEG = {"front": 0.0, "back": 180.0, "side": 90.0}
#: The bisection's two kinds: the scenario's disturbance and the field it varies.
KIND_FIELDS = {"ball": ("ball", "drop_height_m"), "push": ("push", "push_impulse_n_s")}
#: Bisection: onset and watch time of each trial [s]; the peak errors come ~0.3 s after a
#: push, and a fall shows within ~1 s of the hit.
TRIAL_ONSET_S = 0.5
TRIAL_S = 3.0
BALL_BRACKET_M = (0.0, 1.0)  # drop height: 0 to the rod length
BALL_TOL_M = 0.005
IMPULSE_BRACKET_N_S = (0.0, 20.0)
IMPULSE_TOL_N_S = 0.05


def progress(text: str) -> None:
    """A line of progress on stderr (the document goes to a file)."""
    print(text, file=sys.stderr, flush=True)


def _onset(direction: str, duration_s: float) -> float:
    """The paper's onset of ``direction``; half the run when the run is shorter (--quick)."""
    return PAPER_TIMES_S[direction] if PAPER_TIMES_S[direction] < duration_s else duration_s / 2


def _push(direction: str, duration_s: float, impulse_n_s: float, **more) -> StandConfig:
    onset = _onset(direction, duration_s)
    return StandConfig(disturbance="push", azimuth_deg=AZIMUTH_DEG[direction], onset_s=onset,
                       duration_s=duration_s, push_impulse_n_s=impulse_n_s, **more)  # fmt: skip


def run_cases(duration_s: float) -> list[tuple[str, str, StandResult]]:
    """(name, figure file, result) of each headline run, on the paper's timing."""
    p, harder = PAPER_PUSH_IMPULSE_N_S, ABOVE_FACTOR * PAPER_PUSH_IMPULSE_N_S
    front, back = _onset("front", duration_s), _onset("back", duration_s)
    ball = {"disturbance": "ball", "duration_s": duration_s}
    cases = [
        ("quiet standing", "quiet.png", StandConfig(duration_s=duration_s)),
        ("front push", "front_push.png", _push("front", duration_s, p)),
        ("back push", "back_push.png", _push("back", duration_s, p)),
        ("side push", "side_push.png", _push("side", duration_s, p)),
        (harder_label("front"), "", _push("front", duration_s, harder)),
        (harder_label("back"), "", _push("back", duration_s, harder)),
        ("front ball", "front_ball.png", StandConfig(**ball, azimuth_deg=0.0, onset_s=front)),
        ("back ball", "back_ball.png",
         StandConfig(**ball, azimuth_deg=180.0, onset_s=back)),
        ("front push, no foot force control", "",
         _push("front", duration_s, p, controller="force-distribution-no-admittance")),
    ]  # fmt: skip
    out = []
    for name, fig, config in cases:
        t0 = time.perf_counter()
        result = run_stand(config)
        progress(f"{name}: {result.outcome} ({time.perf_counter() - t0:.1f} s)")
        out.append((name, fig, result))
    return out


def _survived(result: StandResult) -> bool:
    return result.outcome == "survived"


def _within_bounds(result: StandResult) -> bool:
    return _survived(result) and result.metrics["within_paper_bounds"] == 1.0


def _within_bounds_zmp_inside(result: StandResult) -> bool:
    return _within_bounds(result) and result.metrics["zmp_inside_fraction"] == 1.0


#: Criteria of the bisection, and the (kind, direction) pairs each is bisected for.
CRITERIA: dict[str, tuple[Callable[[StandResult], bool], tuple[tuple[str, str], ...]]] = {
    "within the bound": (_within_bounds, (("push", "front"), ("push", "back"),
                                          ("push", "side"), ("ball", "front"), ("ball", "back"))),
    "within the bound, ZMP inside": (_within_bounds_zmp_inside,
                                     (("push", "front"), ("push", "back"))),
    "survived": (_survived, (("push", "front"), ("push", "back"), ("ball", "front"),
                             ("ball", "back"))),
}  # fmt: skip


def survives(
    make: Callable[[float, int], StandConfig],
    value: float,
    seeds: int,
    passes: Callable[[StandResult], bool] = _survived,
) -> bool:
    """Majority verdict over ``seeds`` seeds (stops once the majority is decided)."""
    ok = bad = 0
    need = seeds // 2 + 1
    for seed in range(seeds):
        if passes(run_stand(make(value, seed))):
            ok += 1
        else:
            bad += 1
        if ok >= need or bad >= need:
            break
    return ok >= need


def bisect(
    make: Callable[[float, int], StandConfig],
    bracket: tuple[float, float],
    tol: float,
    seeds: int,
    passes: Callable[[StandResult], bool] = _survived,
) -> tuple[float, float, int]:
    """Largest passing magnitude: (passed, failed) bounds after bisection, and steps."""
    lo, hi = bracket
    steps = 0
    if survives(make, hi, seeds, passes):
        return hi, math.inf, 1
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        steps += 1
        if survives(make, mid, seeds, passes):
            lo = mid
        else:
            hi = mid
    return lo, hi, steps


def run_limits(seeds: int, quick: bool) -> Limits:
    """(criterion, direction, kind) -> (passed, failed, steps) of every bisection."""
    coarse = 8 if quick else 1
    brackets = {"ball": (BALL_BRACKET_M, BALL_TOL_M * coarse),
                "push": (IMPULSE_BRACKET_N_S, IMPULSE_TOL_N_S * coarse)}  # fmt: skip
    limits = {}
    for criterion, (passes, pairs) in CRITERIA.items():
        for kind, direction in pairs:
            bracket, tol = brackets[kind]
            limits[criterion, direction, kind] = _limit(direction, kind, bracket, tol, seeds,
                                                        passes)  # fmt: skip
    return limits


def _limit(
    direction: str,
    kind: str,
    bracket: tuple[float, float],
    tol: float,
    seeds: int,
    passes: Callable[[StandResult], bool],
) -> tuple[float, float, int]:
    """One bisection: the largest ``kind`` magnitude from ``direction`` that passes."""
    disturbance, field = KIND_FIELDS[kind]

    def make(value: float, seed: int) -> StandConfig:
        return StandConfig(
            disturbance=disturbance, azimuth_deg=AZIMUTH_DEG[direction], seed=seed,
            onset_s=TRIAL_ONSET_S, duration_s=TRIAL_S, **{field: value},
        )  # fmt: skip

    t0 = time.perf_counter()
    lo, hi, steps = bisect(make, bracket, tol, seeds, passes)
    progress(f"limit {direction} {kind}: {lo:.3f}..{hi:.3f} ({time.perf_counter() - t0:.0f} s)")
    return lo, hi, steps
