#!/usr/bin/env python
"""Reproduce paper 002 (3D-ZMP stable trot of a quadruped over uneven terrain).

The paper's own evaluation on eq. 35 (Fig. 6a): the foothold search plans the whole
climb, eq. 37 is evaluated on the 18-DoF model along the plan (Fig. 8a, 9, 12, Table 2
for the four variants, with and without the static leg-gravity moment), and a
side-by-side table marks each of the paper's results reproduced or not by the
tolerances of `summary`. Beyond the paper (labelled so in the document): the MuJoCo contact
trot on eq. 35 scaled to a 10 degree mean slope (``profile-scaled``) and on the full
profile, rough, step and flat terrains; the 3D ZMP against the zero-height ZMP on the
step; and the disturbances of the cross-robot comparison.

Writes docs/results_paper002.md and its figures in docs/figures/paper002/; every number
in the document comes from this run (``measure`` -> ``summarise`` -> ``render``, in
`optobal.experiments.paper002`: runs, summary (the paper's values and the tolerances),
document, figure; the literal text holds no number,
tests/experiments/test_paper002_document.py checks it).

    python scripts/reproduce_paper002.py [--quick] [--out FILE]

``--quick`` (short trots and plans, fewer disturbance levels) is a smoke test; it writes
to a temporary folder unless ``--out`` is given.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import mujoco

from optobal.experiments.paper002.document import render
from optobal.experiments.paper002.runs import measure, progress
from optobal.experiments.paper002.summary import summarise

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "results_paper002.md"
FIG_SUBDIR = Path("figures") / "paper002"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short trots, fewer levels")
    parser.add_argument("--out", type=Path, default=None, help="markdown file to write")
    args = parser.parse_args(argv)
    if args.out is None:
        doc = Path(tempfile.mkdtemp()) / DOC.name if args.quick else DOC
    else:
        doc = args.out
    fig_dir = doc.parent / FIG_SUBDIR
    fig_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    measurements = measure(args.quick, fig_dir)
    meta = {"command": "python scripts/reproduce_paper002.py" + (" --quick" if args.quick else ""),
            "date": datetime.date.today().isoformat(), "machine": platform.machine(),
            "cores": os.cpu_count(), "python": platform.python_version(),
            "mujoco": mujoco.__version__, "minutes": (time.perf_counter() - t0) / 60.0,
            "figures": str(fig_dir.relative_to(doc.parent))}  # fmt: skip
    doc.write_text(render(summarise(measurements, meta)))
    progress(f"wrote {doc} and {fig_dir} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
