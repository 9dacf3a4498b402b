"""Which levels does each fixed-gain controller survive? Ball mass x level x controller.

    python scripts/fixed_gain_sweep.py [--seeds 1] [--out docs/results_fixed_gain.md]

Writes a markdown table (outcome and peak CoP excursion per cell) for the README's
"Scenario default" section. One run per cell and seed; the seed jitters the release
height (sigma 2 mm) and the release phase, as a hand release would.
"""

from __future__ import annotations

import argparse
import datetime
import platform
from pathlib import Path

from optobal.experiments.runner import run_impact
from optobal.experiments.scenario import LEVELS, Scenario

MASSES_KG = (3.5, 6.0, 9.0)
CONTROLLERS = ("fixed-high", "fixed-low")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--out", type=Path, default=Path("docs/results_fixed_gain.md"))
    args = parser.parse_args()
    lines = [
        "# Fixed-gain baselines against the pendulum (ball mass x level)",
        "",
        f"Command: `python scripts/fixed_gain_sweep.py --seeds {args.seeds}`; "
        f"{datetime.date.today().isoformat()}, {platform.machine()}.",
        "",
        "Cells: survived runs / seeds, and the median peak CoP excursion (fraction of the",
        "polygon half-length along the approach; >= 1 means the CoP reached the heel edge",
        "and the feet rotated).",
        "",
    ]
    header = "| ball | controller | " + " | ".join(f"{k} ({v:.2f} m)" for k, v in LEVELS.items())
    lines += [header + " |", "|---|---|" + "---|" * len(LEVELS)]
    for mass in MASSES_KG:
        for controller in CONTROLLERS:
            cells = []
            for level in LEVELS:
                runs = [
                    run_impact(Scenario.at_level(controller, level, ball_mass_kg=mass, seed=s))
                    for s in range(args.seeds)
                ]
                survived = sum(r.verdict.outcome.value == "survived" for r in runs)
                excursions = sorted(r.metrics.peak_cop_excursion for r in runs)
                cells.append(f"{survived}/{len(runs)} ({excursions[len(excursions) // 2]:.2f})")
            lines.append(f"| {mass:g} kg | {controller} | " + " | ".join(cells) + " |")
            print(lines[-1], flush=True)
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
