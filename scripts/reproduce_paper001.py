#!/usr/bin/env python
"""Reproduce paper 001 section VI on the DYROS-RED-like biped; write docs/results_paper001.md
and small figures under docs/figures/paper001/ (like the paper's Fig. 7, 8, 12, 14, 15).

    /work/venv/bin/python scripts/reproduce_paper001.py [--quick]

--quick bounds the runs (3 steps, no push / pendulum) for a smoke test.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from optobal.controllers.biped_efsm.params import JOINTS, R_M, WbcParams  # noqa: E402
from optobal.controllers.biped_efsm.walk import WalkConfig, WalkResult, run_walk  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "results_paper001.md"
FIG = ROOT / "docs" / "figures" / "paper001"
STATE_CODE = {"SSD": 1, "SSA": 1, "DS": 0, "STAND": 0}


def fsm_code(r: WalkResult) -> np.ndarray:
    """Fig. 8 coding: -1 right support (left swing), 0 DS, 1 left support (right swing)."""
    s = r.series
    single = np.isin(s["state"], ["SSD", "SSA"])
    sign = np.where(s["support"] == "left", 1, -1)
    return np.where(single, sign, 0)


def fig_forward(r: WalkResult) -> None:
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
    fig.savefig(FIG / "fig07_forward_com_feet.png", dpi=80)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 2.2))
    ax.step(t, fsm_code(r), where="post")
    ax.set_yticks([-1, 0, 1])
    ax.set_xlabel("t [s]")
    ax.set_ylabel("E-FSM state")
    ax.set_title("-1 right support, 0 DS, 1 left support (cf. Fig. 8)", fontsize=8)
    fig.tight_layout()
    fig.savefig(FIG / "fig08_states.png", dpi=80)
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
    fig.savefig(FIG / "fig15_cop.png", dpi=80)
    plt.close(fig)


def fig_epsilon(with_eps: WalkResult, without: WalkResult) -> None:
    left = [i for i, n in enumerate(JOINTS) if n.startswith("left")]
    fig, ax = plt.subplots(3, 1, figsize=(7, 6), sharex=True)
    for a, r, title in ((ax[0], without, "without epsilon"), (ax[1], with_eps, "with epsilon")):
        s = r.series
        for i in left:
            a.plot(s["t"], s["torque"][:, i], lw=0.8, label=JOINTS[i])
        a.set_ylabel("torque [N m]")
        a.set_ylim(-320, 320)
        a.set_title(title, fontsize=8)
    ax[0].legend(fontsize=5, ncol=3)
    ax[2].plot(with_eps.series["t"], with_eps.series["epsilon"])
    ax[2].set_ylabel("epsilon")
    ax[2].set_xlabel("t [s]")
    for a in ax:
        a.set_xlim(0, 2.5)
        a.grid(alpha=0.3)
    fig.suptitle("Left-leg reference torques (cf. Fig. 14)", fontsize=9)
    fig.tight_layout()
    fig.savefig(FIG / "fig14_epsilon_torque.png", dpi=80)
    plt.close(fig)


def fig_push(r: WalkResult) -> None:
    s = r.series
    t = s["t"]
    fig, ax = plt.subplots(4, 1, figsize=(7, 7), sharex=True)
    ax[0].step(t, fsm_code(r), where="post")
    ax[0].set_ylabel("state")
    ax[1].plot(t, s["x_cp"], label="x_CP (O_w)")
    ax[1].plot(t, s["x_s"] - r.config.r_m, "k:", label="x_s - r")
    ax[1].set_ylabel("[m]")
    ax[1].legend(fontsize=6)
    ax[2].plot(t, s["com"][:, 1], label="CoM y")
    ax[2].plot(t, s["sole_r"][:, 1], label="right sole y")
    ax[2].plot(t, s["sole_l"][:, 1], label="left sole y")
    ax[2].legend(fontsize=6)
    ax[2].set_ylabel("y_g [m]")
    ax[3].plot(t, s["xd_m"], label="CoM x velocity in O_w")
    ax[3].plot(t, s["push_n"] / 100.0, "r", label="push / 100 [N]")
    ax[3].legend(fontsize=6)
    ax[3].set_xlabel("t [s]")
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("75 N push on the upper body while walking in place (cf. Fig. 12)", fontsize=9)
    fig.tight_layout()
    fig.savefig(FIG / "fig12_push.png", dpi=80)
    plt.close(fig)


def fmt(x: float, digits: int = 3) -> str:
    return "n/a" if x is None or not np.isfinite(x) else f"{x:.{digits}f}"


def row(name: str, r: WalkResult) -> str:
    m = r.metrics
    return (
        f"| {name} | {r.outcome} | {fmt(r.sim_time_s, 1)} | {m['steps_landed']:.0f} | "
        f"{fmt(m['walk_distance_m'])} | {fmt(m['walk_speed_m_s'])} | {fmt(m['ssd_mean_s'])} / "
        f"{fmt(m['ssa_mean_s'])} / {fmt(m['ds_mean_s'])} | {m['ssd_omitted']:.0f} | "
        f"{fmt(m['landing_error_mean_m'])} | {fmt(m['cop_error_median_m'], 4)} / "
        f"{fmt(m['cop_error_p90_m'])} / {fmt(m['cop_error_within_0_02_fraction'], 2)} | "
        f"{fmt(m.get('transition_torque_jump_max_n_m', float('nan')), 0)} | "
        f"{fmt(m.get('ds_to_ssd_torque_jump_max_n_m', float('nan')), 0)} / "
        f"{fmt(m.get('ssa_to_ds_torque_jump_max_n_m', float('nan')), 0)} | "
        f"{fmt(m.get('unloading_force_at_switch_max_n', float('nan')), 1)} |"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="3 steps, no push or pendulum")
    args = ap.parse_args()
    FIG.mkdir(parents=True, exist_ok=True)
    steps = 3 if args.quick else None
    runs: dict[str, WalkResult] = {}
    base = WalkConfig(scenario="forward", steps=steps)
    plan = [
        ("forward, epsilon", base),
        ("forward, no epsilon", dataclasses.replace(base, epsilon=False)),
        ("forward, paper r = 0.08 m", dataclasses.replace(base, r_m=R_M)),
        ("forward, paper f_c^cor split, epsilon", base),
        ("forward, paper f_c^cor split, no epsilon", dataclasses.replace(base, epsilon=False)),
        ("obstacle", WalkConfig(scenario="obstacle", steps=steps)),
    ]
    if not args.quick:
        plan += [
            ("push 75 N, 2 s (in place)", WalkConfig(scenario="push")),
            ("pendulum dh 0.05 m, standing", WalkConfig(
                scenario="stand", disturbance="pendulum", pendulum_drop_m=0.05, duration_s=4.5)),
            ("pendulum dh 0.13 m, standing", WalkConfig(
                scenario="stand", disturbance="pendulum", pendulum_drop_m=0.13, duration_s=4.5)),
            ("pendulum dh 0.05 m, walking in place", WalkConfig(
                scenario="in_place", disturbance="pendulum", pendulum_drop_m=0.05,
                pendulum_release_s=1.0)),
        ]  # fmt: skip
    paper_split = WbcParams(ds_distribution="paper")
    for name, cfg in plan:
        runs[name] = run_walk(cfg, wbc_params=paper_split if "f_c^cor" in name else None)
        print(name, runs[name].outcome, runs[name].reason, flush=True)
    fig_forward(runs["forward, epsilon"])
    fig_epsilon(runs["forward, epsilon"], runs["forward, no epsilon"])
    if "push 75 N, 2 s (in place)" in runs:
        fig_push(runs["push 75 N, 2 s (in place)"])

    lines = [
        "# Paper 001 results: E-FSM walking with the OS-WBC (DYROS-RED-like biped)",
        "",
        "Generated by `scripts/reproduce_paper001.py`"
        + (" --quick (bounded runs)" if args.quick else "")
        + ". Simulation and control at 1 kHz (the paper: 2 kHz);",
        "the paper's E-FSM and WBC parameters except r (0.06 m for this model, see",
        "docs/controllers/biped_efsm.md). Seed 0. Metrics as in",
        "`optobal/controllers/biped_efsm/walk.py`.",
        "",
        "| run | outcome | sim [s] | steps | CoM distance [m] | speed [m/s] "
        "| SSD / SSA / DS mean [s] | SSD omitted | landing error [m] "
        "| CoP err median / p90 [m] / frac <= 0.02 | max torque jump at transitions [N m] "
        "| jump at DS->SSD / SSA->DS [N m] | unloading-foot force at the switch [N] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    lines += [row(name, r) for name, r in runs.items()]
    lines += ["", "Reasons: " + "; ".join(f"{n}: {r.reason}" for n, r in runs.items()), ""]
    if "push 75 N, 2 s (in place)" in runs:
        m = runs["push 75 N, 2 s (in place)"].metrics
        lines += [
            "Push: longest SSA overlapping the push "
            f"{fmt(m.get('push_ssa_max_s', float('nan')), 2)} s"
            f" (paper: the SSA could not end for ~2 s); minimum |CoM x velocity| in O_w while"
            f" pushed {fmt(m.get('push_com_speed_min_m_s', float('nan')), 4)} m/s.",
            "",
        ]
    o = runs["obstacle"].metrics
    lines += [
        f"Obstacle: right sole reached x = {fmt(o['right_foot_max_x_m'])} m (blocked at"
        " 0.13 m: toe against the face); peak foot-obstacle force "
        f"{fmt(o['obstacle_force_max_n'], 0)} N (the impact when the foot meets the face),"
        f" median while touching {fmt(o['obstacle_force_median_n'], 0)} N (the swing-force"
        " bound, 60 N per component; paper: ~32 N when blocked).",
        "",
        "Figures: fig07_forward_com_feet.png, fig08_states.png, fig14_epsilon_torque.png,"
        " fig15_cop.png"
        + (", fig12_push.png" if "push 75 N, 2 s (in place)" in runs else "")
        + " in docs/figures/paper001/.",
        "",
    ]
    DOC.write_text("\n".join(lines))
    print("wrote", DOC)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
