"""The runs of the paper-003 reproduction: job lists, one run -> one row, the process pool.

A job is a flat dict: ``section`` (which table it feeds), ``label`` (a controller name or
a row variant of `VARIANTS`), the Scenario fields, and optionally ``figure`` (a PNG path
for the CoP figure of that run). A row is what the summary needs of one run
(`run_row`); rows are plain dicts so they pickle to the workers and to JSON.
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

from optobal.experiments.impact import scheme_summary
from optobal.experiments.runner import run_impact
from optobal.experiments.scenario import (
    LEVEL_NAMES,
    LEVELS_BY_READING,
    PENDULUM_PRESETS,
    PREVIOUS_DEFAULT,
    Scenario,
)
from optobal.viz.figures import plot_cop

#: Rows of the tables that are a controller with other scenario settings: the scheme with
#: the constant-acceleration Kalman filter, and with the paper's five-frame differences
#: (sec. III-A: "velocity ... and acceleration ... over a sequence of five consecutive
#: frames"); `vision` is the pendulum-constrained filter.
VARIANTS: dict[str, dict[str, str]] = {
    "vision-kf": {"controller": "vision", "estimator": "kf"},
    "vision-fd": {"controller": "vision", "estimator": "finite-diff"},
}
#: Every row of the level tables, the scheme's first.
LABELS = ("vision", "vision-kf", "vision-fd", "oracle", "blind", "fixed-high", "fixed-low")
#: Rows that run the scheme with a ball estimate (trigger, lean, brace).
SCHEME_LABELS = ("vision", "vision-kf", "vision-fd", "oracle")
#: Labels drawn at the low level (vision is drawn at every level).
FIGURE_LOW = ("fixed-high", "fixed-low", "blind", "oracle")
#: The mass x rod map: rods [m] (the Dysturbance-length rod and the paper preset's ceiling
#: rod); ball masses [kg] for the blind-cost controllers, denser around the paper
#: preset's constraint; the scheme's coarser masses (a vision run renders ~90 frames: ten
#: times a blind run's cost).
MAP_RODS_M = (1.0, 2.0)
MAP_MASSES_KG = (2.0, 4.0, 6.0, 8.0, 9.0, 10.0, 11.0, 12.0, 14.0)
MAP_SCHEME_MASSES_KG = (6.0, 10.0, 14.0)
MAP_LABELS = ("fixed-high", "fixed-low", "blind", "vision")
#: The ball-mass grid of the paper preset's constraint: 0.5 kg steps (fixed-high, low).
CONSTRAINT_MASSES_KG = tuple(0.5 * i for i in range(1, 31))
#: Perception faults (vision at the paper preset): latencies [s] x frame-drop rates.
FAULT_LATENCIES_S = (0.0, 0.04, 0.1)
FAULT_DROPS = (0.0, 0.4)


def scenario_of(job: dict) -> Scenario:
    """The Scenario of a job (its label resolved through `VARIANTS`)."""
    fields = {k: v for k, v in job.items() if k not in ("section", "label", "figure")}
    return Scenario(**{**fields, **VARIANTS.get(job["label"], {"controller": job["label"]})})


def run_row(job: dict) -> dict:
    """Run one job; the row the summary reads (and the CoP figure when asked)."""
    scenario = scenario_of(job)
    result = run_impact(scenario)
    m = result.metrics
    scheme = scheme_summary(result)
    row = {
        "section": job["section"],
        "label": job["label"],
        "reading": scenario.reading,
        "level": scenario.level,
        "drop_m": scenario.drop_height_m,
        "seed": scenario.seed,
        "mass_kg": scenario.ball_mass_kg,
        "rod_m": scenario.rod_length_m,
        "stance": scenario.robot_stance,
        "latency_s": scenario.latency_s,
        "frame_drop": scenario.frame_drop,
        "pivot_height_m": result.pivot_height_m,
        "outcome": result.verdict.outcome.value,
        "cop": m.peak_cop_excursion,
        "com_m": m.peak_com_displacement_m,
        "sole_tilt_rad": m.peak_sole_tilt_rad,
        "impact_s": m.impact_time_s,
        "wall_s": result.wall_time_s,
        # capture time of the first ball estimate, after the release [s]
        "first_estimate_s": (
            result.perception.estimates[0][0] - result.release_time_s
            if result.perception is not None and result.perception.estimates
            else math.nan
        ),
        "trigger_s": math.nan,
        "lean_reached": None,
        "lean_error_m": math.nan,
        "k_min_lead_s": math.nan,
    }
    if scheme is not None:
        row["trigger_s"] = scheme["trigger_time_s"]
        row["lean_reached"] = scheme["lean_reached_before_impact"]
        row["lean_error_m"] = scheme["lean_error_at_impact_m"] or math.nan
        row["k_min_lead_s"] = scheme["k_p_min_before_impact_s"]
    if job.get("figure"):
        plot_cop(result, Path(job["figure"]))
    return row


def _paper(reading: str) -> dict:
    """The paper preset's scenario fields under `reading`."""
    return {**PENDULUM_PRESETS["paper"].fields(), "reading": reading}


def level_jobs(section: str, seeds: int, fields: dict, figures: Path | None = None) -> list[dict]:
    """Every label x level (of ``fields["reading"]``) x seed; seed-0 figures when asked."""
    jobs = []
    for label in LABELS:
        for level in LEVEL_NAMES:
            drop = LEVELS_BY_READING[fields.get("reading", "A")][level]
            for seed in range(seeds):
                job = dict(section=section, label=label, level=level, drop_height_m=drop,
                           seed=seed, **fields)
                if figures and seed == 0 and (label == "vision" or
                                              (level == "low" and label in FIGURE_LOW)):
                    job["figure"] = str(figures / f"cop_{label}_{level}.png")
                jobs.append(job)
    return jobs


def paper_level_jobs(seeds: int, figures: Path) -> list[dict]:
    """Sections "A" and "B": the paper preset at both readings (figures for A)."""
    return level_jobs("A", seeds, _paper("A"), figures) + level_jobs("B", seeds, _paper("B"))


def previous_default_jobs(seeds: int) -> list[dict]:
    """Section "previous": optobal's first default (rod 1 m, 6 kg, everyone centred)."""
    fields = {**PREVIOUS_DEFAULT, "reading": "A"}
    return level_jobs("previous", seeds, fields)


def map_masses(label: str) -> tuple[float, ...]:
    """The ball masses of `label`'s map row [kg]."""
    return MAP_SCHEME_MASSES_KG if label in SCHEME_LABELS else MAP_MASSES_KG


def map_jobs(seeds: int, constraint_seeds: int) -> list[dict]:
    """Section "map": mass x rod x level x controller (reading A, paper stances); section
    "constraint": the 0.5 kg grid of fixed-high at the low level with the preset's rod."""
    jobs = []
    for label in MAP_LABELS:
        for rod in MAP_RODS_M:
            for mass in map_masses(label):
                for level in LEVEL_NAMES:
                    jobs += [dict(section="map", label=label, level=level,
                                  drop_height_m=LEVELS_BY_READING["A"][level], seed=seed,
                                  ball_mass_kg=mass, rod_length_m=rod)
                             for seed in range(seeds)]
    rod = PENDULUM_PRESETS["paper"].rod_length_m
    for mass in CONSTRAINT_MASSES_KG:
        jobs += [dict(section="constraint", label="fixed-high", level="low",
                      drop_height_m=LEVELS_BY_READING["A"]["low"], seed=seed,
                      ball_mass_kg=mass, rod_length_m=rod) for seed in range(constraint_seeds)]
    return jobs


def fault_jobs(seeds: int, drop_m: float) -> list[dict]:
    """Section "faults": vision with latency and dropped frames at one drop height."""
    return [dict(section="faults", label="vision", drop_height_m=drop_m, seed=200 + s,
                 latency_s=lat, frame_drop=fd, **_paper("A"))
            for lat in FAULT_LATENCIES_S for fd in FAULT_DROPS for s in range(seeds)]


def bisection_jobs(bounds: dict[str, list[float]], seeds: int) -> list[dict]:
    """One bisection step: each label at the middle of its bracket, `seeds` seeds."""
    return [dict(section="bisection", label=label, drop_height_m=sum(b) / 2, seed=100 + s,
                 **_paper("A"))
            for label, b in bounds.items() for s in range(seeds)]


def _init_worker() -> None:
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = "1"
    import cv2

    cv2.setNumThreads(1)


def pool(workers: int) -> ProcessPoolExecutor:
    """A spawn pool, one OpenCV/BLAS thread per worker (DESIGN.md "Known traps")."""
    return ProcessPoolExecutor(workers, mp_context=get_context("spawn"),
                               initializer=_init_worker)


def run_all(executor, jobs: Sequence[dict], label: str) -> list[dict]:
    """Rows of `jobs` in order, with a progress line (count and ETA) on stderr."""
    t0 = time.time()
    rows = []
    for i, row in enumerate(executor.map(run_row, jobs, chunksize=1), 1):
        rows.append(row)
        eta = (time.time() - t0) / i * (len(jobs) - i)
        print(f"\r{label}: {i}/{len(jobs)} runs, ETA {eta:5.0f} s", end="", file=sys.stderr)
    print(file=sys.stderr)
    return rows


def bisect(executor, labels: Iterable[str], seeds: int, steps: int) -> list[dict]:
    """The largest survivable drop per label (paper preset, reading A): each step halves
    the bracket [survived, fell] by the majority of `seeds` seeds; returns every row."""
    bounds = {label: [0.0, PENDULUM_PRESETS["paper"].rod_length_m] for label in labels}
    rows: list[dict] = []
    for step in range(steps):
        mine = run_all(executor, bisection_jobs(bounds, seeds), f"bisection {step + 1}/{steps}")
        for label, b in bounds.items():
            got = [r for r in mine if r["label"] == label]
            survived = sum(r["outcome"] == "survived" for r in got)
            b[0 if 2 * survived > len(got) else 1] = sum(b) / 2
        rows += [{**r, "step": step} for r in mine]
    return rows
