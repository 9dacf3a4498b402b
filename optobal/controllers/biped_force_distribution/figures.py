"""Figures (matplotlib, PNG) of one standing run in the layout of paper 004 Fig. 5-7."""

from __future__ import annotations

from pathlib import Path

from optobal.viz.style import legend_outside, multi_panel_size, plt, save

from .metrics import PAPER_ANGLE_BOUND_RAD, PAPER_COM_BOUND_M
from .scenario import StandConfig
from .stand import StandResult

FIGURE_PALETTE = 64  # colours kept in the PNG: a quarter of the size, same look
FIGURE_EVERY = 10  # plot every 10th sample (10 ms): the figures stay small
FIGURE_FILE = "stand.png"


def plot_stand(result: StandResult, path: Path, title: str | None = None) -> Path:
    """Four panels: CoM error (Fig. 5a), body-angle error (Fig. 5b), ZMP and CoM in the
    sagittal (Fig. 6a, 7) and the lateral plane (Fig. 6b), with the support domain and the
    paper's +-0.03 m / +-0.04 rad bounds dashed; the disturbance's onset marked."""
    tr = {k: v[::FIGURE_EVERY] for k, v in result.trace.items()}
    t = tr["time_s"]
    cfg = result.config
    fig, axes = plt.subplots(2, 2, figsize=multi_panel_size(12.0, 5.6), sharex=True,
                             layout="constrained")  # fmt: skip
    fig.suptitle(title or label(cfg) + f": {result.outcome}", fontsize=9)
    (a, b), (c, d) = axes
    for k, name in enumerate("xyz"):
        a.plot(t, tr["com_error_m"][:, k], lw=0.7, label=name)
    a.set_ylabel("CoM error [m]", fontsize=7)
    for k, name in enumerate(("roll", "pitch", "yaw")):
        b.plot(t, tr["angle_error_rad"][:, k], lw=0.7, label=name)
    b.set_ylabel("body angle error [rad]", fontsize=7)
    for ax, bound in ((a, PAPER_COM_BOUND_M), (b, PAPER_ANGLE_BOUND_RAD)):
        for sign in (-1, 1):
            ax.axhline(sign * bound, color="0.5", ls="--", lw=0.5)
        legend_outside(ax)
    dom = result.support_domain_m
    for ax, k, plane in ((c, 0, "sagittal"), (d, 1, "lateral")):
        ax.plot(t, tr["zmp_measured_m"][:, k], lw=0.6, label="ZMP (F/T sensors)")
        ax.plot(t, tr["zmp_command_m"][:, k], lw=0.6, ls=":", label="ZMP command (eq. 44-45)")
        ax.plot(t, tr["com_support_m"][:, k], lw=0.9, label="CoM")
        for edge in dom[k]:
            ax.axhline(edge, color="k", lw=0.6)
        ax.set_ylabel(f"{plane} [m]", fontsize=7)
        ax.set_xlabel("t [s]", fontsize=7)
        legend_outside(ax)
    for ax in axes.flat:
        if cfg.disturbed:
            ax.axvline(cfg.onset_s, color="r", lw=0.5)
        ax.tick_params(labelsize=7)
        ax.grid(True, lw=0.3)
    return save(fig, Path(path), palette=FIGURE_PALETTE)


def label(config: StandConfig) -> str:
    """One line naming the run: controller, disturbance, seed."""
    if not config.disturbed:
        return f"{config.controller}, quiet standing, seed {config.seed}"
    if config.disturbance == "ball":
        what = f"ball {config.ball_mass_kg:.3g} kg dropped {config.drop_height_m:g} m"
    elif config.push_force_n is not None:
        what = f"push {config.push_force_n:g} N for {config.push_duration_s:g} s"
    else:
        what = f"push {config.push_impulse_n_s:g} N s"
    return (
        f"{config.controller}, {what} from {config.azimuth_deg:g} deg at {config.onset_s:g} s, "
        f"seed {config.seed}"
    )
