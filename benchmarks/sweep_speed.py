"""Sweep throughput: runs per minute with 1 and 2 local workers, and Ray vs local.

    /work/venv/bin/python benchmarks/sweep_speed.py [--repeats 2] [--duration 3.5]
        [--backends local1,local2,ray2] [--controllers fixed-high,fixed-low]

The same product (`--controllers`, default fixed-high and fixed-low, x the five levels x
`repeats` seeds, default 3.5 s simulated per run) is run into a fresh temporary store per
backend, one after the other. Reported per backend: total wall time from the call to the
last row (pool or Ray start included), runs per minute, and the start-up cost (time to
the first row minus that run's own wall time), and for the local pool the CPU seconds its
workers got per wall second (the cores the sweep really had: on a loaded machine, fewer).
Targets
(docs/benchmarks.md, "Sweeps"): 2 local workers >= 1.8x the runs per minute of 1 on 2
cores; Ray within 10 % of the local pool.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import tempfile
import time
from pathlib import Path

from optobal.experiments import jobs
from optobal.experiments.scenario import PREVIOUS_DEFAULT
from optobal.experiments.store import ResultStore
from optobal.experiments.sweep import expand_grid, run_local, run_ray

BACKENDS = {"local1": ("local", 1), "local2": ("local", 2), "ray2": ("ray", 2)}


def bench(backend: str, workers: int, scenarios: list[dict], out: Path) -> dict:
    """Run `scenarios` on one backend into a store at `out`; timings in seconds."""
    run = jobs.get_job("coman").run
    store = ResultStore.create(out)
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    first_s = None
    walls = []
    rows = (
        run_ray(run, scenarios, workers) if backend == "ray" else run_local(run, scenarios, workers)
    )
    with store.writing():
        for _, row in rows:
            if first_s is None:
                first_s = time.perf_counter() - t0
                startup = first_s - row["wall_time_s"]
            store.append(row)
            walls.append(row["wall_time_s"])
    total = time.perf_counter() - t0
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    # CPU seconds the (reaped) worker processes got per wall second: the cores the sweep
    # really had. Ray's workers are not our children: not measured there.
    cores = (cpu1.ru_utime + cpu1.ru_stime - cpu0.ru_utime - cpu0.ru_stime) / total
    errors = sum(r["outcome"] == "error" for r in store.rows())
    return {
        "total_s": total,
        "runs_per_min": len(scenarios) / total * 60,
        "startup_s": startup,
        "median_run_s": statistics.median(walls),
        "errors": errors,
        "cores_used": cores if backend == "local" else float("nan"),
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=2, help="seeds per condition (default 2)")
    p.add_argument("--duration", type=float, default=3.5, help="simulated s per run")
    p.add_argument("--backends", default="local1,local2,ray2", help=",".join(BACKENDS))
    p.add_argument("--rounds", type=int, default=1, help="run the backends this many times")
    p.add_argument("--controllers", default="fixed-high,fixed-low",
                   help="comma-separated controllers of the product (default fixed-high,"
                        "fixed-low: short runs, where per-run overhead shows most)")
    args = p.parse_args()
    axes = {
        "controller": args.controllers.split(","),
        "level": ["low", "low-moderate", "moderate", "high-moderate", "high"],
        "duration_s": [args.duration],
        # the scenario the tables were measured on: optobal's first default (rod 1 m, 6 kg,
        # centred), where the fixed-gain runs mostly last their whole duration
        **{name: [value] for name, value in PREVIOUS_DEFAULT.items()},
    }
    scenarios = expand_grid("coman", axes, repeats=args.repeats)
    print(
        f"{len(scenarios)} runs of {args.duration:g} s simulated; {os.cpu_count()} CPUs; "
        f"load average {os.getloadavg()[0]:.2f} at start"
    )
    names = args.backends.split(",")
    results: dict[str, list[dict]] = {name: [] for name in names}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.rounds):
            for name in names if k % 2 == 0 else names[::-1]:  # alternate the order
                backend, workers = BACKENDS[name]
                r = bench(backend, workers, scenarios, Path(tmp) / f"{name}-{k}")
                results[name].append(r)
                print(
                    f"  round {k + 1} {name}: {r['total_s']:.1f} s, {r['runs_per_min']:.1f} "
                    f"runs/min, start-up {r['startup_s']:.1f} s, median run "
                    f"{r['median_run_s']:.2f} s, {r['cores_used']:.2f} cores used, "
                    f"{r['errors']} errors, load {os.getloadavg()[0]:.2f}",
                    flush=True,
                )
    best = {name: min(rs, key=lambda r: r["total_s"]) for name, rs in results.items()}
    print(f"\nbest of {args.rounds} round(s) per backend:\n")
    print(
        "| backend | workers | total wall [s] | runs/min | start-up [s] | median run [s] "
        "| cores used |"
    )
    print("|---|---|---|---|---|---|---|")
    for name, r in best.items():
        backend, workers = BACKENDS[name]
        print(
            f"| {backend} | {workers} | {r['total_s']:.1f} | {r['runs_per_min']:.1f} | "
            f"{r['startup_s']:.1f} | {r['median_run_s']:.2f} | {r['cores_used']:.2f} |"
        )
    if "local1" in best and "local2" in best:
        speedup = best["local2"]["runs_per_min"] / best["local1"]["runs_per_min"]
        print(f"\n2 workers / 1 worker = {speedup:.2f}x (target >= 1.8x)")
    if "local2" in best and "ray2" in best:
        over = best["ray2"]["total_s"] / best["local2"]["total_s"] - 1
        steady = (best["ray2"]["total_s"] - best["ray2"]["startup_s"]) / (
            best["local2"]["total_s"] - best["local2"]["startup_s"]
        ) - 1
        print(
            f"Ray overhead vs local (2 workers): {100 * over:+.1f} % in total, "
            f"{100 * steady:+.1f} % without start-up (target <= 10 %)"
        )
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
