"""The paper-004 reproduction's verdicts: the paper's timing and the side-by-side rows.

The paper's values of the scenario (when and from where the disturbances came, which
figure shows each) and the "above the limit" factor live here; the paper's statements
and their tolerances are `optobal.controllers.biped_force_distribution.paper` (with the
bounds of `metrics`), which `paper_rows` applies to the runs. The document formats what
these functions return.
"""

from __future__ import annotations

import math

from optobal.controllers.biped_force_distribution import paper
from optobal.controllers.biped_force_distribution.scenario import (
    PAPER_PUSH_IMPULSE_N_S,
    PAPER_PUSH_RESOLUTION_N_S,
)
from optobal.controllers.biped_force_distribution.stand import StandResult

#: Paper sec. 4, Fig. 7: the front disturbance came at 5.0 s, the back one at 4.0 s, 8 s shown.
PAPER_TIMES_S = {"front": 5.0, "back": 4.0, "side": 4.0}
#: Which figure of the paper shows each direction.
PAPER_FIGURE = {"front": "Fig. 7a", "back": "Fig. 7b", "side": "Fig. 8b"}
#: "Above the limit": the stated push this much harder must break the bound (the peak
#: errors grow at least in proportion to the push; faster once the soles start to roll).
ABOVE_FACTOR = 1.1


def harder_label(direction: str) -> str:
    """The name of the run `ABOVE_FACTOR` above the stated push from `direction`."""
    return f"{direction} push, {(ABOVE_FACTOR - 1.0) * 100:.0f} % harder"
#: (criterion, direction, kind) -> (passed, failed, bisection steps) of every bisection.
Limits = dict[tuple[str, str, str], tuple[float, float, int]]


def paper_rows(by: dict[str, StandResult]) -> list[paper.PaperRow]:
    """The side-by-side rows: quiet standing, then each direction at the stated push."""
    quiet = by["quiet standing"].metrics
    rows = [*paper.bound_rows("quiet standing (Fig. 5)", quiet),
            paper.zmp_row("quiet standing (Fig. 5)", quiet)]  # fmt: skip
    for direction in ("front", "back", "side"):
        r = by[f"{direction} push"]
        run = f"{direction} push ({PAPER_FIGURE[direction]})"
        rows += [*paper.bound_rows(run, r.metrics), paper.zmp_row(run, r.metrics)]
        if direction != "side":  # Fig. 8b is a snapshot: no trace to recover in
            rows.append(paper.recovery_row(run, r.metrics, r.config.duration_s - r.config.onset_s))
    return rows


def limit_of(limits: Limits, criterion: str, kind: str, directions=("front", "back")):
    """(passed, failed) of the weakest of ``directions`` for one criterion and kind."""
    found = [limits[criterion, d, kind] for d in directions if (criterion, d, kind) in limits]
    if not found:
        return math.nan, math.nan
    return min(v[0] for v in found), min(v[1] for v in found)


def stated_push(by: dict[str, StandResult], limits: Limits) -> dict:
    """Whether the stated push is the bisected limit within the bound, and whether
    `ABOVE_FACTOR` x the stated push breaks the bound from the front and the back."""
    lo, hi = limit_of(limits, "within the bound", "push")
    harder = [by[harder_label(d)] for d in ("front", "back")]
    broken = [not paper.bound_rows("", r.metrics)[0].reproduced
              or not paper.bound_rows("", r.metrics)[1].reproduced for r in harder]  # fmt: skip
    return {"passed": lo, "failed": hi,
            "is_limit": paper.at_limit(PAPER_PUSH_IMPULSE_N_S, lo, hi, PAPER_PUSH_RESOLUTION_N_S),
            "harder": harder, "broken": broken}  # fmt: skip
