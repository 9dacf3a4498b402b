"""The local sweep backend: a spawn process pool whose workers die with their parent.

A `ProcessPoolExecutor` with the *spawn* start method (no GL or OpenCV state is
inherited; each worker creates its own GL context when a run renders), `jobs.THREAD_ENV`
in the workers' environment and `pool_worker_init` as initializer, so OpenCV and BLAS
use one thread per worker.

- **Workers die with the sweep.** Each worker asks Linux to send it SIGKILL when its
  parent dies (``prctl(PR_SET_PDEATHSIG)``), or, elsewhere, watches the parent's pid
  from a thread; a parent killed with SIGKILL leaves no orphaned worker (and the
  resource tracker, whose pipe then closes, exits too). Linux sends the signal when the
  parent *thread* that started the worker ends: the pool is started and shut down by
  the thread that runs the sweep, so this is the same.
- **A worker that dies** (a crash inside a native library, the OOM killer, a kill)
  breaks the pool: it is named (pid, signal or exit code) in `deaths`, the pool is
  restarted, the runs that were in flight go again one at a time (each is retried
  once), and the one that kills its worker alone is recorded as ``error`` with the cause.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Generator, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

from optobal.errors import OptobalError
from optobal.experiments import jobs
from optobal.experiments.jobs import execute
from optobal.runs.row import Row, error_row, stamp

#: Runs queued per worker beyond the one it is running (keeps Ctrl-C quick).
QUEUE_PER_WORKER = 1
#: Pool restarts after worker deaths before the sweep gives up.
MAX_POOL_RESTARTS = 5
#: linux/prctl.h: deliver a signal to this process when its parent dies.
PR_SET_PDEATHSIG = 1
#: How often a worker without prctl checks that its parent is alive [s].
WATCHDOG_PERIOD_S = 0.5

RunFn = Callable[[dict], dict]


class SweepError(OptobalError):
    """The sweep cannot go on (e.g. workers keep dying); the store keeps its rows."""


@dataclass(frozen=True)
class WorkerDeath:
    """A pool worker that died: its pid and exit code (negative: killed by a signal)."""

    pid: int
    exitcode: int | None

    def describe(self) -> str:
        code = self.exitcode
        if code is not None and code < 0:
            try:
                how = f"killed by {signal.Signals(-code).name}"
            except ValueError:
                how = f"killed by signal {-code}"
        else:
            how = f"exit code {code}"
        return f"pid {self.pid}, {how}"


# ---------------------------------------------------------------- the workers


def _watch_parent(parent_pid: int) -> None:
    while os.getppid() == parent_pid:
        time.sleep(WATCHDOG_PERIOD_S)
    os._exit(1)


def die_with_parent(parent_pid: int) -> str:
    """Make this process die when `parent_pid` (its parent) does; returns the means
    ("prctl" on Linux, else "watchdog"). Exits at once if the parent is already gone."""
    means = "watchdog"
    if sys.platform.startswith("linux"):
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0:
            means = "prctl"
    if os.getppid() != parent_pid:  # the parent died before the request took effect
        os._exit(1)
    if means == "watchdog":
        threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True).start()
    return means


def pool_worker_init(parent_pid: int) -> None:
    """Initializer of local pool workers: die with the parent; one thread each; Ctrl-C
    goes to the parent, which stops the workers itself (no traceback per worker)."""
    die_with_parent(parent_pid)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    jobs.init_worker()


@contextlib.contextmanager
def thread_env() -> Iterator[None]:
    """`jobs.THREAD_ENV` in this process's environment while workers are spawned (they
    inherit it before loading any library), restored afterwards."""
    saved = {k: os.environ.get(k) for k in jobs.THREAD_ENV}
    os.environ.update(jobs.THREAD_ENV)
    try:
        yield
    finally:
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


# ---------------------------------------------------------------- the pool


def _crash_row(scenario: dict, deaths: list[WorkerDeath]) -> Row:
    who = f" ({deaths[-1].describe()})" if deaths else ""
    message = (
        f"the worker process died{who} while running this scenario alone, after a first "
        "try that broke the pool too (a crash in native code, out of memory, or a kill)"
    )
    return stamp(error_row(scenario, SweepError(message), math.nan))


def _kill_pool(pool: ProcessPoolExecutor) -> None:
    # Stop running workers now: their rows would be thrown away anyway.
    processes = getattr(pool, "_processes", None) or {}
    for process in list(processes.values()):
        with contextlib.suppress(Exception):
            process.terminate()
    pool.shutdown(wait=True, cancel_futures=True)


def _dead_workers(processes: dict) -> list[WorkerDeath]:
    """The workers of a broken pool that had died: those with an exit code other than
    the SIGTERM the pool sends the survivors (all of them when none has another)."""
    ended = [WorkerDeath(pid, p.exitcode) for pid, p in processes.items() if p.exitcode is not None]
    crashed = [d for d in ended if d.exitcode != -signal.SIGTERM]
    return crashed or ended


def run_local(
    run: RunFn,
    scenarios: Iterable[dict],
    workers: int,
    deaths: list[WorkerDeath] | None = None,
) -> Iterator[tuple[dict, Row]]:
    """Run `scenarios` on a spawn process pool of `workers`; yields (scenario, row) as
    runs finish (completion order). Every worker that died is appended to `deaths`.

    A worker that dies breaks the pool; the runs then in flight are suspects and run
    again one at a time in a pool of one, where a death names its run for certain: that
    run is recorded as ``error`` and the others go on."""
    deaths = [] if deaths is None else deaths
    todo = list(scenarios)
    todo.reverse()  # pop() from the end keeps the given order
    context = multiprocessing.get_context("spawn")
    fruitless = 0  # consecutive pool deaths without a single finished run
    with thread_env():
        while todo:
            lost: list[dict] = []
            finished = yield from _pool_round(run, todo, workers, context, lost, deaths)
            suspects = lost[::-1]
            while suspects:
                alone: list[dict] = []
                finished += yield from _pool_round(run, suspects, 1, context, alone, deaths)
                for scenario in alone:
                    yield scenario, _crash_row(scenario, deaths)
            fruitless = fruitless + 1 if lost and not finished else 0
            if fruitless > MAX_POOL_RESTARTS:
                raise SweepError(
                    f"worker processes died {fruitless} times in a row without finishing "
                    f"a run; stopping the sweep ({len(todo)} runs not run). The store "
                    "keeps every finished row."
                )


def _fill(pool, todo, inflight, depth, run) -> bool:
    """Submit runs from the end of `todo` until `depth` are in flight; False when the
    pool turned out broken (the run taken goes back: not its fault)."""
    while todo and len(inflight) < depth:
        scenario = todo.pop()
        try:
            inflight[pool.submit(execute, run, scenario)] = scenario
        except BrokenProcessPool:
            todo.append(scenario)
            return False
    return True


def _pool_round(
    run: RunFn,
    todo: list[dict],
    workers: int,
    context: multiprocessing.context.BaseContext,
    lost: list[dict],
    deaths: list[WorkerDeath],
) -> Generator[tuple[dict, Row], None, int]:
    """One pool's life: runs taken from the end of `todo` until it is empty or the pool
    breaks; the runs a broken pool lost are appended to `lost`, its dead workers to
    `deaths`. Returns the number of runs finished."""
    pool = ProcessPoolExecutor(
        max_workers=workers,
        mp_context=context,
        initializer=pool_worker_init,
        initargs=(os.getpid(),),
    )
    depth = workers * (1 + QUEUE_PER_WORKER) if workers > 1 else 1
    inflight: dict[Future, dict] = {}
    processes: dict = {}  # pid -> Process, as last seen before the pool broke
    broken = False
    finished = 0
    try:
        while (todo and not broken) or inflight:
            if not broken:
                broken = not _fill(pool, todo, inflight, depth, run)
                processes.update(getattr(pool, "_processes", None) or {})
            if not inflight:
                break
            done, _ = wait(inflight, return_when=FIRST_COMPLETED)
            for future in done:
                scenario = inflight.pop(future)
                try:
                    row = future.result()
                except BrokenProcessPool:
                    broken = True
                    lost.append(scenario)
                    continue
                except Exception as err:  # noqa: BLE001 - e.g. a row that cannot be pickled
                    row = stamp(error_row(scenario, err, math.nan))
                finished += 1
                yield scenario, row
    except BaseException:
        _kill_pool(pool)
        raise
    pool.shutdown(wait=True, cancel_futures=True)
    if broken:
        deaths.extend(_dead_workers(processes))
    return finished
