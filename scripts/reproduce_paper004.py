#!/usr/bin/env python
"""Reproduce paper 004 (biped posture control with optimal force distribution).

Runs quiet standing, the front and back pushes of the paper's Fig. 7 and the side push of
Fig. 8b at the paper's push as we read it (`scenario.PAPER_PUSH_IMPULSE_N_S`: the largest
push within the paper's +-0.03 m / +-0.04 rad bound), the same pushes 10 % harder, the
pendulum ball scaled to body mass, and the controller without its foot force layer; then
bisects the largest push within the bound (and within the bound with the ZMP inside the
support domain) and the largest survivable ball and push (majority of seeds per step),
and writes docs/results_paper004.md, with its side-by-side table against the paper
(`optobal.controllers.biped_force_distribution.paper`) and small figures like Fig. 5-7 in
docs/figures/paper004/. The work is `optobal.experiments.paper004` (runs, summary with the
paper's timing and the verdicts, document, differences, figure); this is its command line.

    python scripts/reproduce_paper004.py [--seeds 3] [--quick]

``--quick`` bounds the run (2 s runs, coarse bisection) for a smoke test; it writes to
a temporary folder unless ``--out`` is given.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

from optobal.controllers.biped_force_distribution import paper
from optobal.experiments.paper004.document import render
from optobal.experiments.paper004.figure import plot_cases
from optobal.experiments.paper004.runs import progress, run_cases, run_limits

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "results_paper004.md"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3, help="seeds per bisection step (3-5)")
    parser.add_argument("--quick", action="store_true", help="2 s runs, coarse bisection")
    parser.add_argument("--out", type=Path, default=None, help="markdown file to write")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error(f"--seeds must be >= 1, got {args.seeds}")
    if args.out is None:
        doc = Path(tempfile.mkdtemp()) / "results_paper004.md" if args.quick else DOC
    else:
        doc = args.out
    fig_dir = doc.parent / "figures" / "paper004"
    fig_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    cases = run_cases(2.0 if args.quick else paper.PAPER_WINDOW_S)
    plot_cases(cases, fig_dir)
    seeds = 1 if args.quick else args.seeds
    limits = run_limits(seeds, args.quick)
    doc.write_text(render(cases, limits, seeds, fig_dir))
    progress(f"wrote {doc} and {fig_dir} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
