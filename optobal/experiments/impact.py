"""The `impact` job: run one scenario, write result.json and cop.png, return a summary line."""

from __future__ import annotations

import sys
from pathlib import Path

from optobal.experiments.output import prepare_out_dir, write_json_atomic
from optobal.experiments.runner import RunResult, run_impact
from optobal.experiments.scenario import Scenario
from optobal.sim.scene import build_pendulum_model


def summary_line(result: RunResult) -> str:
    s = result.scenario
    m = result.metrics
    name = s.level or "custom"
    return (
        f"{s.controller} {name} (drop {s.drop_height_m:.3f} m, ball {s.ball_mass_kg:g} kg, "
        f"azimuth {s.azimuth_deg:g} deg, seed {s.seed}): {result.verdict.outcome.value} "
        f"[{result.verdict.reason}] | impact speed {m.impact_speed_mps:.2f} m/s, "
        f"peak CoP excursion {m.peak_cop_excursion:.2f} of the polygon half-length, "
        f"peak CoM displacement {m.peak_com_displacement_m:.3f} m | "
        f"wall {result.wall_time_s:.1f} s for {result.trace.time_s[-1]:.1f} s simulated"
    )


def _progress(fraction: float) -> None:
    if sys.stderr.isatty():
        print(f"\r  simulating {100 * fraction:5.1f} %", end="", file=sys.stderr, flush=True)


def run_and_write(scenario: Scenario, out: Path, force: bool = False) -> str:
    from optobal.viz.figures import plot_cop

    build_pendulum_model(scenario.pendulum, scenario.scene_path)  # a bad scene fails here
    out = prepare_out_dir(out, force)
    result = run_impact(scenario, progress=_progress)
    if sys.stderr.isatty():
        print("\r" + " " * 30 + "\r", end="", file=sys.stderr)
    plot_cop(result, out / "cop.png")
    summary = result.summary()
    summary["files"] = {"figure": "cop.png"}
    write_json_atomic(out / "result.json", summary)
    return summary_line(result) + f" -> {out}"
