"""Reproduce paper 003 section V and write docs/results_paper003.md (a generated document).

    python scripts/reproduce_paper003.py [--seeds 10] [--bisect-seeds 5] [--map-seeds 3]
                                         [--workers 2] [--from-rows FILE]

Runs, on a local process pool (spawn; one OpenCV/BLAS thread per worker):
1. the paper preset (ceiling pivot, 2.0 m rod, its ball) at the five levels under both
   readings of sec. V-A, for vision (pendulum filter), vision-kf, vision-fd (the paper's
   five-frame differences), oracle, blind, fixed-high and fixed-low, `--seeds` seeds each;
2. the mass x rod map (reading A, `--map-seeds` seeds) and the 0.5 kg grid of the preset's
   constraint (fixed-high at the low level, `--bisect-seeds` seeds);
3. the largest survivable drop per controller by bisection (`--bisect-seeds` seeds);
4. perception faults (latency, dropped frames) for vision;
5. the previous default (rod 1 m, 6 kg, everyone centred), `--previous-seeds` seeds.
The rows go to `--rows` (JSON, not in git); `--from-rows` rewrites the document from them
without running. The README's block between the paper003 markers is rewritten too.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import shlex
import sys
import time
from pathlib import Path

from optobal.experiments.calibration import TresTable
from optobal.experiments.paper003 import document, runs
from optobal.experiments.paper003.figure import plot_mass_map
from optobal.experiments.paper003.summary import summarise
from optobal.experiments.scenario import LEVELS_BY_READING, PAPER_STANCE, PENDULUM_PRESETS
from optobal.robots import coman

FIG_DIR = Path("docs/figures/paper003")
README = Path("README.md")
README_BEGIN, README_END = "<!-- paper003:begin -->", "<!-- paper003:end -->"


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return value


def parse_args(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seeds", type=_positive_int, default=10)
    p.add_argument("--bisect-seeds", type=_positive_int, default=5)
    p.add_argument("--bisect-steps", type=_positive_int, default=7)
    p.add_argument("--map-seeds", type=_positive_int, default=3)
    p.add_argument("--previous-seeds", type=_positive_int, default=5)
    p.add_argument("--workers", type=_positive_int, default=2)
    p.add_argument("--out", type=Path, default=Path("docs/results_paper003.md"))
    p.add_argument("--rows", type=Path, default=Path("runs/paper003/rows.json"))
    p.add_argument("--from-rows", type=Path, metavar="FILE",
                   help="write the document from saved rows, without running")
    return p.parse_args(argv)


def calibrate() -> None:
    """t_res once per stance the scheme stands in, before the workers start."""
    for stance in sorted({PAPER_STANCE[c] for c in ("vision", "oracle", "blind")} |
                         {"centred"}):
        TresTable(coman.SCENE_PENDULUM_XML, stance=stance).entry(0.0)


def run_everything(args: argparse.Namespace) -> list[dict]:
    rows: list[dict] = []
    with runs.pool(args.workers) as executor:
        rows += runs.run_all(executor, runs.paper_level_jobs(args.seeds, FIG_DIR), "levels")
        rows += runs.run_all(executor, runs.map_jobs(args.map_seeds, args.bisect_seeds), "map")
        rows += runs.bisect(executor, ("vision", "oracle", "blind", "fixed-high", "fixed-low"),
                            args.bisect_seeds, args.bisect_steps)
        fault_drop = LEVELS_BY_READING["A"]["high"]
        rows += runs.run_all(executor, runs.fault_jobs(args.bisect_seeds, fault_drop), "faults")
        rows += runs.run_all(executor, runs.previous_default_jobs(args.previous_seeds),
                             "previous default")
    return rows


def readme_block(summary: dict) -> str:
    """The README's paper-003 block: the side-by-side table, quoted with its date."""
    text = document.paper_table(summary)
    return "\n".join([README_BEGIN,
                      f"From [docs/results_paper003.md](docs/results_paper003.md), generated "
                      f"{summary['meta']['date']}:", "", *text[2:], README_END])


def write_readme(summary: dict) -> None:
    text = README.read_text()
    pattern = re.compile(re.escape(README_BEGIN) + ".*?" + re.escape(README_END), re.S)
    if not pattern.search(text):
        print(f"{README}: no {README_BEGIN} block; not updated", file=sys.stderr)
        return
    README.write_text(pattern.sub(lambda _m: readme_block(summary), text))


def main(argv=None) -> int:
    args = parse_args(argv)
    started = time.time()
    if args.from_rows:
        saved = json.loads(args.from_rows.read_text())
        rows, meta = saved["rows"], saved["meta"]
    else:
        FIG_DIR.mkdir(parents=True, exist_ok=True)
        calibrate()
        rows = run_everything(args)
        meta = {
            "command": shlex.join(["python", "scripts/reproduce_paper003.py",
                                   *(sys.argv[1:] if argv is None else argv)]),
            "date": datetime.date.today().isoformat(),
            "machine": platform.machine(),
            "cores": os.cpu_count(),
            "minutes": (time.time() - started) / 60.0,
        }
        args.rows.parent.mkdir(parents=True, exist_ok=True)
        args.rows.write_text(json.dumps({"meta": meta, "rows": rows}))
    summary = summarise(rows, meta)
    plot_mass_map(summary["map"], FIG_DIR / "mass_rod_map.png")
    args.out.write_text(document.render(summary))
    write_readme(summary)
    print(f"wrote {args.out} and {README} ({PENDULUM_PRESETS['paper'].about})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
