#!/usr/bin/env python
"""Reproduce paper 001 section VI on the DYROS-RED-like biped; write docs/results_paper001.md
(with its side-by-side table against the paper) and small figures under
docs/figures/paper001/ (like the paper's Fig. 7, 8, 10, 12, 14, 15).

    .venv/bin/python scripts/reproduce_paper001.py [--quick] [--no-drop-height] [--out DIR]

Runs: Experiment #1 (forward walking, and its variants), Experiment #2 (the obstacle,
the paper's controller and the held-swing variant, seeds 0-4), Experiment #3 (the
blocking human, seeds 0-9; and the open-loop 75 N push, seeds 0-9), the epsilon ablation
of sec. VI-D-1 through a grid of joint torque loops, and the cross-robot ball pendulum.
--quick bounds every run (a smoke test); --no-drop-height skips the ball drop-height
bisection; --out writes DIR/results_paper001.md and DIR/figures/paper001/ instead.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from optobal.controllers.biped_efsm import figures
from optobal.controllers.biped_efsm.actuator import step_overshoot
from optobal.controllers.biped_efsm.params import (
    BLOCK_FORCE_PAPER_N,
    BLOCK_STIFFNESS_N_M,
    COP_ERROR_PAPER_M,
    NO_EPSILON_FALL_PAPER_S,
    OBSTACLE_FORCE_PAPER_N,
    R_M,
    WALK_SPEED_PAPER_M_S,
    WbcParams,
)
from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.controllers.biped_efsm.walk import (
    BALL_WATCH_S,
    SETTLE_AFTER_STAND_S,
    WalkResult,
    run_walk,
)
from optobal.experiments.report import MAJORITY_NEEDED, MAJORITY_RUNS
from optobal.robots.biped_efsm import DEFAULT_BALL_MASS_KG, DEFAULT_ROD_LENGTH_M

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "results_paper001.md"
FIG = ROOT / "docs" / "figures" / "paper001"
NO_EPSILON = "efsm-oswbc-no-epsilon"
HOLD_SWING = "efsm-oswbc-hold-swing"
#: "approximately X" in the paper (0.11 m/s, ~32 N, ~75 N) read as X +- 20 %: the numbers
#: are read off plots of one hardware run and rounded to two digits.
APPROX_REL = 0.20
#: "mostly between 0 and 0.02 m" (Fig. 15) read as: more than half the samples.
MOSTLY = 0.5
#: Seeds per disturbance experiment (the issue: the block at seeds 0-9).
BLOCK_SEEDS = tuple(range(10))
OBSTACLE_SEEDS = tuple(range(5))
#: The epsilon ablation (sec. VI-D-1, "a scenario identical to that of Experiment #1"):
#: forward walking, the paper's f_c^cor split (appendix C as printed: there epsilon is
#: what unloads the foot), watched ABLATION_S (the paper's robot fell after ~1 s);
#: torque loops: ideal (None), then natural frequencies [Hz] x damping ratios.
ABLATION_S = 4.0
ABLATION_BANDWIDTHS_HZ = (50.0, 30.0, 20.0, 15.0, 10.0)
ABLATION_DAMPING = (0.3, 0.1)
ABLATION_SEEDS = (0, 1, 2)
#: drop-height bisection (ball pendulum, cross-robot comparison): the bracket [m] (0.05
#: survived and 0.13 fell standing in the first measurements) and the resolution [m]
DROP_BRACKET_M = (0.05, 0.13)
DROP_RESOLUTION_M = 0.01
#: walking: the five runs per height release the ball this much later each (seed k:
#: 1.0 + k x 0.14 s), spreading the impact over one step cycle (~0.7 s)
WALK_RELEASE_STEP_S = 0.14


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


def forward_plan(quick: bool) -> dict[str, tuple[WalkScenario, WbcParams | None]]:
    """Experiment #1 and its variants (bounded with --quick)."""
    steps = 3 if quick else None
    base = WalkScenario(task="forward", steps=steps)
    paper_split = WbcParams(ds_distribution="paper")
    return {
        "forward, epsilon": (base, None),
        "forward, no epsilon": (dataclasses.replace(base, controller=NO_EPSILON), None),
        "forward 5 steps, epsilon": (dataclasses.replace(base, steps=steps or 5), None),
        "forward, paper r = 0.08 m": (dataclasses.replace(base, r_m=R_M), None),
        "forward, paper f_c^cor split, epsilon": (base, paper_split),
        "forward, paper f_c^cor split, no epsilon":
            (dataclasses.replace(base, controller=NO_EPSILON), paper_split),
    }  # fmt: skip


def run_named(plan: dict[str, tuple[WalkScenario, WbcParams | None]]) -> dict[str, WalkResult]:
    runs = {}
    for name, (cfg, wbc) in plan.items():
        runs[name] = run_walk(cfg, wbc_params=wbc)
        print(name, runs[name].outcome, runs[name].reason, flush=True)
    return runs


def run_seeds(base: WalkScenario, seeds: tuple[int, ...], label: str) -> list[WalkResult]:
    out = []
    for k in seeds:
        out.append(run_walk(dataclasses.replace(base, seed=k)))
        r = out[-1]
        print(label, "seed", k, r.outcome, r.reason, f"{r.sim_time_s:.2f} s", flush=True)
    return out


def experiments(quick: bool) -> dict[str, list[WalkResult]]:
    """Experiments #2 and #3 over seeds: the paper's controller and the variants."""
    seeds = (0,) if quick else None
    short = {"steps": 5, "onset_s": 0.0} if quick else {}
    block = WalkScenario(task="block", **short)
    return {
        "block": run_seeds(block, seeds or BLOCK_SEEDS, "block"),
        "push": run_seeds(WalkScenario(task="push", **short), seeds or BLOCK_SEEDS, "push"),
        "obstacle": run_seeds(WalkScenario(task="obstacle", steps=3 if quick else None),
                              seeds or OBSTACLE_SEEDS, "obstacle"),
        "obstacle, held swing": run_seeds(
            WalkScenario(task="obstacle", controller=HOLD_SWING, steps=3 if quick else None),
            seeds or OBSTACLE_SEEDS, "obstacle held"),
    }  # fmt: skip


def ablation(quick: bool) -> dict[tuple, dict[str, list[WalkResult]]]:
    """The epsilon ablation: (bandwidth, damping) -> controller -> runs over the seeds."""
    cells: list[tuple[float | None, float | None]] = [(None, None)]
    bands = ABLATION_BANDWIDTHS_HZ[2:3] if quick else ABLATION_BANDWIDTHS_HZ
    cells += [(f, z) for z in ABLATION_DAMPING[: 1 if quick else None] for f in bands]
    seeds = ABLATION_SEEDS[:1] if quick else ABLATION_SEEDS
    wbc = WbcParams(ds_distribution="paper")
    out: dict[tuple, dict[str, list[WalkResult]]] = {}
    for f, z in cells:
        loop = {} if f is None else {"torque_bandwidth_hz": f, "torque_damping_ratio": z}
        out[(f, z)] = {}
        for c in ("efsm-oswbc", NO_EPSILON):
            runs = []
            for k in seeds:
                cfg = WalkScenario(task="forward", controller=c, seed=k,
                                   duration_s=2.0 if quick else ABLATION_S, **loop)  # fmt: skip
                runs.append(run_walk(cfg, wbc_params=wbc))
            out[(f, z)][c] = runs
            print("ablation", f, z, c, [str(r.outcome) for r in runs], flush=True)
    return out


def survived(runs: list[WalkResult]) -> int:
    return sum(str(r.outcome) == "survived" for r in runs)


def med(runs: list[WalkResult], key: str) -> float:
    vals = [r.metrics.get(key, float("nan")) for r in runs]
    vals = [v for v in vals if np.isfinite(v)]
    return float(np.median(vals)) if vals else float("nan")


def within(ours: float, paper: float, rel: float) -> bool:
    return bool(np.isfinite(ours) and abs(ours - paper) <= rel * paper)


def yes(ok: bool) -> str:
    return "yes" if ok else "**no**"


def decisive_cells(abl: dict) -> list[tuple]:
    """Torque loops where epsilon decides the outcome as in the paper: every run with
    epsilon survives and every run without it falls."""
    return [cell for cell, by in abl.items()
            if survived(by["efsm-oswbc"]) == len(by["efsm-oswbc"])
            and survived(by[NO_EPSILON]) == 0]  # fmt: skip


def paper_table(fwd: dict[str, WalkResult], ex: dict[str, list[WalkResult]], abl: dict):
    """The side-by-side rows: (what, paper, ours, reproduced)."""
    f = fwd["forward, epsilon"].metrics
    planned = fwd["forward, epsilon"].scenario.steps
    block, obst = ex["block"], ex["obstacle"]
    n, no = len(block), len(obst)
    force = med(block, "block_force_median_n")
    held = sum(r.metrics.get("block_ssa_fraction", 0.0) == 1.0 for r in block)
    resumed = sum(str(r.outcome) == "survived" and r.metrics.get("steps_after_release", 0) >= 2
                  for r in block)  # fmt: skip
    ob_force = med(obst, "obstacle_force_swing_median_n")
    need = (no // 2) + 1
    ideal = abl[(None, None)]
    cells = decisive_cells(abl)
    loops = "; ".join(f"{c[0]:g} Hz, zeta {c[1]:g}" for c in cells if c[0] is not None)
    return [
        (f"#1 forward walking, {planned} steps of 0.1 m", "walks (11 steps)",
         f"{fwd['forward, epsilon'].outcome}, {f['steps_landed']:.0f} steps",
         yes(str(fwd["forward, epsilon"].outcome) == "survived"
             and f["steps_landed"] == planned)),
        ("#1 walking speed [m/s]", f"~{WALK_SPEED_PAPER_M_S:g}", fmt(f["walk_speed_m_s"]),
         yes(within(f["walk_speed_m_s"], WALK_SPEED_PAPER_M_S, APPROX_REL))),
        ("#1 the SSD after the first DS is omitted (Fig. 8)", "yes",
         f"{f['ssd_omitted']:.0f} omitted", yes(f["ssd_omitted"] >= 1)),
        ("#1 expected vs measured CoP error (Fig. 15)", f"mostly <= {COP_ERROR_PAPER_M:g} m",
         f"{fmt(f['cop_error_within_0_02_fraction'], 2)} of samples <= {COP_ERROR_PAPER_M:g} m",
         yes(f["cop_error_within_0_02_fraction"] > MOSTLY)),
        ("#2 obstacle, reference kept ahead: walks in place", "walks",
         f"{survived(obst)} of {no} seeds survive", yes(survived(obst) >= need)),
        ("#2 force on the blocked swing foot [N]", f"~{OBSTACLE_FORCE_PAPER_N:g} (max)",
         f"{fmt(ob_force, 0)} (median while touching, median of seeds)",
         yes(within(ob_force, OBSTACLE_FORCE_PAPER_N, APPROX_REL))),
        ("#3 blocked: the SSA cannot terminate", "holds ~2 s",
         f"held in {held} of {n} seeds", yes(held == n)),
        ("#3 blocking force along x of O_w [N]", f"~{BLOCK_FORCE_PAPER_N:g}",
         f"{fmt(force, 1)} (median of {n} seeds)",
         yes(within(force, BLOCK_FORCE_PAPER_N, APPROX_REL))),
        ("#3 after the release walking resumes", "resumes",
         f"{resumed} of {n} seeds (>= 2 steps, then standing)", yes(resumed == n)),
        ("VI-D-1 without epsilon the robot falls, with it walks (ideal torques)",
         f"falls after ~{NO_EPSILON_FALL_PAPER_S:g} s",
         f"without: {survived(ideal[NO_EPSILON])} of {len(ideal[NO_EPSILON])} survive; with: "
         f"{survived(ideal['efsm-oswbc'])} of {len(ideal['efsm-oswbc'])}",
         yes((None, None) in cells)),
        ("VI-D-1 the same through a torque loop (grid below)",
         f"falls after ~{NO_EPSILON_FALL_PAPER_S:g} s",
         f"{len(cells) - ((None, None) in cells)} of {len(abl) - 1} loops: {loops or 'none'}",
         yes(bool(loops))),
    ]  # fmt: skip


def table_lines(rows: list[tuple[str, ...]], header: tuple[str, ...]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]


def block_lines(ex: dict[str, list[WalkResult]]) -> list[str]:
    """Experiment #3: the blocking hand per seed, and the open-loop push beside it."""
    rows = []
    for r, p in zip(ex["block"], ex["push"], strict=True):
        m = r.metrics
        rows.append((
            r.scenario.seed, f"{r.outcome}", fmt(m.get("block_force_median_n"), 1),
            fmt(m.get("block_force_max_n"), 1), fmt(m.get("block_force_lipm_median_n"), 1),
            fmt(m.get("block_pull_max_n"), 1), fmt(m.get("block_ssa_fraction"), 2),
            fmt(m.get("block_com_speed_max_m_s"), 4), f"{m.get('steps_after_release', 0):.0f}",
            f"{p.outcome} ({p.reason}, {p.sim_time_s:.1f} s)",
        ))  # fmt: skip
    b = ex["block"][0].scenario
    return [
        "## Experiment #3: a human blocks the upper body", "",
        f"Walking in place; at the first right-foot SSA from {b.onset_s:g} s a hand is "
        "anchored where the upper body's CoM is and holds it horizontally (a spring-damper "
        f"of {BLOCK_STIFFNESS_N_M:g} N/m, critically damped) for {b.push_duration_s:g} s, "
        "its gains ramped in 0.2 s and out in 0.4 s (the person reducing the force). "
        "Force: the hand's force against x of O_w while fully engaged; LIPM: "
        "m g (x_m - x_p^des) / z, the force that eq. 1 says balances the SSA's CoP with the "
        "CoM at rest. Last column: the same seed with the open-loop 75 N push instead "
        "(the previous reading of Experiment #3, task `push`).", "",
        *table_lines(rows, ("seed", "outcome", "force median [N]", "force max [N]",
                            "LIPM [N]", "hand pulled max [N]", "SSA fraction held",
                            "CoM speed max [m/s]", "steps after release",
                            "open-loop 75 N push")),
        "", f"Open-loop push: {survived(ex['push'])} of {len(ex['push'])} seeds survive; the "
        f"blocking hand: {survived(ex['block'])} of {len(ex['block'])}.", "",
    ]  # fmt: skip


def obstacle_lines(ex: dict[str, list[WalkResult]]) -> list[str]:
    """Experiment #2 per seed: the paper's reference kept ahead, and the held variant."""
    rows = []
    for name in ("obstacle", "obstacle, held swing"):
        for r in ex[name]:
            m = r.metrics
            right = [ld for ld in r.landings if ld["foot"] == "right"]
            worst = max(right, key=lambda ld: ld["tilt_rad"]) if right else None
            rows.append((
                r.scenario.controller, r.scenario.seed, f"{r.outcome} ({r.reason})",
                f"{m['steps_landed']:.0f}", fmt(m["right_foot_max_x_m"]),
                fmt(worst["tilt_rad"] if worst else float("nan"), 3),
                fmt(worst["position"][2] if worst else float("nan"), 3),
                fmt(m["obstacle_force_swing_median_n"], 0), fmt(m["obstacle_force_swing_max_n"], 0),
                f"{m['blocked_swings']:.0f}",
            ))  # fmt: skip
    return [
        "## Experiment #2: the obstacle", "",
        f"The obstacle's face is {figures.OBSTACLE_FACE_X_M} m from the start (0.13 m in "
        "front of the right toe). `efsm-oswbc` keeps the blocked foot's reference ahead, "
        f"as the paper; `{HOLD_SWING}` holds it where the foot was blocked (ours). Worst "
        "right landing: the right foot's landing with the largest sole tilt, its tilt and "
        "its sole height above the floor when SSA ended.", "",
        *table_lines(rows, ("controller", "seed", "outcome", "steps", "right sole max x [m]",
                            "worst right landing tilt [rad]", "its sole height [m]",
                            "swing force median [N]", "swing force max [N]",
                            "blocked swings held")),
        "",
    ]  # fmt: skip


def ablation_lines(abl: dict) -> list[str]:
    rows = []
    for (f, z), by in abl.items():
        loop = "ideal" if f is None else f"{f:g} Hz, zeta {z:g} ({step_overshoot(z):.0%})"
        cells = [loop]
        for c in ("efsm-oswbc", NO_EPSILON):
            runs = by[c]
            falls = [r.sim_time_s for r in runs if str(r.outcome) != "survived"]
            cells += [f"{survived(runs)}/{len(runs)}",
                      fmt(float(np.median(falls)), 2) if falls else "-",
                      f"{fmt(med(runs, 'ds_to_ssd_torque_jump_max_n_m'), 0)} / "
                      f"{fmt(med(runs, 'ssa_to_ds_torque_jump_max_n_m'), 0)}",
                      fmt(med(runs, "unloading_force_at_switch_max_n"), 1)]  # fmt: skip
        rows.append(tuple(cells))
    return [
        "## The epsilon ablation through a joint torque loop (sec. VI-D-1)", "",
        "Forward walking (Experiment #1), the paper's f_c^cor split, each run watched "
        f"{ABLATION_S:g} s, seeds {', '.join(map(str, ABLATION_SEEDS))}. Torque loop "
        "(`optobal/controllers/biped_efsm/actuator.py`): the reference delayed one 1 kHz "
        "period, then a second-order loop of the natural frequency and damping ratio "
        "given (its step overshoot in brackets). Jumps: the largest joint-torque change "
        "of the reference in the period of a DS->SSD / SSA->DS switch (median of seeds).", "",
        *table_lines(rows, ("torque loop", "eps: survived", "eps: fall [s]",
                            "eps: jump DS->SSD / SSA->DS [N m]", "eps: unloading force [N]",
                            "no eps: survived", "no eps: fall [s]",
                            "no eps: jump DS->SSD / SSA->DS [N m]",
                            "no eps: unloading force [N]")),
        "",
    ]  # fmt: skip


def document(fwd: dict, ex: dict, abl: dict, drops: dict, quick: bool) -> list[str]:
    """The lines of docs/results_paper001.md."""
    lines = [
        "# Paper 001 results: E-FSM walking with the OS-WBC (DYROS-RED-like biped)", "",
        "Generated by `scripts/reproduce_paper001.py`" + (" --quick (bounded runs)" if quick
                                                          else "")
        + ". Simulation and control at 1 kHz (the paper: 2 kHz); the paper's E-FSM and WBC "
        "parameters except r (0.06 m for this model, see docs/controllers/biped_efsm.md). "
        "Metrics: `optobal/controllers/biped_efsm/metrics.py`. Walks end with DS -> STOP -> "
        f"STAND (ours) and stop {SETTLE_AFTER_STAND_S:g} s after STAND begins.", "",
        "## Paper against ours", "",
        f"'Approximately X' in the paper counts as reproduced within +-{APPROX_REL:.0%}; "
        f"'mostly' as more than {MOSTLY:.0%} of the samples; a seeded claim needs every seed "
        "(the obstacle: a majority).", "",
        *table_lines(paper_table(fwd, ex, abl), ("paper 001", "paper", "ours", "reproduced")),
        "", "## Experiment #1 and its variants (seed 0)", "",
        "| run | outcome | sim [s] | steps | stand [s] | CoM distance [m] | speed [m/s] "
        "| SSD / SSA / DS mean [s] | SSD omitted | landing error [m] | landing tilt max [rad] "
        "| CoP err median / p90 [m] / frac <= 0.02 "
        "| torque jump at DS->SSD / SSA->DS [N m] | unloading-foot force at the switch [N] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
        *[row(name, r) for name, r in fwd.items()], "",
    ]  # fmt: skip
    lines += block_lines(ex) + obstacle_lines(ex) + ablation_lines(abl)
    if drops:
        lines += [
            "## Pendulum ball (cross-robot comparison)", "",
            f"scenes/biped_efsm/scene_pendulum.xml: {DEFAULT_BALL_MASS_KG:g} kg, rod "
            f"{DEFAULT_ROD_LENGTH_M:.1f} m, hitting the front. Largest survivable drop height "
            f"by bisection on [{DROP_BRACKET_M[0]}, {DROP_BRACKET_M[1]}] m to "
            f"{DROP_RESOLUTION_M} m; a height counts as survived when {MAJORITY_NEEDED} of "
            f"{MAJORITY_RUNS} runs survive (seeds 0-4, stopped once decided; walking in place "
            f"also releases the ball {WALK_RELEASE_STEP_S} s later per seed); each run is "
            f"watched {BALL_WATCH_S:g} s after the release.", "",
            "| condition | highest survived [m] | lowest fallen [m] | tested |",
            "|---|---|---|---|",
        ]  # fmt: skip
        for cond, (ok, bad, log) in drops.items():
            lines.append(f"| {cond} | {fmt(ok, 3)} | {fmt(bad, 3)} | {'; '.join(log)} |")
        lines.append("")
    lines += [
        "Figures (docs/figures/paper001/): fig07_forward_com_feet.png, fig08_states.png, "
        "fig15_cop.png (forward, seed 0); fig10_obstacle.png (paper controller, seed 0), "
        "fig10_obstacle_held.png (held swing, seed 0); fig12_block.png, fig12_push.png "
        "(seed 0); fig14_epsilon_torque.png (the applied torques of the ablation's "
        f"{ABLATION_BANDWIDTHS_HZ[2]:g} Hz, zeta {ABLATION_DAMPING[0]:g} loop, seed 0).", "",
    ]  # fmt: skip
    return lines


def write_figures(fwd: dict, ex: dict, abl: dict, fig_dir: Path, quick: bool) -> None:
    figures.fig_forward(fwd["forward, epsilon"], fig_dir)
    cell = (ABLATION_BANDWIDTHS_HZ[2], ABLATION_DAMPING[0])
    note = f"{cell[0]:g} Hz loop, zeta {cell[1]:g}, paper f_c^cor"
    figures.fig_epsilon(abl[cell]["efsm-oswbc"][0], abl[cell][NO_EPSILON][0], fig_dir, note)
    figures.fig_obstacle(ex["obstacle"][0], fig_dir / "fig10_obstacle.png",
                         "Obstacle, reference kept ahead (paper)")  # fmt: skip
    figures.fig_obstacle(ex["obstacle, held swing"][0], fig_dir / "fig10_obstacle_held.png",
                         "Obstacle, blocked swing held (ours)")  # fmt: skip
    figures.fig_held(ex["block"][0], fig_dir / "fig12_block.png",
                     "A hand blocks the upper body while walking in place")  # fmt: skip
    figures.fig_held(ex["push"][0], fig_dir / "fig12_push.png",
                     "Open-loop 75 N push while walking in place")  # fmt: skip


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="bounded runs, one seed each")
    ap.add_argument("--no-drop-height", action="store_true", help="skip the bisection")
    ap.add_argument(
        "--out",
        type=Path,
        metavar="DIR",
        help="write DIR/results_paper001.md and DIR/figures/paper001/ instead",
    )
    args = ap.parse_args()
    doc = DOC if args.out is None else args.out / DOC.name
    fig_dir = FIG if args.out is None else args.out / "figures" / FIG.name
    fig_dir.mkdir(parents=True, exist_ok=True)
    fwd = run_named(forward_plan(args.quick))
    ex = experiments(args.quick)
    abl = ablation(args.quick)
    write_figures(fwd, ex, abl, fig_dir, args.quick)
    drops = {}
    if not (args.quick or args.no_drop_height):
        for walking in (False, True):
            drops["walking in place" if walking else "standing"] = max_drop_height(walking)
    doc.write_text("\n".join(document(fwd, ex, abl, drops, args.quick)))
    print("wrote", doc)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
