"""``run_experiment walk``: one paper 001 run of the E-FSM biped.

The shared options (`optobal.runs.commands.add_run_args`) and the robot's own (task,
steps, r, initial perturbation) default to None, i.e. to
`WalkScenario`'s defaults. Writes ``result.json`` into ``--out`` (default
``runs/walk-<controller>-seed<seed>``) and prints the summary block (or ``--json``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from optobal.controllers.biped_efsm.metrics import HEADLINE_METRIC
from optobal.controllers.biped_efsm.scenario import TASKS, WalkScenario
from optobal.controllers.biped_efsm.walk import WalkResult, run_walk
from optobal.runs.commands import (
    add_options,
    add_run_args,
    common_fields,
    given_fields,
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
}  # fmt: skip


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``walk``."""
    p = sub.add_parser("walk", help="paper 001 walking (E-FSM + OS-WBC biped, biped_efsm)")
    add_run_args(p, "runs/walk-<controller>-seed<seed>")
    p.add_argument(
        "--task", choices=TASKS, default=None,
        help=f"walking task (default {WalkScenario.task}): forward (Experiment #1), obstacle "
        "(#2), push (#3, the push by default), in_place, stand",
    )  # fmt: skip
    add_options(p, ROBOT_OPTIONS)
    p.set_defaults(func=cmd_walk)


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
    print(json_text(summary) if args.json else summary_block(summary, HEADLINE_METRIC, out))
    return 0
