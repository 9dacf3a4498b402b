"""Measure (not tune) the E-FSM biped's part of the cross-robot protocol (issue 20): at
paper 003's five levels, one seed, blind / vision / baseline (`JOB.cross_robot`), the
outcome, the first contact, the trigger and its lead, and what the lean did before the
impact. Prints a Markdown table; the numbers are for a report, not a results document.

    python scripts/measure_biped_efsm_vision.py [--seed 0] [--levels low,high]
"""

from __future__ import annotations

import argparse
import math
import time

from optobal.controllers.biped_efsm.job import JOB
from optobal.experiments.cross_robot.protocol import ball_for, level_severities
from optobal.sim.robot_size import measure_size

#: What only the vision variant reports (NaN for the others).
VISION_METRICS = ("lean_planned_m", "com_advance_at_impact_m", "chest_advance_at_impact_m")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--levels", default=",".join(level_severities()))
    args = ap.parse_args()
    cross = JOB.cross_robot
    size = measure_size(cross.robot_xml, cross.standing_key)
    print(
        "| level | s | controller | outcome | first contact [s] | trigger [s] | lead [s] "
        "| lean planned [m] | CoM advance at contact [m] | chest advance [m] "
        "| ball force max [N] | wall [s] |"
    )
    print("|" + "---|" * 12)
    for level in args.levels.split(","):
        s = level_severities()[level]
        ball = ball_for(size, s)
        for role, controller in cross.controllers().items():
            scenario = JOB.scenario({**cross.scenario, **ball.fields(), "seed": args.seed,
                                     "controller": controller})  # fmt: skip
            t0 = time.perf_counter()
            summary = JOB.run(scenario)
            wall = time.perf_counter() - t0
            m = summary["metrics"]
            lead = m["impact_time_s"] - m["trigger_time_s"]
            lean = [m.get(k, math.nan) for k in VISION_METRICS]
            print(f"| {level} | {s:.3f} | {role}: {controller} | {summary['outcome']} "
                  f"({summary.get('reason', '')}) | {m['impact_time_s']:.3f} "
                  f"| {m['trigger_time_s']:.3f} | {lead:.3f} | {lean[0]:.3f} "
                  f"| {lean[1]:.3f} "
                  f"| {lean[2]:.3f} | {m['ball_force_max_n']:.0f} "
                  f"| {wall:.0f} |", flush=True)  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
