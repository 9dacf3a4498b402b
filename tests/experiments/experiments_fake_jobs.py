"""A fake robot job for sweep and store tests: instant, deterministic, and able to
raise, crash its worker, sleep, or report its worker's thread settings on demand.

Module-level functions so that spawned workers import them by name."""

from __future__ import annotations

import os
import signal
import textwrap
import time
from dataclasses import dataclass
from pathlib import Path

from optobal.runs.identity import ScenarioIdentity
from optobal.runs.job import Job

CONTROLLERS = {"a": "fake controller a", "b": "fake controller b (scores 0.5 more)"}


@dataclass(frozen=True)
class FakeScenario(ScenarioIdentity):
    """The fake robot's scenario: a number, a seed, and switches that make a run fail."""

    controller: str
    robot: str = "fake"
    x: float = 0.0
    seed: int = 0
    fail: bool = False
    crash: bool = False
    sleep_s: float = 0.0
    kill: bool = False


def fake_scenario(partial: dict) -> dict:
    """The fake job's full scenario dict (as `Job.scenario` makes it)."""
    return FAKE_JOB.scenario(partial)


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
    config=FakeScenario,
    run=fake_run,
    controllers=CONTROLLERS,
    headline_metric="score",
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
