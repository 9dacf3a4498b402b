"""Reproduce paper 003 section V and write docs/results_paper003.md.

    python scripts/reproduce_paper003.py [--seeds 10] [--bisect-seeds 5] [--workers 2]
                                         [--ball-mass 6] [--figures-only]

1. The five impact levels x {vision, vision-kf, oracle, blind, fixed-high, fixed-low} x seeds:
   survival counts, median peak CoP excursion and CoM displacement.
2. CoP-vs-time figures like paper Fig. 6-8 (polygon edges, trigger and impact marked).
3. The maximum survivable drop height per controller by bisection, each step decided by
   a majority of `--bisect-seeds` seeds; the headline is vision / blind in survivable
   impact energy (m g dh, so the ratio of heights).
4. Perception faults: latency 0-100 ms and dropped frames, vision, survival and lead time.
Runs go to a local process pool (spawn; one OpenCV/BLAS thread per worker).
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

CONTROLLERS = ("vision", "vision-kf", "oracle", "blind", "fixed-high", "fixed-low")
#: Rows that are a controller with other scenario settings: vision with the constant-
#: acceleration Kalman filter instead of the default pendulum-constrained one.
VARIANTS = {"vision-kf": {"controller": "vision", "estimator": "kf"}}
#: Controllers drawn at the low level (vision is drawn at every level).
FIGURE_LOW = ("fixed-high", "fixed-low", "blind", "oracle")
FIG_DIR = Path("docs/figures/paper003")
DISCUSSION = """## 5. Reading the results (and where they differ from the paper)

- **Vision survives the five paper levels {vision_levels}** (paper: 10/10 at every level).
  Unlike the paper, the blind scheme and the fixed-high baseline also survive most or all
  of the five levels with the default 6 kg ball: our robot stands centred (CoM over the
  middle of the soles, 10 cm ahead of the heel) and MuJoCo's ball contact is nearly
  inelastic, so the high level's ~13 N s is just within what a stiff robot pivoting on its
  heels absorbs (README, "Scenario default"). The paper does not give its ball mass or
  fixed gains.
- **What vision buys shows above the paper's levels**: the maximum survivable drop height
  (bisection, majority of {bisect_seeds} seeds) gives vision {ratio:.2f}x blind's impact
  energy and the oracle {oracle_ratio:.2f}x. Perception costs the gap between vision and the
  oracle: the first estimate arrives only once the ball has left the held position (and
  is in view) and been confirmed, plus one frame of latency, so vision triggers later than
  the oracle (median lead at the moderate level {lead_vision:.2f} s against
  {lead_oracle:.2f} s).
- **What the estimator changes.** vision-kf is the same scheme with the constant-
  acceleration Kalman filter (a track confirmed after three hits) instead of the
  pendulum-constrained one (two hits, `VISION_CONFIRM_HITS`). Its predicted time to
  impact runs 30-47 ms early at 0.3 s to go and its predicted impact speed high
  (docs/perception.md), so it leans further than the impact needs: at the low level the
  pendulum filter predicts an impact the robot absorbs standing (the post-impact capture
  point stays inside the polygon: no lean), where vision-kf leans by 2-3 cm. Its limit
  is {kf_drop:.3f} m against vision's {vision_drop:.3f} m ({kf_ratio:.2f}x blind's
  energy against {ratio:.2f}x): near the limit every lean is the full one, longer than
  the swing leaves (t_res > gamma_M t_B at the first estimate), so both trigger at their
  first estimate, and what separates them, and vision from the oracle, is when that
  estimate arrives, not how good it is.
- **Near the limit the head camera's field of view decides.** The camera (58 x 45 deg,
  30 deg below the horizon) sees the held ball whole at a 0.13 m drop (centre on row 141
  of 480, radius 90 px), cut by the top edge at 0.21 m (row 44) and not at all at 0.344 m
  (row -84, above the image). At 0.344 m (seed 100) the oracle's first estimate
  is 0.04 s after the release, vision's 0.24 s, when the ball has swung into view;
  vision then triggers at once (0.25-0.28 s before the impact over seeds 100-104) where
  the oracle could wait for its trigger condition (0.32 s). The ball enters the image at
  0.60 s and gives its first measurement at 0.72 s (an outline fit of a ball cut by the
  top edge); since the track cannot start at the held position (out of view), vision
  confirms it after two hits, at 0.76 s (`VISION_CONFIRM_HITS` in
  `optobal/experiments/frontend.py`; the perception package's three hits gave 0.80 s
  and, at 0.344 m, 1/5 survivals instead of 5/5). A wider or higher view would close
  most of the remaining gap.
- **The lean is dynamic.** The scheme asks for a lean in capture-point form of eq. 12-14
  (`OpticalImpedanceController._plan_lean`, docs/balance.md): eq. 14 as printed saturates at
  the polygon edge for any realistic contact stiffness. No lean is reached before the
  impact (t_res of a 5-8 cm lean exceeds the 0.3-0.4 s the swing leaves), so the robot meets
  the ball with its CoM moving toward it: its momentum, not only its position, absorbs the
  impulse. The brace to k_P,min (eq. 24-25) therefore rarely happens before the impact; the
  stiffness drops when E_SGN turns positive (absorbing) and rises again in recovery.
- **Perception faults** (section 4, at blind's limit height): each millisecond of latency
  costs about a millisecond of lead, and dropped frames delay the first estimate (the lead
  column); the survival column shows what that costs at blind's limit height.
"""


def _init_worker() -> None:
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"
    import cv2

    cv2.setNumThreads(1)


def _run(kwargs: dict) -> dict:
    from optobal.experiments.runner import run_impact
    from optobal.experiments.scenario import Scenario

    figure = kwargs.pop("_figure", None)
    label = kwargs.pop("controller")
    scenario = Scenario(**{**kwargs, **VARIANTS.get(label, {"controller": label})})
    result = run_impact(scenario)
    row = {
        "controller": label,
        "drop": scenario.drop_height_m,
        "level": scenario.level,
        "seed": scenario.seed,
        "latency": scenario.latency_s,
        "frame_drop": scenario.frame_drop,
        "outcome": result.verdict.outcome.value,
        "cop": result.metrics.peak_cop_excursion,
        "com": result.metrics.peak_com_displacement_m,
        "impact": result.metrics.impact_time_s,
        "trigger": getattr(getattr(result.controller, "supervisor", None), "trigger_time_s",
                           float("nan")),
        "wall": result.wall_time_s,
    }
    if figure:
        from optobal.viz.figures import plot_cop

        plot_cop(result, Path(figure))
    return row


def _pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(workers, mp_context=get_context("spawn"), initializer=_init_worker)


def _runs(pool, jobs: list[dict], label: str) -> list[dict]:
    t0 = time.time()
    rows = []
    for i, row in enumerate(pool.map(_run, jobs), 1):
        rows.append(row)
        eta = (time.time() - t0) / i * (len(jobs) - i)
        print(f"\r{label}: {i}/{len(jobs)} runs, ETA {eta:5.0f} s", end="", file=sys.stderr)
    print(file=sys.stderr)
    return rows


def _median(xs):
    xs = [x for x in xs if x == x]
    return statistics.median(xs) if xs else float("nan")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--bisect-seeds", type=int, default=5)
    parser.add_argument("--bisect-steps", type=int, default=7)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--ball-mass", type=float, default=6.0)
    parser.add_argument("--out", type=Path, default=Path("docs/results_paper003.md"))
    parser.add_argument("--figures-only", action="store_true",
                        help="only redraw the seed-0 CoP figures (no tables)")
    args = parser.parse_args()
    if args.figures_only:
        from optobal.experiments.scenario import LEVELS

        FIG_DIR.mkdir(parents=True, exist_ok=True)
        jobs = [dict(controller=c, drop_height_m=dh, level=lv, seed=0,
                     ball_mass_kg=args.ball_mass, _figure=str(FIG_DIR / f"cop_{c}_{lv}.png"))
                for c in CONTROLLERS for lv, dh in LEVELS.items()
                if c == "vision" or (lv == "low" and c in FIGURE_LOW)]
        with _pool(args.workers) as pool:
            _runs(pool, jobs, "figures")
        return

    from optobal.experiments.calibration import TresTable
    from optobal.experiments.scenario import LEVELS

    TresTable()(__import__("numpy").array([0.05, 0.0]))  # calibrate once, before the workers
    FIG_DIR.mkdir(parents=True, exist_ok=True)
    mass = args.ball_mass
    started = time.time()
    with _pool(args.workers) as pool:
        # 1 + 2: levels x controllers x seeds; figures from seed 0
        jobs = []
        for c in CONTROLLERS:
            for level, dh in LEVELS.items():
                for seed in range(args.seeds):
                    job = dict(controller=c, drop_height_m=dh, level=level, seed=seed,
                               ball_mass_kg=mass)
                    if seed == 0 and (c == "vision" or (level == "low" and c in FIGURE_LOW)):
                        job["_figure"] = str(FIG_DIR / f"cop_{c}_{level}.png")
                    jobs.append(job)
        grid = _runs(pool, jobs, "levels")

        # 3: bisection of the maximum survivable drop height, majority of seeds per step
        bounds = {c: [0.0, 1.0] for c in CONTROLLERS}  # survived, fell (1.0 = rod length)
        for _step in range(args.bisect_steps):
            jobs = []
            for c in CONTROLLERS:
                mid = sum(bounds[c]) / 2
                jobs += [dict(controller=c, drop_height_m=mid, seed=100 + s, ball_mass_kg=mass)
                         for s in range(args.bisect_seeds)]
            rows = _runs(pool, jobs, f"bisection step {_step + 1}")
            for c in CONTROLLERS:
                mine = [r for r in rows if r["controller"] == c]
                survived = sum(r["outcome"] == "survived" for r in mine)
                mid = sum(bounds[c]) / 2
                bounds[c][0 if 2 * survived > len(mine) else 1] = mid

        # 4: latency and frame drops (vision), at the level where blind falls if any
        fault_drop = min(1.0, max(bounds["blind"][1], 0.13))
        jobs = [dict(controller="vision", drop_height_m=fault_drop, seed=200 + s,
                     ball_mass_kg=mass, latency_s=lat, frame_drop=fd)
                for lat in (0.0, 0.04, 0.07, 0.1) for fd in (0.0, 0.2, 0.4)
                for s in range(args.bisect_seeds)]
        faults = _runs(pool, jobs, "faults")

    lines = [
        "# Paper 003 reproduced: optical impedance balancing against a ball pendulum",
        "",
        f"Command: `python scripts/reproduce_paper003.py --seeds {args.seeds} "
        f"--bisect-seeds {args.bisect_seeds} --workers {args.workers} --ball-mass {mass:g}`; "
        f"{datetime.date.today().isoformat()}, {platform.machine()}, 2-core VM, "
        f"{(time.time() - started) / 60:.0f} min.",
        "",
        f"Ball {mass:g} kg, radius 0.1 m, rod 1.0 m, frontal impact at CoM height; seeds jitter",
        "the release height (sigma 2 mm) and phase. Vision: rendered 640x480 RGB-D at 25 fps",
        "with the sensor noise model, one frame of latency, the pendulum-constrained filter",
        "(vision-kf: the constant-acceleration Kalman filter).",
        "",
        "## 1. Survival at the five paper levels",
        "",
        "Cells: survived / runs; median peak CoP excursion (fraction of the polygon",
        "half-length along the approach; >= 1: the CoP reached the heel and the feet rotated);",
        "median peak CoM displacement [cm].",
        "",
        "| controller | " + " | ".join(f"{k} ({v:.2f} m)" for k, v in LEVELS.items()) + " |",
        "|---|" + "---|" * len(LEVELS),
    ]
    for c in CONTROLLERS:
        cells = []
        for level in LEVELS:
            rows = [r for r in grid if r["controller"] == c and r["level"] == level]
            s = sum(r["outcome"] == "survived" for r in rows)
            cells.append(f"{s}/{len(rows)}; {_median([r['cop'] for r in rows]):.2f}; "
                         f"{100 * _median([r['com'] for r in rows]):.1f}")
        lines.append(f"| {c} | " + " | ".join(cells) + " |")
    lines += ["", "Trigger lead before impact (vision, vision-kf, oracle), median over the runs "
              "that leaned [s] (runs that leaned / runs; a run leans only when the predicted "
              "impact needs it):", ""]
    for c in ("vision", "vision-kf", "oracle"):
        cells = []
        for lv in LEVELS:
            rows = [r for r in grid if r["controller"] == c and r["level"] == lv]
            leaned = [r for r in rows if r["trigger"] == r["trigger"]]
            lead = _median([r["impact"] - r["trigger"] for r in leaned])
            cells.append(f"{lv} " + (f"{lead:.2f}" if leaned else "-")
                         + f" ({len(leaned)}/{len(rows)})")
        lines.append(f"- {c}: " + ", ".join(cells))
    lines += ["", "## 2. CoP against time (seed 0)", "",
              "Like paper 003 Fig. 6-8: the CoP along the approach with the polygon edges, the",
              "release, the lean trigger and the impact marked.", ""]
    for c in FIGURE_LOW:
        lines.append(f"![{c}, low](figures/paper003/cop_{c}_low.png)")
    for level in LEVELS:
        lines.append(f"![vision, {level}](figures/paper003/cop_vision_{level}.png)")
    lines += [
        "", "## 3. Maximum survivable drop height (bisection, majority of "
        f"{args.bisect_seeds} seeds per step, {args.bisect_steps} steps)", "",
        "| controller | survives [m] | falls [m] | impact energy m g dh [J] |", "|---|---|---|---|",
    ]
    for c in CONTROLLERS:
        lo, hi = bounds[c]
        lines.append(f"| {c} | {lo:.3f} | {hi:.3f} | {mass * 9.81 * lo:.1f} |")
    blind = bounds["blind"][0]
    ratio = bounds["vision"][0] / blind if blind > 0 else float("inf")
    oracle_ratio = bounds["oracle"][0] / blind if blind > 0 else float("inf")
    lines += ["", f"**Headline: vision / blind survivable impact energy = {ratio:.2f}** "
              f"(oracle / blind = {oracle_ratio:.2f}).",
              "", f"## 4. Perception faults (vision, drop {fault_drop:.3f} m, "
              f"{args.bisect_seeds} seeds)", "",
              "| latency [ms] | frame drops | survived | median lead [s] |", "|---|---|---|---|"]
    for lat in (0.0, 0.04, 0.07, 0.1):
        for fd in (0.0, 0.2, 0.4):
            rows = [r for r in faults if r["latency"] == lat and r["frame_drop"] == fd]
            s = sum(r["outcome"] == "survived" for r in rows)
            lead = _median([r["impact"] - r["trigger"] for r in rows])
            lines.append(f"| {lat * 1000:.0f} | {fd:.0%} | {s}/{len(rows)} | {lead:.2f} |")
    def _lead(c: str) -> float:
        return _median([r["impact"] - r["trigger"] for r in grid
                        if r["controller"] == c and r["level"] == "moderate"])

    vision_counts = [sum(r["outcome"] == "survived" for r in grid
                         if r["controller"] == "vision" and r["level"] == lv) for lv in LEVELS]
    lines += ["", DISCUSSION.format(
        vision_levels=("10/10 at every level" if all(n == args.seeds for n in vision_counts)
                       else "with " + ", ".join(f"{n}/{args.seeds}" for n in vision_counts)),
        bisect_seeds=args.bisect_seeds, ratio=ratio, oracle_ratio=oracle_ratio,
        lead_vision=_lead("vision"), lead_oracle=_lead("oracle"),
        kf_drop=bounds["vision-kf"][0], vision_drop=bounds["vision"][0],
        kf_ratio=bounds["vision-kf"][0] / blind if blind > 0 else float("inf"),
    )]
    args.out.write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
