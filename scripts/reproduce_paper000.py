#!/usr/bin/env python
"""Reproduce paper 000 (quadruped decoupling trot) and write docs/results_paper000.md.

Runs the 0.5 m/s trot with and without region intervention (RIC) and the cross-robot
disturbances (lateral and frontal impulses, the pendulum ball scaled to body mass), then
writes the comparison with the paper's numbers and small figures like its Fig. 11-17.

    python scripts/reproduce_paper000.py [--duration 20] [--quick] [--out MD] [--figures DIR]

``--quick`` bounds the run (5 s trots, no disturbances) for a smoke test; with ``--out``
and ``--figures`` elsewhere it leaves docs/ alone.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

from optobal.controllers.quadruped_decoupling.controller import CONTROLLER_NO_RIC, CONTROLLER_RIC
from optobal.controllers.quadruped_decoupling.figures import plot_forces, plot_states
from optobal.controllers.quadruped_decoupling.metrics import steady_window
from optobal.controllers.quadruped_decoupling.scenario import TrotConfig
from optobal.controllers.quadruped_decoupling.trot import TrotResult, run_trot
from optobal.robots.quadruped_decoupling import BALL_MASS_KG

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "results_paper000.md"
FIG_DIR = REPO / "docs" / "figures" / "paper000"

# Paper 000 sec. 4.2-4.4 (with RIC, without RIC); None where the paper gives no number.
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
    "intervention_fraction": "time with RIC acting",
    "peak_torque_n_m": "peak joint torque [N m]",
}


def _fmt(value: float | None) -> str:
    if value is None:
        return "-"
    if value != value:  # NaN
        return "n/a"
    return f"{value:.4g}"


def _progress(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def run_pair(duration_s: float) -> tuple[TrotResult, TrotResult]:
    runs = []
    for controller in (CONTROLLER_RIC, CONTROLLER_NO_RIC):
        t0 = time.perf_counter()
        r = run_trot(TrotConfig(duration_s=duration_s, controller=controller))
        _progress(f"trot {controller}: {r.outcome} in {time.perf_counter() - t0:.1f} s")
        runs.append(r)
    return runs[0], runs[1]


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


def write_doc(ric: TrotResult, noric: TrotResult, disturbed: list[TrotResult]) -> str:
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
        "Ranges are max - min over the window; the paper's figures are read from its text",
        '("less than ..." bounds are entered as the bound).',
        "",
        f"Outcome: with RIC **{ric.outcome}** ({ric.reason}); without RIC **{noric.outcome}**"
        f" ({noric.reason}).",
        "",
        "| quantity | ours, RIC | paper, RIC | ours, no RIC | paper, no RIC |",
        "|---|---|---|---|---|",
    ]
    for key, label in LABELS.items():
        p = PAPER.get(key, (None, None))
        lines.append(
            f"| {label} | {_fmt(ric.metrics.get(key))} | {_fmt(p[0])} | "
            f"{_fmt(noric.metrics.get(key))} | {_fmt(p[1])} |"
        )
    lines += [
        "",
        "Figures (like the paper's Fig. 12-13 / 15-16 and 14 / 17 with Fig. 11):",
        "",
        "![states with RIC](figures/paper000/states_ric.png)",
        "![forces with RIC](figures/paper000/forces_ric.png)",
        "![states without RIC](figures/paper000/states_noric.png)",
        "![forces without RIC](figures/paper000/forces_noric.png)",
        "",
    ]
    if disturbed:
        lines += [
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
        lines.append("")
    lines += [
        "## Differences and why",
        "",
        "Explained in `docs/controllers/quadruped_decoupling.md` (section Results, with the",
        "diagnosis): pitch and yaw are leg-mapping errors, not the decoupling. Eq. 12 now uses",
        "the contact point's Jacobian (the sphere centre's left F_x 10 % short and ~5 N m of",
        "pitch moment unrealised per stance: pitch 18 -> 12 mrad). The rest of the pitch is the",
        "switch: the swing foot lands 0.07 s early (6 mm into the ground), bounces and is",
        "dragged by its spring (~+20 N m for ~10 ms), and at the switch the soft contact",
        "carries almost nothing for ~3 ms, then ~650 N. Yaw is the stance legs' own weight",
        "through the hip roll (~1.4 N lateral foot force, opposite in the two diagonal feet);",
        "the leg-gravity option removes it (3.6 -> 0.2 mrad) but is off by default because",
        "with RIC the trot then falls. Also: the speed above the command, the in-step speed",
        "swing (0.6 m inverted pendulum), the RIC lateral pushes, and the falls under pushes",
        "(no lateral foot placement; a lateral CoM offset becomes a passive x force).",
        "",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="trot length [s]")
    parser.add_argument("--quick", action="store_true", help="5 s trots, no disturbances")
    parser.add_argument("--out", type=Path, default=DOC, help="markdown file to write")
    parser.add_argument("--figures", type=Path, default=FIG_DIR, help="folder of the figures")
    args = parser.parse_args(argv)
    duration = 5.0 if args.quick else args.duration
    ric, noric = run_pair(duration)
    disturbed = [] if args.quick else run_disturbances(15.0)
    args.figures.mkdir(parents=True, exist_ok=True)
    plot_states(ric, args.figures / "states_ric.png")
    plot_forces(ric, args.figures / "forces_ric.png")
    plot_states(noric, args.figures / "states_noric.png")
    plot_forces(noric, args.figures / "forces_noric.png")
    args.out.write_text(write_doc(ric, noric, disturbed))
    _progress(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
