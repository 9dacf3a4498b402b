"""Jobs: the mechanism that runs any robot's job, from a flat scenario dict to a flat row.

A *job* (`optobal.runs.job.Job`) is what a sweep worker executes; each robot package
exposes its own and names it under the ``optobal.jobs`` entry-point group
(pyproject.toml), so this module imports no robot: `jobs` discovers them. `execute`
wraps a job's ``run`` for the workers: it never raises, turns the summary into a flat row
(`optobal.runs.row.flatten_summary`) and records a run that raised as outcome ``error``
with its message.

Worker processes pin OpenCV and BLAS/OpenMP threads to one (`THREAD_ENV`,
`init_worker`): N workers on N cores, never N x N threads. GL contexts are created by
the runs themselves, i.e. inside the workers, never in the sweep's parent process.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Mapping, Sequence
from functools import cache
from importlib.metadata import entry_points
from typing import Any

import cv2

from optobal.errors import ConfigError
from optobal.runs.identity import scenario_hash
from optobal.runs.job import Job
from optobal.runs.row import Row, error_row, flatten_summary, stamp

#: The entry-point group under which robot packages name their `Job`.
JOB_GROUP = "optobal.jobs"

#: Environment for sweep workers: one thread each for OpenMP, the BLAS libraries and
#: numexpr. Set before the worker process starts (the libraries read it when loaded).
#: The GL backend variables (`GL_ENV_KEYS`) are passed on too once chosen.
THREAD_ENV = {
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "BLIS_NUM_THREADS": "1",
    "VECLIB_MAXIMUM_THREADS": "1",
    "NUMEXPR_NUM_THREADS": "1",
}

GL_ENV_KEYS = ("MUJOCO_GL", "PYOPENGL_PLATFORM")


#: Jobs added with `register_job` (e.g. a test's fake robot), beside the discovered ones.
JOBS: dict[str, Job] = {}


@cache
def discovered_jobs() -> dict[str, Job]:
    """The jobs named under the `JOB_GROUP` entry points (loaded once per process)."""
    found: dict[str, Job] = {}
    for point in sorted(entry_points(group=JOB_GROUP), key=lambda p: p.name):
        job = point.load()
        if not isinstance(job, Job) or job.robot != point.name:
            raise TypeError(
                f"entry point {point.name!r} ({point.value}) is not the Job of robot "
                f"{point.name!r}"
            )
        found[job.robot] = job
    return found


def jobs() -> dict[str, Job]:
    """Every robot's job by robot name: the discovered ones, then the registered ones."""
    found = {**discovered_jobs(), **JOBS}
    if not found:
        raise ConfigError(
            f"no robot jobs registered under {JOB_GROUP!r}: is optobal installed "
            "(pip install -e .)?"
        )
    return found


def register_job(job: Job) -> Job:
    """Add (or replace) the job of `job.robot` beside the discovered ones."""
    JOBS[job.robot] = job
    return job


def get_job(robot: str) -> Job:
    """The job of `robot`; ConfigError naming the robots there are."""
    try:
        return jobs()[robot]
    except KeyError:
        raise ConfigError(f"robot={robot!r}: allowed values are {', '.join(jobs())}") from None


def headline_metric(robot: str, available: Sequence[str]) -> str:
    """The metric to show first for `robot`'s rows: its job's headline metric, or (for a
    robot no longer registered, or rows without that metric) the first one available."""
    job = jobs().get(robot)
    if job is not None and job.headline_metric in available:
        return job.headline_metric
    return available[0] if available else ""


def pair_hash(scenario: Mapping[str, Any]) -> str:
    """Identity of a scenario with its controller left out: runs of two controllers on
    the same impact, ball, direction and seed share it (used to pair them)."""
    return scenario_hash({k: v for k, v in scenario.items() if k != "controller"})


# ---------------------------------------------------------------- worker side


def init_worker() -> None:
    """Pin this process to one OpenCV / BLAS / OpenMP thread. Idempotent.

    Environment variables only reach libraries loaded after they are set, so the sweep
    also passes `THREAD_ENV` to the worker processes when it starts them."""
    for key, value in THREAD_ENV.items():
        os.environ[key] = value
    cv2.setNumThreads(1)


def execute(run: Callable[[dict], dict], scenario: dict) -> Row:
    """Run one full scenario with `run` in this process and return its flat row.

    Never raises for a failing run (Exception): the row then has outcome ``error``.
    KeyboardInterrupt and SystemExit pass through (the sweep is being stopped)."""
    init_worker()
    wall0 = time.perf_counter()
    try:
        summary = run(dict(scenario))
        row = flatten_summary(summary, scenario)
        if not math.isfinite(row["wall_time_s"]):
            row["wall_time_s"] = time.perf_counter() - wall0
    except Exception as err:  # noqa: BLE001 - a failing run is data, the sweep goes on
        row = error_row(scenario, err, time.perf_counter() - wall0)
    return stamp(row)
