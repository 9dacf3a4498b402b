"""The paper-004 reproduction's figures: one like the paper's Fig. 5-7 per headline run."""

from __future__ import annotations

from pathlib import Path

from optobal.controllers.biped_force_distribution.figures import plot_stand
from optobal.controllers.biped_force_distribution.stand import StandResult


def plot_cases(cases: list[tuple[str, str, StandResult]], fig_dir: Path) -> None:
    """`plot_stand` of every run of ``cases`` that names a figure file, into ``fig_dir``."""
    for _, fig, result in cases:
        if fig:
            plot_stand(result, fig_dir / fig)
