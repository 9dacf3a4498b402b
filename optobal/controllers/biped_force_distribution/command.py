"""The ``run_experiment stand`` command: one standing run of paper 004's biped.

Writes ``result.json`` (the run's summary) and ``stand.png`` (Fig. 5-7 layout) into
``--out`` (default ``runs/stand-<controller>-seed<seed>``) and prints the summary block
(or the JSON with ``--json``). The shared options (`optobal.runs.commands.add_run_args`)
default to the scenario's defaults (`StandConfig`); so do this robot's own.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from optobal.runs.commands import (
    add_options,
    add_run_args,
    common_fields,
    given_fields,
    summary_block,
    write_run,
)
from optobal.runs.output import json_text

from .figures import FIGURE_FILE, plot_stand
from .scenario import StandConfig
from .stand import StandResult, run_stand

COMMAND = "stand"
HEADLINE_METRIC = "com_error_max_m"
#: This robot's own options (each defaulting to the scenario's default).
OWN_OPTIONS = {
    "--joint-noise": (
        "joint_noise_rad", float, "start error of each leg joint, std [rad] (default "
        f"{StandConfig.joint_noise_rad:g})",
    ),
}  # fmt: skip


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``stand`` on the run_experiment subparsers."""
    p = sub.add_parser(COMMAND, help="a biped standing under a disturbance (paper 004)")
    add_run_args(p, f"runs/{COMMAND}-<controller>-seed<seed>")
    add_options(p, OWN_OPTIONS)
    p.set_defaults(func=cmd_stand)


def scenario_of(args: argparse.Namespace) -> StandConfig:
    """The scenario the command line asks for (ConfigError naming a bad field)."""
    given = {**common_fields(args), **given_fields(args, OWN_OPTIONS)}
    return StandConfig.from_dict(given, coerce=True)


def _summary(result: StandResult) -> dict:
    summary = result.summary()
    summary["files"] = {"figure": FIGURE_FILE}
    return summary


def cmd_stand(args: argparse.Namespace) -> int:
    """Run one `StandConfig` from the command line; 0 once it has run (fell included)."""
    config = scenario_of(args)
    out = args.out or Path("runs") / f"{COMMAND}-{config.controller}-seed{config.seed}"
    summary = write_run(
        out,
        args.force,
        lambda: run_stand(config),
        _summary,
        lambda result, folder: plot_stand(result, folder / FIGURE_FILE),
    )
    print(json_text(summary) if args.json else summary_block(summary, HEADLINE_METRIC, out))
    return 0
