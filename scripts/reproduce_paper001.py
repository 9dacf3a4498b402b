#!/usr/bin/env python
"""Reproduce paper 001 section VI on the DYROS-RED-like biped; write docs/results_paper001.md
and small figures under docs/figures/paper001/ (like the paper's Fig. 7, 8, 12, 14, 15).

    .venv/bin/python scripts/reproduce_paper001.py [--quick] [--no-drop-height] [--out DIR]

--quick bounds the runs (3 steps, no push / ball / drop-height search) for a smoke
test; --no-drop-height skips the ball drop-height bisection (~2-4 min); --out writes the
document and the figures into DIR instead (DIR/results_paper001.md, DIR/figures/paper001/).
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from optobal.controllers.biped_efsm.params import R_M, WbcParams  # noqa: E402
from optobal.controllers.biped_efsm.scenario import WalkScenario  # noqa: E402
from optobal.controllers.biped_efsm.walk import (  # noqa: E402
    BALL_WATCH_S,
    SETTLE_AFTER_STAND_S,
    WalkResult,
    run_walk,
)
from optobal.experiments.report import MAJORITY_NEEDED, MAJORITY_RUNS  # noqa: E402
from optobal.robots.biped_efsm import (  # noqa: E402
    DEFAULT_BALL_MASS_KG,
    DEFAULT_ROD_LENGTH_M,
    JOINTS,
)

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "results_paper001.md"
FIG = ROOT / "docs" / "figures" / "paper001"
#: obstacle face: 0.13 m in front of the right toe (scenes/biped_efsm/scene_obstacle.xml)
OBSTACLE_FACE_X_M = 0.28
#: The ablation: paper 001's controller without the state-transition parameter epsilon.
NO_EPSILON = "efsm-oswbc-no-epsilon"
#: drop-height bisection (ball pendulum, cross-robot comparison): the bracket [m] (0.05
#: survived and 0.13 fell standing in the first measurements) and the resolution [m]
DROP_BRACKET_M = (0.05, 0.13)
DROP_RESOLUTION_M = 0.01
#: walking: the five runs per height release the ball this much later each (seed k:
#: 1.0 + k x 0.14 s), spreading the impact over one step cycle (~0.7 s)
WALK_RELEASE_STEP_S = 0.14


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


def fig_epsilon(with_eps: WalkResult, without: WalkResult, fig_dir: Path) -> None:
    """Fig. 14 with the paper's f_c^cor objective (appendix C as printed), where epsilon
    is what unloads the foot before the contact switch."""
    left = [i for i, n in enumerate(JOINTS) if n.startswith("left")]
    fig, ax = plt.subplots(4, 1, figsize=(7, 7.5), sharex=True)
    for a, r, title in ((ax[0], without, "without epsilon"), (ax[1], with_eps, "with epsilon")):
        s = r.series
        for i in left:
            a.plot(s["t"], s["torque"][:, i], lw=0.8, label=JOINTS[i])
        a.set_ylabel("torque [N m]")
        a.set_ylim(-320, 320)
        a.set_title(title + ", paper f_c^cor", fontsize=8)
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


def fig_obstacle(r: WalkResult, fig_dir: Path) -> None:
    """Like Fig. 10: the right foot and its reference in front of the obstacle."""
    s = r.series
    t = s["t"]
    right_swing = np.isin(s["state"], ["SSD", "SSA"]) & (s["support"] == "left")
    ref = np.where(right_swing[:, None], s["swing_target"], np.nan)
    fig, ax = plt.subplots(4, 1, figsize=(7, 7), sharex=True)
    ax[0].plot(t, s["sole_r"][:, 0], label="right sole x")
    ax[0].plot(t, ref[:, 0], "k:", label="reference x (right swing)")
    ax[0].plot(t, s["sole_r"][:, 0] + 0.15, lw=0.6, label="right toe x")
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
    fig.suptitle("Obstacle in front of the right foot (cf. Fig. 10)", fontsize=9)
    fig.tight_layout()
    fig.savefig(fig_dir / "fig10_obstacle.png", dpi=80)
    plt.close(fig)


def fig_push(r: WalkResult, fig_dir: Path) -> None:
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
    ax[3].plot(t, s["push_n"] / 100.0, "r", label="push / 100 [N]")
    ax[3].legend(fontsize=6)
    ax[3].set_xlabel("t [s]")
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle("75 N push on the upper body while walking in place (cf. Fig. 12)", fontsize=9)
    fig.tight_layout()
    fig.savefig(fig_dir / "fig12_push.png", dpi=80)
    plt.close(fig)


def fmt(x: float, digits: int = 3) -> str:
    return "n/a" if x is None or not np.isfinite(x) else f"{x:.{digits}f}"


def row(name: str, r: WalkResult) -> str:
    m = r.metrics
    return (
        f"| {name} | {r.outcome} | {fmt(r.sim_time_s, 1)} | {m['steps_landed']:.0f} | "
        f"{fmt(m['stand_s'], 1)} | "
        f"{fmt(m['walk_distance_m'])} | {fmt(m['walk_speed_m_s'])} | {fmt(m['ssd_mean_s'])} / "
        f"{fmt(m['ssa_mean_s'])} / {fmt(m['ds_mean_s'])} | {m['ssd_omitted']:.0f} | "
        f"{fmt(m['landing_error_mean_m'])} | {fmt(m['landing_tilt_max_rad'])} | "
        f"{fmt(m['cop_error_median_m'], 4)} / "
        f"{fmt(m['cop_error_p90_m'])} / {fmt(m['cop_error_within_0_02_fraction'], 2)} | "
        f"{fmt(m.get('ds_to_ssd_torque_jump_max_n_m', float('nan')), 0)} / "
        f"{fmt(m.get('ssa_to_ds_torque_jump_max_n_m', float('nan')), 0)} | "
        f"{fmt(m.get('unloading_force_at_switch_max_n', float('nan')), 1)} |"
    )


def ball_scenario(walking: bool, drop_m: float, k: int) -> WalkScenario:
    """The k-th of the runs at one drop height: seed k; walking in place also releases
    the ball WALK_RELEASE_STEP_S later per k. Watched BALL_WATCH_S after the release."""
    if walking:
        release = 1.0 + k * WALK_RELEASE_STEP_S
        return WalkScenario(task="in_place", disturbance="ball", drop_height_m=drop_m,
                            onset_s=release, seed=k, steps=20,
                            duration_s=release + BALL_WATCH_S)  # fmt: skip
    return WalkScenario(task="stand", disturbance="ball", drop_height_m=drop_m,
                        seed=k, duration_s=4.0)  # fmt: skip


def height_survived(walking: bool, drop_m: float, log: list[str]) -> bool:
    """The project's majority rule (optobal.experiments.report): MAJORITY_NEEDED of
    MAJORITY_RUNS runs survive (stops once the majority is decided)."""
    survived = fell = 0
    for k in range(MAJORITY_RUNS):
        r = run_walk(ball_scenario(walking, drop_m, k))
        survived += str(r.outcome) == "survived"
        fell += str(r.outcome) != "survived"
        if survived >= MAJORITY_NEEDED or fell > MAJORITY_RUNS - MAJORITY_NEEDED:
            break
    ok = survived >= MAJORITY_NEEDED
    log.append(f"{drop_m:.3f} m: {survived} of {survived + fell} survived "
               f"({'survived' if ok else 'fell'})")  # fmt: skip
    print("  drop", "walking" if walking else "standing", log[-1], flush=True)
    return ok


def max_drop_height(walking: bool) -> tuple[float | None, float | None, list[str]]:
    """Bisection on the drop height between DROP_BRACKET_M, to DROP_RESOLUTION_M. Returns
    (highest survived, lowest fallen, log); None where the bracket end did not hold."""
    lo, hi = DROP_BRACKET_M
    log: list[str] = []
    if not height_survived(walking, lo, log):
        return None, lo, log
    if height_survived(walking, hi, log):
        return hi, None, log
    while hi - lo > DROP_RESOLUTION_M + 1e-9:
        mid = round(0.5 * (lo + hi), 4)
        if height_survived(walking, mid, log):
            lo = mid
        else:
            hi = mid
    return lo, hi, log


def run_plan(quick: bool) -> list[tuple[str, WalkScenario]]:
    """The named runs of the document (bounded with --quick)."""
    steps = 3 if quick else None
    base = WalkScenario(task="forward", steps=steps)
    plan = [
        ("forward, epsilon", base),
        ("forward, no epsilon", dataclasses.replace(base, controller=NO_EPSILON)),
        ("forward 5 steps, epsilon", dataclasses.replace(base, steps=steps or 5)),
        ("forward, paper r = 0.08 m", dataclasses.replace(base, r_m=R_M)),
        ("forward, paper f_c^cor split, epsilon", base),
        ("forward, paper f_c^cor split, no epsilon",
         dataclasses.replace(base, controller=NO_EPSILON)),
        ("obstacle", WalkScenario(task="obstacle", steps=steps)),
        ("obstacle, paper (reference kept ahead)", WalkScenario(task="obstacle", steps=steps)),
    ]
    if not quick:
        plan += [
            ("push 75 N, 2 s (in place)", WalkScenario(task="push")),
            ("pendulum dh 0.05 m, standing", WalkScenario(
                task="stand", disturbance="ball", drop_height_m=0.05, duration_s=4.0)),
            ("pendulum dh 0.13 m, standing", WalkScenario(
                task="stand", disturbance="ball", drop_height_m=0.13, duration_s=4.0)),
            ("pendulum dh 0.05 m, walking in place", WalkScenario(
                task="in_place", disturbance="ball", drop_height_m=0.05, onset_s=1.0)),
        ]  # fmt: skip
    return plan


def run_all(plan: list[tuple[str, WalkScenario]]) -> dict[str, WalkResult]:
    """Run the plan; the f_c^cor and reference-kept-ahead runs with their WBC variants."""
    runs: dict[str, WalkResult] = {}
    overrides = {
        "f_c^cor": WbcParams(ds_distribution="paper"),
        "reference kept ahead": WbcParams(hold_blocked_swing=False),
    }
    for name, cfg in plan:
        wbc = next((v for k, v in overrides.items() if k in name), None)
        runs[name] = run_walk(cfg, wbc_params=wbc)
        print(name, runs[name].outcome, runs[name].reason, flush=True)
    return runs


def obstacle_lines(runs: dict[str, WalkResult]) -> list[str]:
    """The document's obstacle paragraph (Experiment #2, fig10_obstacle.png)."""
    lines: list[str] = []
    o = runs["obstacle"].metrics
    op = runs["obstacle, paper (reference kept ahead)"]
    lines += [
        f"Obstacle (fig10_obstacle.png): the right sole reached x = "
        f"{fmt(o['right_foot_max_x_m'])} m (toe at the face, {OBSTACLE_FACE_X_M} m); "
        f"{o['blocked_swings']:.0f} swings were blocked and held (ours), the robot walked "
        f"in place ({fmt(o['walk_distance_m'])} m of CoM travel in {o['steps_landed']:.0f} "
        f"steps) and stood at the end. Force on the blocked swing foot: median "
        f"{fmt(o['obstacle_force_swing_median_n'], 0)} N while touching, max "
        f"{fmt(o['obstacle_force_swing_max_n'], 0)} N (the impact when the foot meets the "
        "face, then the 60 N swing bound until the block is detected; paper: ~32 N max when "
        f"blocked). In DS the landed right foot rests against the face (max "
        f"{fmt(o['obstacle_force_ds_max_n'], 0)} N, the WBC's internal force between the "
        "feet). With the paper's reference kept ahead of the blocked foot: "
        f"{op.outcome} ({op.reason}) after {op.metrics['steps_landed']:.0f} steps, landing "
        f"tilt up to {fmt(op.metrics['landing_tilt_max_rad'], 2)} rad.",
        "",
    ]
    return lines


def document(runs: dict[str, WalkResult], drops: dict, quick: bool) -> list[str]:
    """The lines of docs/results_paper001.md."""
    lines = [
        "# Paper 001 results: E-FSM walking with the OS-WBC (DYROS-RED-like biped)",
        "",
        "Generated by `scripts/reproduce_paper001.py`"
        + (" --quick (bounded runs)" if quick else "")
        + ". Simulation and control at 1 kHz (the paper: 2 kHz);",
        "the paper's E-FSM and WBC parameters except r (0.06 m for this model, see",
        "docs/controllers/biped_efsm.md). Seed 0. Metrics as in",
        "`optobal/controllers/biped_efsm/metrics.py`. Walks end with DS -> STOP -> STAND (ours)",
        f"and stop {SETTLE_AFTER_STAND_S:g} s after STAND begins (column 'stand').",
        "",
        "| run | outcome | sim [s] | steps | stand [s] | CoM distance [m] | speed [m/s] "
        "| SSD / SSA / DS mean [s] | SSD omitted | landing error [m] | landing tilt max [rad] "
        "| CoP err median / p90 [m] / frac <= 0.02 "
        "| torque jump at DS->SSD / SSA->DS [N m] | unloading-foot force at the switch [N] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    lines += [row(name, r) for name, r in runs.items()]
    lines += ["", "Reasons: " + "; ".join(f"{n}: {r.reason}" for n, r in runs.items()), ""]
    lines += [
        "Transition torques (Fig. 14, fig14_epsilon_torque.png) use the paper's f_c^cor "
        "objective: there epsilon is what drives the unloading foot's wrench to zero "
        "before the contact switch (column 'unloading-foot force'); with the default "
        "per-normal-force split the foot is already unloaded without epsilon.",
        "",
    ]
    if "push 75 N, 2 s (in place)" in runs:
        m = runs["push 75 N, 2 s (in place)"].metrics
        lines += [
            "Push: longest SSA overlapping the push "
            f"{fmt(m.get('push_ssa_max_s', float('nan')), 2)} s"
            f" (paper: the SSA could not end for ~2 s); minimum |CoM x velocity| in O_w while"
            f" pushed {fmt(m.get('push_com_speed_min_m_s', float('nan')), 4)} m/s.",
            "",
        ]
    lines += obstacle_lines(runs)
    if drops:
        lines += [
            "Pendulum ball (cross-robot comparison, scenes/biped_efsm/scene_pendulum.xml: "
            f"{DEFAULT_BALL_MASS_KG:g} kg, rod {DEFAULT_ROD_LENGTH_M:.1f} m, hitting the front): "
            "largest survivable drop height by "
            f"bisection on [{DROP_BRACKET_M[0]}, {DROP_BRACKET_M[1]}] m to "
            f"{DROP_RESOLUTION_M} m; a height counts as survived when {MAJORITY_NEEDED} of "
            f"{MAJORITY_RUNS} runs survive (seeds 0-4, stopped once decided; walking in "
            f"place also releases the ball {WALK_RELEASE_STEP_S} s later per seed, spreading "
            f"the impact over a step cycle); each run is watched {BALL_WATCH_S:g} s after the "
            "release.",
            "",
            "| condition | highest survived [m] | lowest fallen [m] | tested |",
            "|---|---|---|---|",
        ]
        for cond, (ok, bad, log) in drops.items():
            lines.append(f"| {cond} | {fmt(ok, 3)} | {fmt(bad, 3)} | {'; '.join(log)} |")
        lines.append("")
    lines += [
        "Figures: fig07_forward_com_feet.png, fig08_states.png, fig10_obstacle.png,"
        " fig14_epsilon_torque.png, fig15_cop.png"
        + (", fig12_push.png" if "push 75 N, 2 s (in place)" in runs else "")
        + " in docs/figures/paper001/.",
        "",
    ]
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="3 steps, no push or ball")
    ap.add_argument("--no-drop-height", action="store_true", help="skip the bisection")
    ap.add_argument("--out", type=Path, metavar="DIR",
                    help="write DIR/results_paper001.md and DIR/figures/paper001/ instead")
    args = ap.parse_args()
    doc = DOC if args.out is None else args.out / DOC.name
    fig_dir = FIG if args.out is None else args.out / "figures" / FIG.name
    fig_dir.mkdir(parents=True, exist_ok=True)
    runs = run_all(run_plan(args.quick))
    fig_forward(runs["forward, epsilon"], fig_dir)
    fig_epsilon(
        runs["forward, paper f_c^cor split, epsilon"],
        runs["forward, paper f_c^cor split, no epsilon"],
        fig_dir,
    )
    fig_obstacle(runs["obstacle"], fig_dir)
    if "push 75 N, 2 s (in place)" in runs:
        fig_push(runs["push 75 N, 2 s (in place)"], fig_dir)
    drops = {}
    if not (args.quick or args.no_drop_height):
        for walking in (False, True):
            drops["walking in place" if walking else "standing"] = max_drop_height(walking)

    lines = document(runs, drops, args.quick)
    doc.write_text("\n".join(lines))
    print("wrote", doc)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
