"""Paper 004's stated results against a run's metrics: the side-by-side rows, each with
its tolerance and a computed verdict (reproduced or not).

The paper (sec. 4, abstract) states three things of its standing experiments: the CoM
within +-0.03 m and the body angles within +-0.04 rad of their references (Fig. 5, 7),
the measured ZMP inside the support domain (Fig. 6-7: "Both in sagittal plane and in
lateral plane the ZMPs are located within the support domain"), and after the front and
back disturbances "The COMs recovered by the proposed control" (Fig. 7, 8 s shown). The
first two are thresholds the paper gives; for the third the paper gives no number, so
the tolerance is the paper's own design: the fraction of its peak that the CoM error of
the reduced model (eq. 28) under the law (eq. 38) with Table 1's K11, K12 still has
after the time left in the paper's 8 s window (`designed_recovery_fraction`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .metrics import PAPER_ANGLE_BOUND_RAD, PAPER_COM_BOUND_M
from .params import ForceDistributionParams

#: The window the paper's Fig. 5-7 show [s]: the runs last as long.
PAPER_WINDOW_S = 8.0
#: Samples of the designed loop's impulse response per second (for its peak).
_RESPONSE_SAMPLES_PER_S = 2000


@dataclass(frozen=True)
class PaperRow:
    """One line of the side-by-side table: what the paper states and what we measured."""

    run: str  # e.g. "front push (Fig. 7a)"
    quantity: str  # e.g. "peak |CoM error|"
    paper: str  # the paper's statement, as a bound
    ours: float  # measured
    unit: str
    tolerance: str  # how the verdict is decided
    reproduced: bool


def designed_recovery_fraction(k1: float, k2: float, time_s: float) -> float:
    """|e(T)| / max |e| over [0, T] of e'' + k2 e' + k1 e = 0, e(0) = 0, e'(0) = 1.

    This is eq. 28 under eq. 38 (the ZMP term cancels, leaving e'' = -K11 e - K12 e')
    after a push, an initial CoM velocity: with Table 1's K11 = 1, K12 = 2 it is critically
    damped, e = t exp(-t), whose value at T is T e^(1 - T) of its peak.
    """
    if k1 <= 0.0 or k2 <= 0.0 or time_s <= 0.0:
        raise ValueError(f"need k1, k2, time_s > 0, got {k1!r}, {k2!r}, {time_s!r}")
    t = np.linspace(0.0, time_s, max(2, round(time_s * _RESPONSE_SAMPLES_PER_S)) + 1)
    disc = complex(k2 * k2 - 4.0 * k1) ** 0.5
    if abs(disc) < 1e-9:  # critically damped: the limit of the expression below
        e = t * np.exp(-0.5 * k2 * t)
    else:
        r1, r2 = 0.5 * (-k2 + disc), 0.5 * (-k2 - disc)
        e = ((np.exp(r1 * t) - np.exp(r2 * t)) / (r1 - r2)).real
    return float(abs(e[-1]) / np.abs(e).max())


def bound_rows(run: str, metrics: Mapping[str, float]) -> list[PaperRow]:
    """The +-0.03 m CoM and +-0.04 rad body-angle bounds against a run's peak errors."""
    com, ang = metrics["com_error_max_m"], metrics["angle_error_max_rad"]
    return [
        PaperRow(run, "peak CoM error (any axis)", f"<= {PAPER_COM_BOUND_M:g}", com, "m",
                 "the paper's bound", com <= PAPER_COM_BOUND_M),
        PaperRow(run, "peak body-angle error (any axis)", f"<= {PAPER_ANGLE_BOUND_RAD:g}", ang,
                 "rad", "the paper's bound", ang <= PAPER_ANGLE_BOUND_RAD),
    ]  # fmt: skip


def zmp_row(run: str, metrics: Mapping[str, float]) -> PaperRow:
    """The measured ZMP inside the support domain (Fig. 6-7), at every sample."""
    inside = metrics["zmp_inside_fraction"]
    return PaperRow(run, "time with the measured ZMP inside the support domain", "always",
                    inside, "fraction", "every sample inside", inside == 1.0)  # fmt: skip


def recovery_row(run: str, metrics: Mapping[str, float], left_s: float) -> PaperRow:
    """The CoM recovered (Fig. 7) ``left_s`` after the onset (the paper's window leaves
    3 s after the front push, 4 s after the back one): its horizontal error at the end, as a
    fraction of its peak, no more than the designed loop's after that time."""
    params = ForceDistributionParams()
    designed = designed_recovery_fraction(params.k11, params.k12, left_s)
    peak = metrics["com_error_max_horizontal_m"]
    fraction = metrics["final_com_error_m"] / peak if peak > 0.0 else math.nan
    return PaperRow(
        run, f"CoM error {left_s:g} s after the onset, of its peak", "recovered",
        fraction, "fraction",
        f"<= {designed:.3f}, eq. 28 + 38 with Table 1's K11, K12 after {left_s:g} s",
        fraction <= designed,
    )  # fmt: skip


def at_limit(
    stated_n_s: float, passed_n_s: float, failed_n_s: float, resolution_n_s: float
) -> bool:
    """Whether the stated push is the bisected limit: no more than the first failing
    impulse, and less than one rounding step below the last passing one."""
    return passed_n_s - resolution_n_s < stated_n_s <= failed_n_s
