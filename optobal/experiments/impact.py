"""The `impact` job: run one scenario, write result.json and cop.png, return the summary.

`run_and_write` checks every output path before any work, announces a t_res calibration
when one is needed, draws a progress line on a terminal (`run_progress`), and returns the
summary dict that it also writes to result.json. `summary_rows` turns that dict into the
rows of the block printed for a reader (`format_summary`); a new row is one more entry.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from optobal.balance.supervisor import Mode
from optobal.control.base import BallAwareController
from optobal.experiments.calibration import TresTable
from optobal.experiments.controllers import NEEDS_CAMERA, NEEDS_ESTIMATES
from optobal.experiments.metrics import COP_EDGE_FRACTION
from optobal.experiments.preflight import check_scenario_scene
from optobal.experiments.run_progress import RunProgress
from optobal.experiments.runner import RunResult, run_impact
from optobal.experiments.scenario import Scenario
from optobal.runs.output import (
    check_out_dir,
    check_output_file,
    created_folders,
    write_json_atomic,
)
from optobal.viz.figures import plot_cop

#: What the CoP reaching the polygon's edge means, by side (frontal or rear approach).
EDGE_WORDS = {"away": "the heel", "toward": "the toes"}


def scheme_summary(result: RunResult) -> dict | None:
    """Trigger, lean and gain schedule of a paper-003 scheme run (None for fixed gains)."""
    ctl = result.controller
    if not isinstance(ctl, BallAwareController):
        return None
    sup = ctl.supervisor
    impact = result.metrics.impact_time_s
    lean_error = None
    if ctl.lean_target_xy is not None and np.isfinite(impact):
        i = int(np.searchsorted(result.trace.time_s, impact))
        i = min(i, len(result.trace.time_s) - 1)
        lean_error = float(np.linalg.norm(result.trace.com[i, :2] - ctl.lean_target_xy))
    home = ctl.ds.home.com[:2]
    braced = [t.time_s for t in sup.transitions if t.target is Mode.BRACED]
    return {
        "trigger_time_s": sup.trigger_time_s,
        "lead_before_impact_s": impact - sup.trigger_time_s,
        # the lean reached (LEANING -> BRACED, within lean_reached_m) before the contact
        "lean_reached_before_impact": bool(braced and braced[0] < impact),
        # k_P,min (eq. 24-25) first reached, and how long before the impact (< 0: after)
        "k_p_min_time_s": ctl.k_min_reached_s,
        "k_p_min_before_impact_s": impact - ctl.k_min_reached_s,
        "lean_target_offset_m": (
            float(np.linalg.norm(ctl.lean_target_xy - home))
            if ctl.lean_target_xy is not None
            else 0.0
        ),
        "lean_error_at_impact_m": lean_error,
        "blind_fallback": sup.blind_fallback,
        "k_p_min_scalar": ctl.k_scalar_min,
        "k_p_nominal_scalar": ctl.k_scalar_nominal,
        "alpha_n_m_per_rad": ctl.alpha,
        "transitions": sup.log(),
        "gain_schedule": [
            {"time_s": t, "mode": m, "k_p_sagittal_mean": k} for t, m, k in ctl.gain_log
        ],
    }


def cop_edge_side(result: RunResult) -> str:
    """Which side of the support polygon the peak CoP excursion was on, relative to the
    ball: "away" (pushed back: the heel for a frontal ball) or "toward"."""
    tr = result.trace
    d = result.approach_direction[:2] / np.linalg.norm(result.approach_direction[:2])
    along = (tr.cop[:, :2] - result.polygon_center[:2]) @ d
    valid = (tr.time_s >= result.release_time_s) & np.isfinite(along)
    if not valid.any():
        return "away"
    peak = along[valid][np.argmax(np.abs(along[valid]))]
    return "toward" if peak > 0 else "away"


def _cop_reading(summary: dict[str, Any]) -> str:
    peak = summary["metrics"]["peak_cop_excursion"]
    text = f"{peak:.2f} of the support polygon's half-length"
    if not np.isfinite(summary["metrics"]["impact_speed_mps"]):
        return f"{text} (no impact)"
    if not peak >= COP_EDGE_FRACTION:
        return text
    azimuth = abs((summary["scenario"]["azimuth_deg"] + 180.0) % 360.0 - 180.0)
    side = summary.get("peak_cop_side", "away")
    where = EDGE_WORDS[side] if azimuth <= 45.0 else "the edge of the feet"
    return f"reached {where} (feet rotated): {text}"


def _scheme_rows(scheme: dict[str, Any], vision: bool) -> list[tuple[str, str]]:
    rows = []
    if np.isfinite(scheme["trigger_time_s"]):
        rows.append(("trigger lead", f"{scheme['lead_before_impact_s']:.2f} s before impact"))
        lean = f"{scheme['lean_target_offset_m'] * 100:.1f} cm toward the ball"
        if scheme["lean_error_at_impact_m"] is not None:
            lean += f" (CoM {scheme['lean_error_at_impact_m'] * 100:.1f} cm from it at impact)"
        rows.append(("lean", lean))
        reached = "reached" if scheme["lean_reached_before_impact"] else "not reached"
        rows.append(("before impact", f"lean target {reached}; " + _k_min_reading(scheme)))
    elif vision:
        rows.append(("trigger lead", "no trigger (the ball was not seen coming)"))
    modes = " > ".join(f"{g['mode']} {g['k_p_sagittal_mean']:.0f}" for g in scheme["gain_schedule"])
    rows.append(("gains K_P", f"{modes} N m/rad"))
    return rows


def _k_min_reading(scheme: dict[str, Any]) -> str:
    lead = scheme["k_p_min_before_impact_s"]
    if not np.isfinite(lead):
        return "k_P,min not reached"
    if abs(lead) < 0.005:  # within one supervisor tick
        return "k_P,min reached at the impact"
    when = "before" if lead > 0 else "after"
    return f"k_P,min reached {abs(lead):.2f} s {when} the impact"


def summary_title(summary: dict[str, Any]) -> str:
    s = summary["scenario"]
    return f"{s['controller']} {s['level'] or 'custom'}: {summary['outcome']} ({summary['reason']})"


def summary_rows(summary: dict[str, Any]) -> list[tuple[str, str]]:
    """(label, text) rows of the block printed after a run, from the summary dict of
    `run_and_write` (result.json's content)."""
    s, m = summary["scenario"], summary["metrics"]
    rows = [
        (
            "scenario",
            f"drop {s['drop_height_m']:.3f} m, ball {s['ball_mass_kg']:g} kg, "
            f"azimuth {s['azimuth_deg']:g} deg, seed {s['seed']}",
        ),
        (
            "pendulum",
            f"rod {s['rod_length_m']:g} m from a pivot {summary['pivot_height_m']:.2f} m "
            f"high{f' (preset {p})' if (p := summary.get('preset')) else ''}",
        ),
        ("stance", summary["stance"]),
        (
            "impact speed",
            f"{speed:.2f} m/s" if np.isfinite(speed := m["impact_speed_mps"]) else "no impact",
        ),
    ]
    scheme = summary.get("scheme")
    if scheme is not None:
        rows += _scheme_rows(scheme, s["controller"] in NEEDS_ESTIMATES)
    rows += [
        ("peak CoP", _cop_reading(summary)),
        ("peak CoM shift", f"{m['peak_com_displacement_m'] * 100:.1f} cm"),
        (
            "wall time",
            f"{summary['wall_time_s']:.1f} s for {summary['sim_time_s']:.1f} s simulated",
        ),
    ]
    files = summary["files"]
    folder = Path(files["folder"])
    written = [str(folder / files["result"]), str(folder / files["figure"])]
    if "rerun" in files:
        written.append(files["rerun"])
    rows.append(("files", ", ".join(written)))
    return rows


def format_summary(summary: dict[str, Any]) -> str:
    """The title line (the outcome at once), then the rows aligned on their labels."""
    rows = summary_rows(summary)
    width = max(len(label) for label, _ in rows)
    return "\n".join([summary_title(summary)] + [f"  {k:<{width}}  {v}" for k, v in rows])


def calibrate_if_needed(scenario: Scenario, say: Callable[[str], None]) -> None:
    """Measure t_res before the run when the cache lacks it, saying so first (the
    runner would otherwise calibrate silently in the middle of the run)."""
    if scenario.controller not in NEEDS_ESTIMATES:
        return
    table = TresTable(scenario.scene_path, stance=scenario.robot_stance)
    if table.has(scenario.azimuth_deg):
        return
    say(
        f"calibrating t_res for this robot, scene and stance ({scenario.robot_stance}), once: "
        f"a few seconds (cached in {table.path})"
    )
    table.entry(scenario.azimuth_deg)


def _say(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def run_and_write(
    scenario: Scenario,
    out: Path,
    force: bool = False,
    rerun: Path | None = None,
    say: Callable[[str], None] = _say,
    progress: bool | None = None,
) -> dict[str, Any]:
    """Run `scenario`, write result.json and cop.png into `out` (and `rerun`), return
    the summary written to result.json. Every path is checked before any work; a run
    that fails leaves no empty folder behind. progress: draw the progress line
    (default: when stderr is a terminal)."""
    check_scenario_scene(scenario)  # a bad scene (NaN, too large a time step) fails here
    out = check_out_dir(Path(out), force)
    folders = [out]
    if rerun is not None:
        rerun = check_output_file("--rerun", Path(rerun), force)
        folders.append(rerun.parent)
    with created_folders(*folders):
        calibrate_if_needed(scenario, say)
        recorder = None
        if rerun is not None:
            from optobal.viz.rerun_run import RunRecorder

            recorder = RunRecorder(rerun)
        watcher = RunProgress(
            scenario.duration_s,
            inner=recorder,
            enabled=progress,
            frames=scenario.controller in NEEDS_CAMERA,
        )
        result = run_impact(scenario, recorder=watcher)
        plot_cop(result, out / "cop.png")
        summary = result.summary()
        summary["peak_cop_side"] = cop_edge_side(result)
        summary["files"] = {"folder": str(out), "result": "result.json", "figure": "cop.png"}
        scheme = scheme_summary(result)
        if scheme is not None:
            summary["scheme"] = scheme
        if rerun is not None:
            summary["files"]["rerun"] = str(rerun)
        write_json_atomic(out / "result.json", summary)
    return summary
