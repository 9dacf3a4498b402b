"""The `run_experiment` command line: parses, validates, then calls optobal.experiments."""

from __future__ import annotations

import argparse
import logging
import sys

from optobal.errors import OptobalError
from optobal.experiments import compare, report, robot_list, sweep
from optobal.experiments.jobs import jobs
from optobal.experiments.recording import add_cli_commands as add_recording_commands
from optobal.experiments.replay_cli import add_cli_commands as add_replay_commands


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="run_experiment",
        description="Perception-triggered impedance balancing experiments (optobal).",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress details")
    sub = parser.add_subparsers(dest="command", required=True)
    for job in jobs().values():  # impact, calibrate, trot, walk, stand, ...
        if job.add_commands is not None:
            job.add_commands(sub)
    add_recording_commands(sub)  # record
    add_replay_commands(sub)  # replay, replay-template
    for module in (sweep, report, compare, robot_list):  # sweep, report, compare, robots
        module.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING,
        format="%(levelname)s %(name)s: %(message)s",
    )
    try:
        return args.func(args)
    except OptobalError as err:
        print(f"run_experiment {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"run_experiment {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
