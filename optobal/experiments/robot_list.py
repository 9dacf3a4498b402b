"""``run_experiment robots``: every registered robot, its controllers, disturbances and
scenario parameters with their defaults."""

from __future__ import annotations

import argparse

from optobal.experiments.jobs import jobs
from optobal.runs.output import json_text


def describe_robots() -> list[dict]:
    """`Job.describe` of every registered robot."""
    return [job.describe() for job in jobs().values()]


def format_robots(robots: list[dict]) -> str:
    """The plain-text listing: one block per robot."""
    lines: list[str] = []
    for r in robots:
        lines.append(f"{r['robot']}: {r['about']}")
        for name, about in r["controllers"].items():
            lines.append(f"  controller {name}: {about}")
        lines.append(f"  disturbances: {', '.join(r['disturbances'])}")
        lines.append(f"  headline metric: {r['headline_metric']}")
        lines.append("  parameters: " + ", ".join(f"{k}={v!r}" for k, v in r["parameters"].items()))
    return "\n".join(lines)


def cmd_robots(args: argparse.Namespace) -> int:
    robots = describe_robots()
    print(json_text({"robots": robots}) if args.json else format_robots(robots))
    return 0


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the `robots` subcommand."""
    p = sub.add_parser("robots", help="list the robots, their controllers and parameters")
    p.add_argument("--json", action="store_true", help="print the listing as JSON")
    p.set_defaults(func=cmd_robots)
    return p
