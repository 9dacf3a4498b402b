#!/usr/bin/env python
"""Reproduce paper 000 (quadruped decoupling trot) and write docs/results_paper000.md.

Runs the 0.5 m/s trot with and without region intervention (RIC), the ablations behind
the "Differences and why" section (the first version's touch-down aim; RIC's x force
applied without the lateral part that eq. 31 gives it), and the cross-robot disturbances
(lateral and frontal impulses, the pendulum ball scaled to body mass), then writes the
side-by-side table against the paper (each row reproduced or not, by the tolerances
below), the ablation table, the differences computed from those runs, and small figures
like the paper's Fig. 11-17.

    python scripts/reproduce_paper000.py [--duration 20] [--quick] [--out MD] [--figures DIR]

``--quick`` bounds the run (5 s trots, no disturbances) for a smoke test; with ``--out``
and ``--figures`` elsewhere it leaves docs/ alone.
"""

from __future__ import annotations

import argparse
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np

from optobal.controllers.quadruped_decoupling import gait
from optobal.controllers.quadruped_decoupling.controller import (
    CONTROLLER_NO_RIC,
    CONTROLLER_RIC,
    FIRST_VERSION_AIM_M,
)
from optobal.controllers.quadruped_decoupling.figures import plot_forces, plot_states
from optobal.controllers.quadruped_decoupling.metrics import steady_window
from optobal.controllers.quadruped_decoupling.params import DIAGONALS, VmcGains
from optobal.controllers.quadruped_decoupling.scenario import TrotConfig
from optobal.controllers.quadruped_decoupling.trot import TrotResult, TrotRun, run_trot
from optobal.robots.quadruped_decoupling import BALL_MASS_KG, HIP_OFFSET_M, L0_M

#: |d_y / d_x| of a trot diagonal in the home posture: the support line's slope.
DIAGONAL_SLOPE = (HIP_OFFSET_M[1] + L0_M) / HIP_OFFSET_M[0]

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "results_paper000.md"
FIG_DIR = REPO / "docs" / "figures" / "paper000"

# Paper 000 sec. 4.2-4.4 (with RIC, without RIC), read from its text. The average speed
# and E are values; every other number is a bound the text states ("less than",
# "within", "from -0.004 to 0.005 m": the range 0.009 m).
PAPER = {
    "average_speed_m_s": (0.50, 0.43),
    "speed_range_m_s": (0.19, 0.20),
    "lateral_range_m": (0.009, 0.0012),
    "lateral_max_m": (0.005, 0.0012),
    "height_range_m": (0.003, 0.003),
    "vertical_speed_range_m_s": (0.05, 0.05),
    "roll_range_rad": (0.0036, 0.002),
    "pitch_range_rad": (0.0013, 0.0013),
    "yaw_range_rad": (0.001, 0.0009),
    "roll_rate_range_rad_s": (0.035, 0.03),
    "pitch_rate_range_rad_s": (0.045, 0.043),
    "yaw_rate_range_rad_s": (0.047, 0.045),
    "force_x_range_n": (200.0, 200.0),
    "force_y_range_n": (80.0, 0.6),
    "force_z_range_n": (30.0, 30.0),
    "evaluation_index": (0.9929, 0.9010),
}
#: Value rows and their tolerance: the speed within 2 % of the paper's (issue 19's
#: criterion); E within the change of E that a 2 % speed error makes (eq. 33:
#: 0.02 x 0.5 / sqrt(0.5) = 0.0141). Rows not listed are bounds: reproduced when ours
#: is at most the paper's.
SPEED_TOLERANCE = 0.02
VALUE_TOLERANCE = {
    "average_speed_m_s": ("rel", SPEED_TOLERANCE),
    "evaluation_index": ("abs", SPEED_TOLERANCE * 0.5 / math.sqrt(0.5)),
}
LABELS = {
    "average_speed_m_s": "average x speed [m/s]",
    "speed_range_m_s": "x speed range [m/s]",
    "lateral_range_m": "lateral displacement range [m]",
    "lateral_max_m": "max lateral displacement P_Ymax [m]",
    "height_range_m": "z range [m]",
    "vertical_speed_range_m_s": "z speed range [m/s]",
    "roll_range_rad": "roll range [rad]",
    "pitch_range_rad": "pitch range [rad]",
    "yaw_range_rad": "yaw range [rad]",
    "roll_rate_range_rad_s": "roll rate range [rad/s]",
    "pitch_rate_range_rad_s": "pitch rate range [rad/s]",
    "yaw_rate_range_rad_s": "yaw rate range [rad/s]",
    "force_x_range_n": "x virtual force range [N]",
    "force_y_range_n": "y virtual force range [N]",
    "force_z_range_n": "z virtual force range [N]",
    "evaluation_index": "evaluation index E (eq. 33)",
}
#: What the ablation table shows of each run (the gait metrics of `metrics.gait_metrics`).
ABLATION_LABELS = {
    "average_speed_m_s": "average x speed [m/s]",
    "ric_speed_m_s": "mean x speed while RIC acts [m/s]",
    "touchdown_phase_s": "swing touch-down, into the half period [s]",
    "switch_speed_m_s": "x speed at the switches, mean [m/s]",
    "switch_speed_spread_m_s": "x speed at the switches, std [m/s]",
    "switch_lateral_speed_m_s": "mean abs y speed at the switches [m/s]",
    "ric_lateral_ratio": "while RIC acts: sum abs F_y / sum abs F_x",
    "pitch_range_rad": "pitch range [rad]",
    "evaluation_index": "E (eq. 33)",
}


def _fmt(value: float | None) -> str:
    if value is None:
        return "-"
    if value != value:  # NaN
        return "n/a"
    return f"{value:.4g}"


def _progress(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def reproduced(key: str, ours: float, paper: float) -> bool:
    """The row's verdict: a value within its tolerance, or a bound not exceeded."""
    if ours != ours:  # NaN: not measured (the run ended first)
        return False
    if key in VALUE_TOLERANCE:
        kind, tol = VALUE_TOLERANCE[key]
        return abs(ours - paper) <= (tol * abs(paper) if kind == "rel" else tol)
    return ours <= paper


class PureXRicRun(TrotRun):
    """Ablation, not a controller: the trot without RIC, plus eq. 3's RIC x force
    B_px (V_d - V) applied to the trunk CoM as an external force while the CMPG is in N
    (eq. 30). It is the paper's intervention without the lateral part that the ground
    must give it under eq. 31 (no foot force of a diagonal stance can do this): it
    isolates what that lateral part does to the next stance."""

    def disturbance(self, i: int) -> None:
        super().disturbance(i)
        if self.halted:
            return
        ctrl, state = self.controller, self.reader.read(self.data)
        feet, _, _ = ctrl.feet_in_body(state)
        contact = feet - np.array([0.0, 0.0, ctrl.geometry.foot_radius_m])
        a, b = DIAGONALS[ctrl.last.stance if ctrl.last is not None else 0]
        inside = gait.in_region(np.zeros(3), contact[a], contact[b], ctrl.gait.region_dy_m,
                                ctrl.gait.region_dy_prime_m)  # fmt: skip
        v_error = ctrl.speed_m_s - state.trunk_velocity_m_s[0]
        self.data.xfrc_applied[self.trunk, 0] = ctrl.gains.b_px * v_error if inside else 0.0


def _run(name: str, config: TrotConfig, **kwargs) -> TrotResult:
    t0 = time.perf_counter()
    r = run_trot(config, **kwargs)
    _progress(f"{name}: {r.outcome} ({r.reason}) in {time.perf_counter() - t0:.1f} s")
    return r


def run_pair(duration_s: float, **kwargs) -> tuple[TrotResult, TrotResult]:
    """The trot with RIC and without, same scenario otherwise."""
    return tuple(  # type: ignore[return-value]
        _run(
            f"trot {c} {kwargs or ''}", TrotConfig(duration_s=duration_s, controller=c), **kwargs
        )  # fmt: skip
        for c in (CONTROLLER_RIC, CONTROLLER_NO_RIC)
    )


def run_ablations(duration_s: float) -> dict[str, TrotResult]:
    """The first version's touch-down aim (both controllers) and the pure-x RIC force."""
    first_ric, first_noric = run_pair(
        duration_s, controller_options={"touchdown_aim_m": FIRST_VERSION_AIM_M}
    )
    pure_x = _run("pure-x RIC force", TrotConfig(duration_s=duration_s,
                                                 controller=CONTROLLER_NO_RIC),
                  run_class=PureXRicRun)  # fmt: skip
    return {"first_ric": first_ric, "first_noric": first_noric, "pure_x": pure_x}


#: Smaller impulses [N s] with RIC, to bracket where the trot stops surviving.
SCAN_IMPULSES_N_S = (3.0, 6.0, 10.0)
#: When the disturbances come [s] (into a 15 s trot).
DISTURBANCE_ONSET_S = 10.0
#: The document's disturbances (its table's names) in the scenario's vocabulary: a push
#: pushes away from its azimuth (lateral: from -y, toward +y; frontal: from +x, toward
#: -x); a ball comes from its azimuth (lateral: from +y; frontal: from +x).
KINDS: dict[str, dict] = {
    "lateral": {"disturbance": "push", "azimuth_deg": -90.0},
    "frontal": {"disturbance": "push", "azimuth_deg": 0.0},
    "ball_lateral": {"disturbance": "ball", "azimuth_deg": 90.0},
    "ball_frontal": {"disturbance": "ball", "azimuth_deg": 0.0},
}


def disturbance_label(config: TrotConfig) -> str:
    """The document's name of a disturbed run's disturbance: kind and size (N s or m)."""
    where = {"disturbance": config.disturbance, "azimuth_deg": config.azimuth_deg}
    kind = next(k for k, v in KINDS.items() if v == where)
    size = config.push_impulse_n_s if config.disturbance == "push" else config.drop_height_m
    return f"{kind} {size:g}"


def run_disturbances(duration_s: float) -> list[TrotResult]:
    common = {"duration_s": duration_s, "onset_s": DISTURBANCE_ONSET_S}
    configs = [
        TrotConfig(**common, controller=controller, **KINDS[kind])
        for kind in KINDS
        for controller in (CONTROLLER_RIC, CONTROLLER_NO_RIC)
    ]
    configs += [
        TrotConfig(**common, **KINDS[kind], push_impulse_n_s=j)
        for kind in ("lateral", "frontal")
        for j in SCAN_IMPULSES_N_S
    ]
    out = []
    for config in configs:
        r = run_trot(config)
        _progress(f"{disturbance_label(config)} {config.controller}: {r.outcome} ({r.reason})")
        out.append(r)
    return out


def _verdict_rows(ric: TrotResult, noric: TrotResult) -> list[str]:
    lines = [
        "| quantity | paper, RIC | ours, RIC | reproduced | paper, no RIC | ours, no RIC |"
        " reproduced |",
        "|---|---|---|---|---|---|---|",
    ]
    for key, label in LABELS.items():
        p_ric, p_no = PAPER[key]
        o_ric = ric.metrics.get(key, float("nan"))
        o_no = noric.metrics.get(key, float("nan"))
        yes = {True: "yes", False: "**no**"}
        lines.append(
            f"| {label} | {_fmt(p_ric)} | {_fmt(o_ric)} | {yes[reproduced(key, o_ric, p_ric)]} |"
            f" {_fmt(p_no)} | {_fmt(o_no)} | {yes[reproduced(key, o_no, p_no)]} |"
        )
    return lines


def _ablation_rows(runs: dict[str, TrotResult]) -> list[str]:
    names = list(runs)
    lines = ["| quantity | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    lines.append("| outcome | " + " | ".join(
        f"{r.outcome} at {r.outcome_time_s:.1f} s" for r in runs.values()) + " |")  # fmt: skip
    for key, label in ABLATION_LABELS.items():
        lines.append(f"| {label} | " + " | ".join(_fmt(r.metrics.get(key)) for r in runs.values())
                     + " |")  # fmt: skip
    return lines


def differences(ric: TrotResult, noric: TrotResult, ab: dict[str, TrotResult]) -> list[str]:
    """The "Differences and why" paragraphs: every number from the runs of this script."""
    m, n = ric.metrics, noric.metrics
    v_cmd, gains = TrotConfig.speed_m_s, VmcGains()
    fr, fn, px = ab["first_ric"].metrics, ab["first_noric"].metrics, ab["pure_x"].metrics
    q_t = 0.94 * 0.5  # Table III Q x T_fly
    paper_v_ric, paper_v_no = PAPER["average_speed_m_s"]
    slower = "slower" if n["average_speed_m_s"] < paper_v_ric else "faster"
    px_ok = reproduced("average_speed_m_s", px["average_speed_m_s"], paper_v_ric)
    out = [
        "**Why the first version overshot the command.** Aimed at FIRST_VERSION_AIM_M (6 mm"
        f" into the ground), the swing foot touches down {fn['touchdown_phase_s']:.3f} s into"
        f" the half period instead of Q T_fly = {q_t:.2f} s, and its eq. 28 spring drags it"
        " over the ground until the switch: without RIC that trot averages"
        f" {fn['average_speed_m_s']:.3f} m/s for the {TrotConfig.speed_m_s:g} m/s command."
        f" Aimed at the surface (the default now) the foot is down at"
        f" {n['touchdown_phase_s']:.3f} s and the trot without RIC averages"
        f" {n['average_speed_m_s']:.3f} m/s, {slower} than commanded, as the paper's"
        f" {paper_v_no:g} m/s: the S schedule of eq. 24 switches on the present speed and so"
        " regulates the speed at the end of the stance, where the inverted pendulum is"
        f" fastest ({n['switch_speed_m_s']:.3f} m/s at the switches), and the average stays"
        " below it.",
        "",
        "**What RIC did to the first version.** RIC's x force B_px (V_d - V) acts while the"
        " CMPG crosses the support line, at mid-stance, where the pendulum is slowest: it"
        " regulates that speed, not the average. In the first version's trot the mean speed"
        f" while RIC acted was {fr['ric_speed_m_s']:.3f} m/s against the {v_cmd:g} m/s"
        f" command, so its force averaged {gains.b_px * (v_cmd - fr['ric_speed_m_s']):+.1f} N:"
        " the excess speed was at the end of the stance, where RIC has no say, and the"
        f" average went from {fn['average_speed_m_s']:.3f} to {fr['average_speed_m_s']:.3f}"
        " m/s. In the default trot the mean speed while RIC acts is"
        f" {m['ric_speed_m_s']:.3f} m/s and its force averages"
        f" {gains.b_px * (v_cmd - m['ric_speed_m_s']):+.1f} N"
        f"{', a push forward as in the paper' if m['ric_speed_m_s'] < v_cmd else ', a brake'}.",
        "",
        f"**RIC on the default trot: {ric.outcome}** ({ric.reason}, at {ric.outcome_time_s:.1f} s;"
        f" average {m['average_speed_m_s']:.3f} m/s). Under eq. 31 the y force is passive: on"
        " a diagonal stance a horizontal ground force with no moment about the CoM lies along"
        f" the support line (slope {DIAGONAL_SLOPE:.2f}), so every forward push comes with a"
        f" lateral one (realised sum |F_y| / sum |F_x| while RIC acts:"
        f" {m['ric_lateral_ratio']:.2f}). It is a lateral velocity at the next switch (mean"
        f" {m['switch_lateral_speed_m_s']:.3f} m/s, against {n['switch_lateral_speed_m_s']:.4f}"
        " m/s without RIC) that, across the other diagonal, tips the body over its support"
        " line early; eq. 24 places the feet from the x speed alone, and the step-to-step speed"
        f" oscillates (x speed at the switches: std {m['switch_speed_spread_m_s']:.3f} m/s,"
        f" against {n['switch_speed_spread_m_s']:.3f} without RIC).",
        "",
        "**The same x force without its lateral part** (ablation `pure-x`: eq. 3's RIC force"
        " applied to the trunk as an external force while the CMPG is in N; no foot force can"
        f" do this): {ab['pure_x'].outcome}, average {px['average_speed_m_s']:.3f} m/s"
        f" ({'within' if px_ok else 'outside'} {SPEED_TOLERANCE:.0%} of the command), switch"
        f" speed std {px['switch_speed_spread_m_s']:.3f} m/s, E {px['evaluation_index']:.4f}."
        " The region intervention's speed regulation works; what our robot does not survive is"
        " the lateral push that eq. 31 makes part of it.",
        "",
        f"**Pitch.** Range {n['pitch_range_rad'] * 1e3:.1f} mrad without RIC"
        f" ({n['pitch_range_rad'] / PAPER['pitch_range_rad'][1]:.1f} x the paper's"
        f" {PAPER['pitch_range_rad'][1] * 1e3:.1f} mrad; the first version's"
        f" {fn['pitch_range_rad'] * 1e3:.1f} mrad), with RIC"
        f" {m['pitch_range_rad'] * 1e3:.1f} mrad.",
    ]
    return out


def write_doc(ric: TrotResult, noric: TrotResult, ablations: dict[str, TrotResult],
              disturbed: list[TrotResult]) -> str:  # fmt: skip
    start, end = steady_window(ric.config.duration_s)
    lines = [
        "# Paper 000 reproduced: decoupling trot with and without region intervention",
        "",
        "Generated by `scripts/reproduce_paper000.py` (do not edit by hand). Robot:",
        "`scenes/quadruped_decoupling/` (Table I); controller:",
        "`optobal/controllers/quadruped_decoupling/` (readings of the garbled equations:",
        "`docs/controllers/quadruped_decoupling.md`). Commanded speed 0.5 m/s, trot period",
        f"1 s, CMPG 0.03 m ahead of MP at the start, seed 0. Steady window {start:g}-{end:g} s"
        " (the paper's window is not stated). MuJoCo "
        f"{__import__('mujoco').__version__}, Python {platform.python_version()}.",
        "",
        f"Outcome: with RIC **{ric.outcome}** ({ric.reason}, at {ric.outcome_time_s:.1f} s);"
        f" without RIC **{noric.outcome}** ({noric.reason}).",
        "",
        "## Side by side with the paper",
        "",
        "Ranges are max - min over the window (of a run that fell: up to the fall)."
        " Reproduced: the average speed within"
        f" {SPEED_TOLERANCE:.0%} of the paper's, E within"
        f" {VALUE_TOLERANCE['evaluation_index'][1]:.4f} (the E of a {SPEED_TOLERANCE:.0%}",
        "speed error); every other row is a bound the paper states, reproduced when ours is",
        "at most the paper's.",
        "",
        *_verdict_rows(ric, noric),
        "",
        "Figures (like the paper's Fig. 12-13 / 15-16 and 14 / 17 with Fig. 11):",
        "",
        "![states with RIC](figures/paper000/states_ric.png)",
        "![forces with RIC](figures/paper000/forces_ric.png)",
        "![states without RIC](figures/paper000/states_noric.png)",
        "![forces without RIC](figures/paper000/forces_noric.png)",
        "",
        "## Ablations",
        "",
        "Same scenario and window. `ric` / `noric`: the defaults above; `first_ric` /",
        "`first_noric`: the swing foot aimed 6 mm into the ground (`FIRST_VERSION_AIM_M`);",
        "`pure_x`: no RIC, plus RIC's eq. 3 x force on the trunk while the CMPG is in N.",
        "",
        *_ablation_rows({"ric": ric, "noric": noric, **ablations}),
        "",
    ]
    if disturbed:
        lines += _disturbance_section(disturbed)
    lines += ["## Differences and why", "", *differences(ric, noric, ablations), ""]
    return "\n".join(lines)


def _disturbance_section(disturbed: list[TrotResult]) -> list[str]:
    lines = [
        "## Disturbances mid-trot (cross-robot comparison)",
        "",
        f"Applied at t = {DISTURBANCE_ONSET_S:g} s of a 15 s trot. Impulses: a constant force"
        " on the trunk CoM for",
        "0.1 s, 15 N s by default (lateral: toward +y; frontal: toward -x), then smaller",
        "ones with RIC to bracket the limit. Ball: the humanoid",
        f"scene's pendulum (1 m rod, 0.1 m ball) with the mass scaled to body mass,"
        f" {BALL_MASS_KG:.2f} kg, from the 'moderate' drop of 0.13 m (1.6 m/s), put at the",
        "bottom of its swing beside (lateral) or ahead of (frontal) the trunk.",
        "",
        "| disturbance | RIC | outcome | reason | peak tilt after [rad] |"
        " peak lateral deviation [m] | peak height drop [m] |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in disturbed:
        m = r.metrics
        lines.append(
            f"| {disturbance_label(r.config)} | "
            f"{'on' if r.config.controller == CONTROLLER_RIC else 'off'} | {r.outcome} | "
            f"{r.reason} | "
            f"{_fmt(m.get('peak_tilt_after_disturbance_rad'))} | "
            f"{_fmt(m.get('peak_lateral_deviation_m'))} | "
            f"{_fmt(m.get('peak_height_drop_m'))} |"
        )
    return [*lines, ""]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="trot length [s]")
    parser.add_argument("--quick", action="store_true", help="5 s trots, no disturbances")
    parser.add_argument("--out", type=Path, default=DOC, help="markdown file to write")
    parser.add_argument("--figures", type=Path, default=FIG_DIR, help="folder of the figures")
    args = parser.parse_args(argv)
    duration = 5.0 if args.quick else args.duration
    ric, noric = run_pair(duration)
    ablations = run_ablations(duration)
    disturbed = [] if args.quick else run_disturbances(15.0)
    args.figures.mkdir(parents=True, exist_ok=True)
    plot_states(ric, args.figures / "states_ric.png")
    plot_forces(ric, args.figures / "forces_ric.png")
    plot_states(noric, args.figures / "states_noric.png")
    plot_forces(noric, args.figures / "forces_noric.png")
    args.out.write_text(write_doc(ric, noric, ablations, disturbed))
    _progress(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
