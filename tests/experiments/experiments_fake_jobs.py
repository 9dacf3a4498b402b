"""A fake robot job for sweep and store tests: instant, deterministic, and able to
raise, crash its worker, sleep, or report its worker's thread settings on demand.

Module-level functions so that spawned workers import them by name."""

from __future__ import annotations

import os
import signal
import textwrap
import time
from pathlib import Path

from optobal.errors import ConfigError
from optobal.experiments.jobs import Job

FIELDS = ("robot", "controller", "x", "seed", "fail", "crash", "sleep_s", "kill")
DEFAULTS = {
    "robot": "fake", "x": 0.0, "seed": 0, "fail": False, "crash": False, "sleep_s": 0.0,
    "kill": False,
}
CONTROLLERS = ("a", "b")


def fake_scenario(partial: dict) -> dict:
    unknown = sorted(set(partial) - set(FIELDS))
    if unknown:
        raise ConfigError(f"unknown scenario parameter {unknown[0]!r}: allowed are {FIELDS}")
    d = {**DEFAULTS, **partial}
    if d.get("controller") not in CONTROLLERS:
        raise ConfigError(f"controller={d.get('controller')!r}: allowed values are a, b")
    d["x"] = float(d["x"])
    d["seed"] = int(d["seed"])
    d["sleep_s"] = float(d["sleep_s"])
    for flag in ("fail", "crash", "kill"):
        d[flag] = d[flag] in (True, "true", "True", "1", 1)
    return {k: d[k] for k in FIELDS}


def fake_run(d: dict) -> dict:
    if d["fail"]:
        raise RuntimeError(f"boom at x={d['x']}")
    if d["crash"]:
        os._exit(3)  # the worker process dies, as in a crash in native code
    if d["kill"]:
        os.kill(os.getpid(), signal.SIGKILL)  # as the OOM killer or a user would
    if d["sleep_s"]:
        time.sleep(d["sleep_s"])
    score = d["x"] * 2 + d["seed"] + (0.5 if d["controller"] == "b" else 0.0)
    return {
        "scenario": d,
        "outcome": "survived" if score < 3 else "fell",
        "reason": f"score {score}",
        "metrics": {"score": score, "nan_metric": float("nan")},
        "sim_time_s": 1.0,
        "custom_number": 7,
    }


def probe_threads(d: dict) -> dict:
    import cv2

    return {
        "scenario": d,
        "outcome": "survived",
        "reason": "probe",
        "metrics": {},
        "omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
        "openblas_num_threads": os.environ.get("OPENBLAS_NUM_THREADS"),
        "cv2_threads": cv2.getNumThreads(),
    }


FAKE_JOB = Job(
    robot="fake",
    run=fake_run,
    scenario=fake_scenario,
    parameters=lambda: FIELDS,
    controllers=lambda: CONTROLLERS,
)


def write_sweep_script(
    path: Path, out: Path, xs: list, sleep_s: float, workers: int = 2
) -> Path:
    """A script at `path` that runs the fake job's sweep over `xs` (each run sleeping
    `sleep_s`) into the store `out`: for tests that kill or race a sweep process."""
    here = Path(__file__).resolve().parent
    path.write_text(textwrap.dedent(
        f"""
        import sys
        sys.path[:0] = [{str(here)!r}, {str(here.parents[1])!r}]
        from experiments_fake_jobs import FAKE_JOB
        from optobal.experiments import jobs, sweep
        jobs.register_job(FAKE_JOB)
        if __name__ == "__main__":
            s = sweep.expand_grid("fake", {{"controller": ["a"], "x": {list(xs)!r},
                                             "sleep_s": [{sleep_s!r}]}})
            sweep.run_sweep(s, {str(out)!r}, workers={workers}, progress=False)
        """
    ))
    return path
