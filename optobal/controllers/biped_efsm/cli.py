"""``run_experiment walk [--robot biped_efsm]``: one paper 001 run of the E-FSM biped.

``walk`` is a shared command (`optobal.runs.commands.shared_command`) whose default robot
is this one. The shared options (`optobal.runs.commands.add_run_args`) and the robot's
own (task, also spelled ``--scenario``; steps, r, initial perturbation, the torque loop)
default to None, i.e. to `WalkScenario`'s defaults. Writes ``result.json`` into ``--out``
(default ``runs/walk-<controller>-seed<seed>``) and prints the summary block (or
``--json``); a ``block`` run's block leads with the measured blocking force.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from optobal.controllers.biped_efsm.metrics import HEADLINE_METRIC
from optobal.controllers.biped_efsm.scenario import TASKS, WalkScenario
from optobal.controllers.biped_efsm.walk import WalkResult, run_walk
from optobal.robots.biped_efsm import ROBOT
from optobal.runs.commands import (
    add_options,
    add_robot_handler,
    common_fields,
    given_fields,
    shared_command,
    summary_block,
    write_run,
)
from optobal.runs.output import json_text

#: The robot's own options: flag -> (scenario field, type, help).
ROBOT_OPTIONS: dict[str, tuple[str, type, str]] = {
    "--steps": ("steps", int, "footsteps (default: per task)"),
    "--r": ("r_m", float, f"Table I's margin r [m] (default {WalkScenario.r_m:g})"),
    "--initial-perturbation": (
        "initial_perturbation_rad", float,
        "std of the seeded joint offsets at the start [rad] "
        f"(default {WalkScenario.initial_perturbation_rad:g})",
    ),
    "--torque-bandwidth": (
        "torque_bandwidth_hz", float,
        "natural frequency of the joint torque loop [Hz] (default: ideal torques)",
    ),
    "--torque-damping": (
        "torque_damping_ratio", float,
        f"damping ratio of the torque loop (default {WalkScenario.torque_damping_ratio:g})",
    ),
    "--torque-delay": (
        "torque_delay_s", float,
        f"delay before the torque loop [s] (default {WalkScenario.torque_delay_s:g})",
    ),
}  # fmt: skip
#: The metric a block run's summary shows first (the paper's measured quantity).
BLOCK_METRIC = "block_force_median_n"


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Serve ``walk --robot biped_efsm`` (also ``walk`` without ``--robot``)."""
    p = shared_command(sub, "walk", "a biped walk (paper 001: E-FSM + OS-WBC, biped_efsm)")
    g = p.add_argument_group(f"--robot {ROBOT} (paper 001)")
    g.add_argument(
        "--task", "--scenario", dest="task", choices=TASKS, default=None,
        help=f"walking task (default {WalkScenario.task}): forward (Experiment #1), obstacle "
        "(#2), block (#3: a human blocks the upper body, its force measured), push (#3 read "
        "as an open-loop 75 N), in_place, stand",
    )  # fmt: skip
    add_options(g, ROBOT_OPTIONS)
    add_robot_handler(p, ROBOT, cmd_walk, default=True)


def scenario_from_args(args: argparse.Namespace) -> WalkScenario:
    """The scenario of the options given (the others: `WalkScenario`'s defaults)."""
    given = {**common_fields(args), **given_fields(args, ROBOT_OPTIONS)}
    if args.task is not None:
        given["task"] = args.task
    return WalkScenario.from_dict(given)


def cmd_walk(args: argparse.Namespace) -> int:
    scenario = scenario_from_args(args)
    out = args.out or Path("runs") / f"walk-{scenario.controller}-seed{scenario.seed}"
    summary = write_run(out, args.force, lambda: run_walk(scenario), WalkResult.summary)
    first = BLOCK_METRIC if scenario.disturbance == "block" else HEADLINE_METRIC
    print(json_text(summary) if args.json else summary_block(summary, first, out))
    return 0
