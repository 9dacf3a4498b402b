"""Figures of paper 001 runs in the layout of the paper's Fig. 7, 8, 10, 12, 14, 15
(matplotlib, PNG), written by scripts/reproduce_paper001.py."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from optobal.controllers.biped_efsm.walk import WalkResult
from optobal.robots.biped_efsm import FOOT_LENGTH_M, JOINTS
from optobal.viz.style import plt

#: The obstacle's near face [m] (scenes/biped_efsm/scene_obstacle.xml: 0.13 m in front of
#: the right toe).
OBSTACLE_FACE_X_M = 0.28


def fsm_code(r: WalkResult) -> np.ndarray:
    """Fig. 8 coding: -1 right support (left swing), 0 DS, 1 left support (right swing)."""
    s = r.series
    single = np.isin(s["state"], ["SSD", "SSA", "STOP"])
    sign = np.where(s["support"] == "left", 1, -1)
    return np.where(single, sign, 0)


def fig_forward(r: WalkResult, fig_dir: Path) -> None:
    s = r.series
    t = s["t"]
    fig, ax = plt.subplots(3, 1, figsize=(7, 6), sharex=True)
    ax[0].plot(t, s["com"][:, 0], label="CoM x")
    ax[0].plot(t, s["sole_r"][:, 0], label="right sole x")
    ax[0].plot(t, s["sole_l"][:, 0], label="left sole x")
    ax[0].plot(t, s["swing_target"][:, 0], "k:", label="swing ref x")
    ax[0].set_ylabel("x_g [m]")
    ax[1].plot(t, s["com"][:, 1], label="CoM y")
    ax[1].plot(t, s["cop_desired"][:, 1], label="desired CoP y")
    ax[1].plot(t, s["sole_r"][:, 1], label="right sole y")
    ax[1].plot(t, s["sole_l"][:, 1], label="left sole y")
    ax[1].set_ylabel("y_g [m]")
    ax[2].plot(t, s["sole_r"][:, 2], label="right sole z")
    ax[2].plot(t, s["sole_l"][:, 2], label="left sole z")
    ax[2].plot(t, s["swing_target"][:, 2], "k:", label="swing ref z")
    ax[2].set_ylabel("z [m]")
    ax[2].set_xlabel("t [s]")
    for a in ax:
        a.legend(fontsize=6, loc="upper left")
        a.grid(alpha=0.3)
    fig.suptitle("Forward walking, CoM and feet (cf. paper Fig. 7)", fontsize=9)
    fig.tight_layout()
    fig.savefig(fig_dir / "fig07_forward_com_feet.png", dpi=80)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 2.2))
    ax.step(t, fsm_code(r), where="post")
    ax.set_yticks([-1, 0, 1])
    ax.set_xlabel("t [s]")
    ax.set_ylabel("E-FSM state")
    ax.set_title("-1 right support, 0 DS, 1 left support (cf. Fig. 8)", fontsize=8)
    fig.tight_layout()
    fig.savefig(fig_dir / "fig08_states.png", dpi=80)
    plt.close(fig)

    fig, ax = plt.subplots(2, 1, figsize=(7, 4), sharex=True)
    for i, name in enumerate(("x", "y")):
        ax[i].plot(t, s["cop_expected"][:, i], label="expected (eq. 18, 22)")
        ax[i].plot(t, s["cop_measured"][:, i], label="measured (ankle F/T)", alpha=0.7)
        ax[i].set_ylabel(f"CoP {name}_g [m]")
        ax[i].legend(fontsize=6)
        ax[i].grid(alpha=0.3)
    ax[1].set_xlabel("t [s]")
    fig.suptitle("Expected vs measured CoP (cf. Fig. 15)", fontsize=9)
    fig.tight_layout()
    fig.savefig(fig_dir / "fig15_cop.png", dpi=80)
    plt.close(fig)


def fig_epsilon(with_eps: WalkResult, without: WalkResult, fig_dir: Path, note: str) -> None:
    """Fig. 14: left-leg torques applied to the joints (through the torque loop where the
    runs have one) with and without epsilon, the unloading foot's force, epsilon."""
    left = [i for i, n in enumerate(JOINTS) if n.startswith("left")]
    fig, ax = plt.subplots(4, 1, figsize=(7, 7.5), sharex=True)
    for a, r, title in ((ax[0], without, "without epsilon"), (ax[1], with_eps, "with epsilon")):
        s = r.series
        for i in left:
            a.plot(s["t"], s["torque_applied"][:, i], lw=0.8, label=JOINTS[i])
        a.set_ylabel("torque [N m]")
        a.set_ylim(-320, 320)
        a.set_title(f"{title}, {note}: {r.outcome} at {r.sim_time_s:.2f} s", fontsize=8)
    ax[0].legend(fontsize=5, ncol=3)
    for r, name in ((without, "without epsilon"), (with_eps, "with epsilon")):
        ax[2].plot(r.series["t"], r.series["unloading_force_n"], lw=0.8, label=name)
    ax[2].set_ylabel("|f| unloading foot [N]")
    ax[2].set_ylim(0, 100)  # the DS starts at ~900 N; what epsilon changes is near 0
    ax[2].legend(fontsize=6)
    ax[3].plot(with_eps.series["t"], with_eps.series["epsilon"])
    ax[3].set_ylabel("epsilon")
    ax[3].set_xlabel("t [s]")
    for a in ax:
        a.set_xlim(0, 2.5)
        a.grid(alpha=0.3)
    fig.suptitle("Left-leg reference torques (cf. Fig. 14)", fontsize=9)
    fig.tight_layout()
    fig.savefig(fig_dir / "fig14_epsilon_torque.png", dpi=80)
    plt.close(fig)


def fig_obstacle(r: WalkResult, path: Path, title: str) -> None:
    """Like Fig. 10: the right foot and its reference in front of the obstacle."""
    s = r.series
    t = s["t"]
    right_swing = np.isin(s["state"], ["SSD", "SSA"]) & (s["support"] == "left")
    ref = np.where(right_swing[:, None], s["swing_target"], np.nan)
    fig, ax = plt.subplots(4, 1, figsize=(7, 7), sharex=True)
    ax[0].plot(t, s["sole_r"][:, 0], label="right sole x")
    ax[0].plot(t, ref[:, 0], "k:", label="reference x (right swing)")
    ax[0].plot(t, s["sole_r"][:, 0] + FOOT_LENGTH_M / 2, lw=0.6, label="right toe x")
    ax[0].axhline(OBSTACLE_FACE_X_M, color="r", lw=0.8, label="obstacle face")
    ax[0].set_ylabel("x_g [m]")
    ax[0].legend(fontsize=6, loc="lower right")
    ax[1].plot(t, s["sole_r"][:, 2], label="right sole z")
    ax[1].plot(t, ref[:, 2], "k:", label="reference z")
    ax[1].set_ylabel("z [m]")
    ax[1].legend(fontsize=6)
    ax[2].plot(t, np.degrees(s["tilt_r"]), label="right sole tilt")
    ax[2].set_ylabel("tilt [deg]")
    ax[2].fill_between(t, 0, np.where(s["swing_blocked"], 10.0, 0.0), color="0.85",
                       label="blocked (reference held)")  # fmt: skip
    ax[2].legend(fontsize=6)
    ax[3].plot(t, s["obstacle_force_n"], lw=0.7)
    ax[3].set_ylabel("foot-obstacle |f| [N]")
    ax[3].set_yscale("symlog", linthresh=50)
    ax[3].set_xlabel("t [s]")
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(title + " (cf. Fig. 10)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def fig_held(r: WalkResult, path: Path, title: str) -> None:
    """Like Fig. 12: E-FSM state, capture point, CoM y, CoM velocity and the hand."""
    s = r.series
    t = s["t"]
    fig, ax = plt.subplots(4, 1, figsize=(7, 7), sharex=True)
    ax[0].step(t, fsm_code(r), where="post")
    ax[0].set_ylabel("state")
    ax[1].plot(t, s["x_cp"], label="x_CP (O_w)")
    ax[1].plot(t, s["x_s"] - r.scenario.r_m, "k:", label="x_s - r")
    ax[1].set_ylabel("[m]")
    ax[1].legend(fontsize=6)
    ax[2].plot(t, s["com"][:, 1], label="CoM y")
    ax[2].plot(t, s["sole_r"][:, 1], label="right sole y")
    ax[2].plot(t, s["sole_l"][:, 1], label="left sole y")
    ax[2].legend(fontsize=6)
    ax[2].set_ylabel("y_g [m]")
    ax[3].plot(t, s["xd_m"], label="CoM x velocity in O_w")
    ax[3].plot(t, -s["hand_force_x_w"] / 100.0, "r", label="hand force against x_w / 100 [N]")
    ax[3].legend(fontsize=6)
    ax[3].set_xlabel("t [s]")
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(title + " (cf. Fig. 12)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
