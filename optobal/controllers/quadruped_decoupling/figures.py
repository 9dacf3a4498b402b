"""Figures of a trot run in the layout of paper 000 Fig. 11-17 (matplotlib, PNG)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from optobal.viz.style import multi_panel_size, plt, save

from .metrics import steady_window
from .scenario import RIC_BY_CONTROLLER
from .trot import TrotResult

EVERY = 5  # plot every 5th control period (5 ms): the figures stay small
PALETTE = 64  # colours kept in the PNG: a quarter of the size, same look


def _axes(rows: int, cols: int, title: str):
    fig, axes = plt.subplots(rows, cols, figsize=multi_panel_size(4.0 * cols, 1.7 * rows),
                             sharex=True)
    fig.suptitle(title, fontsize=9)
    return plt, fig, np.atleast_2d(axes)


def _finish(plt, fig, axes, result: TrotResult, path: Path) -> Path:
    start, _ = steady_window(result.config.duration_s)
    for ax in axes.flat:
        ax.axvspan(start, result.sim_time_s, color="0.92", zorder=0)
        ax.tick_params(labelsize=7)
        ax.grid(True, lw=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]", fontsize=7)
    fig.tight_layout()
    return save(fig, Path(path), palette=PALETTE)


def plot_states(result: TrotResult, path: Path) -> Path:
    """Fig. 12 / 15 and 13 / 16: CoM displacement and velocity; angles and rates."""
    tr = {k: v[::EVERY] for k, v in result.trace.items()}
    t = tr["time_s"]
    com = tr["com_m"] - tr["com_m"][0]
    vel, ang, om = tr["com_velocity_m_s"], tr["angles_rad"], tr["angular_velocity_rad_s"]
    ric = "with" if RIC_BY_CONTROLLER[result.config.controller] else "without"
    plt, fig, axes = _axes(4, 3, f"CoM states {ric} RIC (grey: steady window)")
    labels = "xyz"
    for k in range(3):
        axes[0, k].plot(t, com[:, k], lw=0.6)
        axes[0, k].set_ylabel(f"{labels[k]} [m]", fontsize=7)
        axes[1, k].plot(t, vel[:, k], lw=0.6)
        axes[1, k].set_ylabel(f"v{labels[k]} [m/s]", fontsize=7)
        axes[2, k].plot(t, ang[:, k], lw=0.6)
        axes[2, k].set_ylabel(["roll", "pitch", "yaw"][k] + " [rad]", fontsize=7)
        axes[3, k].plot(t, om[:, k], lw=0.6)
        axes[3, k].set_ylabel(f"w{labels[k]} [rad/s]", fontsize=7)
    return _finish(plt, fig, axes, result, path)


def plot_forces(result: TrotResult, path: Path) -> Path:
    """Fig. 14 / 17: virtual forces and torques realised by the GRFs, and Fig. 11: RIC."""
    tr = {k: v[::EVERY] for k, v in result.trace.items()}
    t = tr["time_s"]
    w = tr["wrench_realised"]
    ric = "with" if RIC_BY_CONTROLLER[result.config.controller] else "without"
    plt, fig, axes = _axes(3, 3, f"Virtual forces / torques realised {ric} RIC")
    names = ["Fx [N]", "Fy [N]", "Fz [N]", "Tx [N m]", "Ty [N m]", "Tz [N m]"]
    for k in range(6):
        ax = axes[k // 3, k % 3]
        ax.plot(t, w[:, k], lw=0.5)
        ax.set_ylabel(names[k], fontsize=7)
    axes[2, 0].step(t, tr["intervening"].astype(float), lw=0.6, where="post")
    axes[2, 0].set_ylabel("RIC on", fontsize=7)
    axes[2, 1].plot(t, tr["tilt_rad"], lw=0.6)
    axes[2, 1].set_ylabel("tilt [rad]", fontsize=7)
    axes[2, 2].plot(t, np.abs(tr["torque_n_m"]).max(axis=1), lw=0.4)
    axes[2, 2].set_ylabel("max |tau| [N m]", fontsize=7)
    return _finish(plt, fig, axes, result, path)
