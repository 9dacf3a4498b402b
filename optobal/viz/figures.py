"""Matplotlib figures of a run, like paper 003 Fig. 6-8 (CoP against time)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from optobal.viz.style import multi_panel_size, plt, save


def plot_cop(result, path: Path, title: str | None = None) -> Path:
    """CoP along the approach axis (and across it) against time, polygon edges drawn,
    release and impact times marked. `result` is an `experiments.runner.RunResult`."""
    tr = result.trace
    d = result.approach_direction[:2] / np.linalg.norm(result.approach_direction[:2])
    perp = np.array([-d[1], d[0]])
    rel = tr.cop[:, :2] - result.polygon_center
    along = rel @ d
    across = rel @ perp
    poly_rel = result.polygon - result.polygon_center
    fig, axes = plt.subplots(2, 1, figsize=multi_panel_size(10.0, 5.5), sharex=True,
                             layout="constrained")
    for ax, series, proj, label in (
        (axes[0], along, d, "CoP along the approach [m]\n(+ toward the ball)"),
        (axes[1], across, perp, "CoP across [m]"),
    ):
        ax.plot(tr.time_s, series, color="tab:blue", lw=1.2, label="CoP (ankle F/T)")
        edges = poly_rel @ proj
        for edge, name in ((edges.max(), "polygon edge"), (edges.min(), None)):
            ax.axhline(edge, color="k", ls="--", lw=1, label=name)
        ax.axvline(result.release_time_s, color="tab:gray", ls=":", lw=1, label="release")
        trigger = getattr(getattr(result.controller, "supervisor", None), "trigger_time_s", np.nan)
        if np.isfinite(trigger):
            ax.axvline(trigger, color="tab:green", ls="--", lw=1, label="lean triggered")
        if np.isfinite(result.metrics.impact_time_s):
            ax.axvline(result.metrics.impact_time_s, color="tab:red", lw=1, label="impact")
        if result.verdict.outcome.value == "fell":
            ax.axvline(result.verdict.time_s, color="tab:orange", lw=1, label="fall detected")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    # one legend for both panels, right of them: never over the data or the polygon edges
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside right upper", fontsize=8)
    axes[1].set_xlabel("time [s]")
    s = result.scenario
    axes[0].set_title(
        title
        or f"{s.controller}, drop {s.drop_height_m:.2f} m, ball {s.ball_mass_kg:g} kg, "
        f"azimuth {s.azimuth_deg:g} deg: {result.verdict.outcome.value}"
    )
    return save(fig, Path(path))
