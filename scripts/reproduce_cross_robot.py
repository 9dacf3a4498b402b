"""Vision against blind balancing on every robot: docs/results_cross_robot.md.

    python scripts/reproduce_cross_robot.py --seeds 5 --steps 4 --workers 2

runs paper 003's five levels, scaled to each robot by the cross-robot protocol
(`optobal.experiments.cross_robot.protocol`), for each robot's blind controller, its
vision-triggered variant and its paper's baseline, `--seeds` seeds each; then bisects the
largest survivable severity of each (majority of the seeds, `--steps` halvings from the
levels' bracket). Every run goes into the results store `--out` (resumable: rerun the
same command after an interruption; `run_experiment compare OUT --a vision --b blind`
pairs each robot's vision and blind runs). The document and its figure are written from
the store. Exit status 1 when a run ended as an error.
"""

from __future__ import annotations

import argparse
import datetime as dt
import os
import platform
import sys
import time
from pathlib import Path

from optobal.errors import OptobalError
from optobal.experiments.cross_robot.document import FIG, FIGURE, render
from optobal.experiments.cross_robot.figure import plot_survival
from optobal.experiments.cross_robot.protocol import REFERENCE_ROBOT
from optobal.experiments.cross_robot.runs import (
    bisect,
    cross_robots,
    level_scenarios,
    run_scenarios,
)
from optobal.experiments.cross_robot.summary import level_cells, summarise
from optobal.experiments.report import load_rows
from optobal.runs.identity import scenario_hash

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "results_cross_robot.md"


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: must be an integer >= 1")
    return value


def parse_args(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=_positive_int, default=5, help="seeds per condition (5)")
    p.add_argument("--steps", type=int, default=4, help="bisection halvings (4)")
    p.add_argument("--workers", type=_positive_int, default=os.cpu_count() or 1)
    p.add_argument("--out", type=Path, default=ROOT / "runs" / "cross_robot",
                   help="results store (default runs/cross_robot; resumable)")
    p.add_argument("--robots", help="comma-separated robots (default: every robot with a "
                   "cross-robot part)")
    p.add_argument("--doc", type=Path, default=DOC, help="the document to write")
    return p.parse_args(argv)


def _robots(text: str | None) -> list[str]:
    known = sorted(cross_robots(), key=lambda r: (r != REFERENCE_ROBOT, r))
    if text is None:
        return known
    robots = [r.strip() for r in text.split(",")]
    unknown = [r for r in robots if r not in known]
    if unknown:
        raise SystemExit(f"--robots: {', '.join(unknown)} not in the comparison; allowed "
                         f"values are {', '.join(known)}")
    return robots


def main(argv=None) -> int:
    args = parse_args(argv)
    if args.steps < 0:
        raise SystemExit(f"--steps {args.steps}: must be >= 0")
    robots = _robots(args.robots)
    t0 = time.time()
    errors = 0

    def execute(scenarios: list[dict]) -> list[dict]:
        nonlocal errors
        result = run_scenarios(scenarios, args.out, args.workers, stream=sys.stderr)
        errors += result.counts.get("error", 0)
        by_hash = {r["scenario_hash"]: r for r in load_rows(args.out)}
        return [by_hash[scenario_hash(s)] for s in scenarios]

    print(f"levels: {len(robots)} robots x 3 roles x 5 levels x {args.seeds} seeds",
          file=sys.stderr)
    execute(level_scenarios(robots, args.seeds))
    by_hash = {r["scenario_hash"]: r for r in load_rows(args.out)}
    brackets = {}
    for robot in robots:
        brackets.update(level_cells(robot, by_hash, args.seeds)[1])
    print(f"bisection: {len(brackets)} brackets x {args.steps} steps", file=sys.stderr)
    bisect(brackets, args.steps, args.seeds, execute)
    summary = summarise(load_rows(args.out), robots, args.seeds, args.steps)
    figures = args.doc.parent / FIG
    figures.mkdir(parents=True, exist_ok=True)
    plot_survival(summary, figures / FIGURE)
    meta = {
        "command": "python scripts/reproduce_cross_robot.py " + " ".join(argv or sys.argv[1:]),
        "date": dt.date.today().isoformat(),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
        "minutes": (time.time() - t0) / 60.0,
    }
    args.doc.write_text(render(summary, meta))
    print(f"wrote {args.doc} and {figures / FIGURE}", file=sys.stderr)
    return 1 if errors or summary["errors"] else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except OptobalError as err:
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)
