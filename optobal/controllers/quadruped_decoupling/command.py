"""``run_experiment trot --robot quadruped_decoupling`` (the default robot of ``trot``).

The ``trot`` command is shared with the other quadruped (`optobal.runs.commands.
shared_command`): this package adds only its own option group and its handler, which
reads the shared options (`add_run_args`) and its own, never the other robot's. Writes
``result.json`` (the summary) and two figures (``states.png``, ``forces.png``, like the
paper's Fig. 11-17) into ``--out``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from optobal.runs.commands import (
    add_robot_handler,
    common_fields,
    shared_command,
    summary_block,
    write_run,
)
from optobal.runs.output import json_text

from .figures import plot_forces, plot_states
from .scenario import HEADLINE_METRIC, ROBOT, TrotConfig
from .trot import TrotResult, run_trot

COMMAND = "trot"
#: This robot's own options -> scenario field (defaults None: the dataclass's).
OWN_OPTIONS = {"speed": "speed_m_s", "joint_noise": "joint_noise_rad"}
FIGURES = {"states": "states.png", "forces": "forces.png"}


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Serve ``trot --robot quadruped_decoupling`` (also ``trot`` without ``--robot``)."""
    p = shared_command(sub, COMMAND, "a quadruped trot (run_experiment robots lists them)")
    g = p.add_argument_group(f"--robot {ROBOT} (paper 000)")
    g.add_argument("--speed", type=float, default=None, metavar="M_S",
                   help="commanded average speed [m/s] "
                        f"(default {TrotConfig.speed_m_s:g})")  # fmt: skip
    g.add_argument("--joint-noise", type=float, default=None, metavar="RAD",
                   help="standard deviation of the seeded start-posture joint error [rad] "
                        f"(default {TrotConfig.joint_noise_rad:g})")  # fmt: skip
    add_robot_handler(p, ROBOT, cmd_trot, default=True)


def config_from_args(args: argparse.Namespace) -> TrotConfig:
    """The scenario of the options given (the others take the dataclass's defaults)."""
    given = common_fields(args)
    for dest, name in OWN_OPTIONS.items():
        value = getattr(args, dest)
        if value is not None:
            given[name] = value
    return TrotConfig.from_dict(given)


def _summary(result: TrotResult) -> dict:
    return {**result.summary(), "files": dict(FIGURES)}


def _figures(result: TrotResult, out: Path) -> None:
    plot_states(result, out / FIGURES["states"])
    plot_forces(result, out / FIGURES["forces"])


def cmd_trot(args: argparse.Namespace) -> int:
    config = config_from_args(args)
    out = args.out or Path("runs") / f"{COMMAND}-{ROBOT}-{config.controller}-seed{config.seed}"
    summary = write_run(out, args.force, lambda: run_trot(config), _summary, _figures)
    print(json_text(summary) if args.json else summary_block(summary, HEADLINE_METRIC, out))
    return 0
