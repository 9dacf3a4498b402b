"""The `impact` job: run one scenario, write result.json and cop.png, return a summary line."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from optobal.balance.supervisor import Mode
from optobal.errors import ConfigError
from optobal.experiments.output import prepare_out_dir, write_json_atomic
from optobal.experiments.runner import RunResult, run_impact
from optobal.experiments.scenario import Scenario
from optobal.sim.scene import build_pendulum_model


def scheme_summary(result: RunResult) -> dict | None:
    """Trigger, lean and gain schedule of a paper-003 scheme run (None for fixed gains)."""
    from optobal.balance.scheme import OpticalImpedanceController

    ctl = result.controller
    if not isinstance(ctl, OpticalImpedanceController):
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


def summary_line(result: RunResult) -> str:
    s = result.scenario
    m = result.metrics
    name = s.level or "custom"
    scheme = scheme_summary(result)
    extra = ""
    if scheme is not None:
        if np.isfinite(scheme["trigger_time_s"]):
            extra += (
                f" | trigger {scheme['lead_before_impact_s']:.2f} s before impact, lean "
                f"{scheme['lean_target_offset_m'] * 100:.1f} cm"
            )
            if scheme["lean_error_at_impact_m"] is not None:
                extra += f" (CoM {scheme['lean_error_at_impact_m'] * 100:.1f} cm from it at impact)"
        elif result.controller.vision:
            extra += " | no trigger"
        modes = " > ".join(
            f"{g['mode']} {g['k_p_sagittal_mean']:.0f}" for g in scheme["gain_schedule"]
        )
        extra += f" | K_P (N m/rad): {modes}"
    return (
        f"{s.controller} {name} (drop {s.drop_height_m:.3f} m, ball {s.ball_mass_kg:g} kg, "
        f"rod {s.rod_length_m:g} m from {result.pivot_height_m:.2f} m, stance "
        f"{s.robot_stance}, azimuth {s.azimuth_deg:g} deg, seed {s.seed}): "
        f"{result.verdict.outcome.value} "
        f"[{result.verdict.reason}] | impact speed {m.impact_speed_mps:.2f} m/s, "
        f"peak CoP excursion {m.peak_cop_excursion:.2f} of the polygon half-length, "
        f"peak CoM displacement {m.peak_com_displacement_m:.3f} m | "
        f"wall {result.wall_time_s:.1f} s for {result.trace.time_s[-1]:.1f} s simulated" + extra
    )


def _progress(fraction: float) -> None:
    if sys.stderr.isatty():
        print(f"\r  simulating {100 * fraction:5.1f} %", end="", file=sys.stderr, flush=True)


def run_and_write(
    scenario: Scenario, out: Path, force: bool = False, rerun: Path | None = None
) -> str:
    from optobal.viz.figures import plot_cop

    build_pendulum_model(scenario.pendulum, scenario.scene_path)  # a bad scene fails here
    if rerun is not None and Path(rerun).exists() and not force:
        raise ConfigError(f"--rerun {rerun}: exists; pass --force to overwrite it")
    out = prepare_out_dir(out, force)
    recorder = None
    if rerun is not None:
        from optobal.viz.rerun_run import RunRecorder

        recorder = RunRecorder(Path(rerun))
    result = run_impact(scenario, progress=_progress, recorder=recorder)
    if sys.stderr.isatty():
        print("\r" + " " * 30 + "\r", end="", file=sys.stderr)
    plot_cop(result, out / "cop.png")
    summary = result.summary()
    summary["files"] = {"figure": "cop.png"}
    scheme = scheme_summary(result)
    if scheme is not None:
        summary["scheme"] = scheme
    if rerun is not None:
        summary["files"]["rerun"] = str(rerun)
    write_json_atomic(out / "result.json", summary)
    return summary_line(result) + f" -> {out}"
