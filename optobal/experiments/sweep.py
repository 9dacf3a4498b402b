"""Sweeps: the Cartesian product of scenario parameters, run on every core or on Ray.

`expand_grid` turns axes (parameter -> values) and a repeat count into full scenario
dicts, validated by the robot's job before anything runs. `run_sweep` skips the runs
already in the results store (by scenario hash), runs the rest on a backend and appends
each row to the store the moment it arrives; rerunning the same sweep resumes it.

Backends (one task per run, never per frame; rows come back to this process, which is
the only writer of the store):

- ``local``: a spawn process pool (`optobal.experiments.local_pool`): one thread per
  worker, workers that die with the sweep; a worker that dies is named in the summary
  line, the runs it may have held are retried once, alone, and one that kills its worker
  again is recorded as ``error`` with the cause.
- ``ray``: the same on Ray (`optobal.experiments.ray_backend`): a local Ray with
  ``num_cpus = workers`` bound to 127.0.0.1, or the cluster at ``ray_address``; every
  node needs the same optobal installed.
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import math
import os
import sys
import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

from optobal.errors import ConfigError, OptobalError
from optobal.experiments.jobs import get_job
from optobal.experiments.local_pool import (
    RunFn,
    SweepError,
    WorkerDeath,
    run_local,
)
from optobal.experiments.ray_backend import import_ray, run_ray
from optobal.experiments.store import ResultStore
from optobal.runs.identity import scenario_hash
from optobal.runs.output import RERUN_DIR_ENV, RERUN_IMAGES_EVERY

__all__ = ["SweepError", "WorkerDeath", "expand_grid", "run_local", "run_ray", "run_sweep"]

BACKENDS = ("local", "ray")


# ---------------------------------------------------------------- the product


def expand_grid(
    robot: str,
    axes: Mapping[str, Sequence[Any]],
    repeats: int = 1,
    first_seed: int = 0,
) -> list[dict]:
    """Full scenario dicts of the Cartesian product of `axes` x seeds.

    axes: parameter name -> values (``controller`` among them); a parameter with a
        single value is simply fixed. Seeds are ``first_seed .. first_seed+repeats-1``
        unless ``seed`` is an axis itself (then `repeats` must be 1).
    Order: seed outermost, then the axes in the given order, so an interrupted sweep
    has every condition at its first seeds. Raises ConfigError for an unknown parameter
    or controller, an empty axis or a value the job rejects, before anything runs.
    """
    job = get_job(robot)
    allowed = tuple(job.parameters())
    for name in axes:
        if name not in allowed:
            raise ConfigError(
                f"unknown parameter {name!r} for robot {robot!r}: allowed parameters are "
                f"{', '.join(allowed)}"
            )
    if "controller" not in axes:
        raise ConfigError(
            f"controller: no controllers given; allowed values are {', '.join(job.controllers)}"
        )
    if not isinstance(repeats, int) or repeats < 1:
        raise ConfigError(
            f"repeats={repeats!r}: must be an integer >= 1 (the sweep would be empty)"
        )
    for name, values in axes.items():
        if len(values) == 0:
            raise ConfigError(
                f"{name}: empty list of values, so the product is empty (no runs); give at "
                "least one value"
            )
    if "level" in axes and "drop_height_m" in axes:
        raise ConfigError("level and drop_height_m: give one of them (a level sets the height)")
    names = list(axes)
    if "seed" in axes:
        if repeats != 1:
            raise ConfigError(f"repeats={repeats}: must be 1 when seed is a parameter axis")
        seeds: list[Any] = [None]
    else:
        seeds = list(range(first_seed, first_seed + repeats))
    out: list[dict] = []
    seen: set[str] = set()
    for seed in seeds:
        for combo in itertools.product(*(axes[n] for n in names)):
            partial = dict(zip(names, combo, strict=True))
            partial["robot"] = robot
            if seed is not None:
                partial["seed"] = seed
            scenario = job.scenario(partial)
            key = scenario_hash(scenario)
            if key not in seen:
                seen.add(key)
                out.append(scenario)
    return out


# ---------------------------------------------------------------- progress


def _clock(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "--:--"
    seconds = int(round(seconds))
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


class Progress:
    """A plain stderr progress bar: counts, failures, ETA. Quiet unless `stream` is a
    TTY; `close` always prints one summary line."""

    def __init__(
        self,
        total: int,
        skipped: int,
        stream: TextIO | None = None,
        enabled: bool | None = None,
        label: str = "sweep",
    ) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.total, self.skipped, self.label = total, skipped, label
        self.counts: Counter[str] = Counter()
        self.t0 = time.perf_counter()
        self._last_draw = 0.0

    @property
    def done(self) -> int:
        return sum(self.counts.values())

    def update(self, row: Mapping[str, Any]) -> None:
        self.counts[str(row.get("outcome", "?"))] += 1
        now = time.perf_counter()
        if self.enabled and (now - self._last_draw > 0.2 or self.done == self.total):
            self._last_draw = now
            self.stream.write("\r" + self.line(now) + "\x1b[K")
            self.stream.flush()

    def line(self, now: float | None = None) -> str:
        elapsed = (now or time.perf_counter()) - self.t0
        done = self.done
        eta = elapsed / done * (self.total - done) if done else math.inf
        width = 24
        filled = int(width * done / self.total) if self.total else width
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(self.counts.items()) if k != "error")
        return (
            f"{self.label} [{'#' * filled}{'.' * (width - filled)}] {done}/{self.total}"
            f" | {self.counts.get('error', 0)} error | {outcomes or '-'}"
            f" | {_clock(elapsed)} elapsed, ETA {_clock(eta)}"
        )

    def close(
        self, store: Path, status: str = "done", deaths: Sequence[WorkerDeath] = ()
    ) -> str:
        elapsed = time.perf_counter() - self.t0
        rate = self.done / elapsed * 60 if elapsed > 0 else 0.0
        counts = ", ".join(f"{k} {v}" for k, v in sorted(self.counts.items())) or "none"
        text = (
            f"{self.label} {status}: {self.done} of {self.total} new runs finished "
            f"({counts}), {self.skipped} already in the store; {_clock(elapsed)} wall, "
            f"{rate:.1f} runs/min -> {store}"
        )
        if deaths:
            text += (
                f"; {len(deaths)} worker process{'es' if len(deaths) > 1 else ''} died ("
                + "; ".join(d.describe() for d in deaths)
                + "): the runs in flight were retried once, alone"
            )
        if status != "done":
            text += " (rerun the same command to resume)"
        if self.enabled:
            self.stream.write("\r\x1b[K")
        print(text, file=self.stream, flush=True)
        return text


# ---------------------------------------------------------------- backends


# ---------------------------------------------------------------- the sweep


@dataclass
class SweepResult:
    """What one `run_sweep` call did."""

    store: Path
    total: int  # runs in the product
    skipped: int  # already in the store
    counts: dict[str, int] = field(default_factory=dict)  # outcome -> new runs
    wall_time_s: float = 0.0
    status: str = "done"
    summary_line: str = ""
    worker_deaths: list[WorkerDeath] = field(default_factory=list)

    @property
    def finished(self) -> int:
        return sum(self.counts.values())

    @property
    def ok(self) -> bool:
        """Done, and no new run ended as an ``error``."""
        return self.status == "done" and not self.counts.get("error")


def run_sweep(
    scenarios: Sequence[dict],
    out: Path | str,
    workers: int = 1,
    backend: str = "local",
    ray_address: str | None = None,
    run: RunFn | None = None,
    retry_errors: bool = False,
    progress: bool | None = None,
    stream: TextIO | None = None,
) -> SweepResult:
    """Run every scenario not yet in the store at `out`; append each row as it comes.

    scenarios: full scenario dicts (`expand_grid`), all of one robot unless `run` is
        given. run: the job function (default: the robot's registered job).
    retry_errors: run again the scenarios whose stored row is an ``error``.
    progress: draw the bar (default: when the stream is a TTY).
    Ctrl-C stops the workers and leaves the store readable; rerun to resume.
    """
    if backend not in BACKENDS:
        raise ConfigError(f"backend={backend!r}: allowed values are {', '.join(BACKENDS)}")
    if not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"workers={workers!r}: must be an integer >= 1")
    if not scenarios:
        raise ConfigError("scenarios: the product is empty (no runs); give at least one value")
    prepare = None
    if run is None:
        robots = sorted({str(s.get("robot", "")) for s in scenarios})
        if len(robots) != 1:
            raise ConfigError(f"robot: one robot per sweep, got {', '.join(robots)}")
        job = get_job(robots[0])
        run, prepare = job.run, job.prepare
    if backend == "ray":
        import_ray()  # fail before creating anything
    new = not Path(out).exists()
    store = ResultStore.create(out)
    try:
        return _run_in_store(
            store, scenarios, run, prepare, workers=workers, backend=backend,
            ray_address=ray_address, retry_errors=retry_errors, progress=progress, stream=stream,
        )
    except BaseException:
        if new:  # refused before its first run (a bad scene, no GL): no empty store left
            with contextlib.suppress(OSError):
                store.discard_if_empty()
        raise


def _run_in_store(
    store: ResultStore,
    scenarios: Sequence[dict],
    run: RunFn,
    prepare: Callable[[Sequence[dict]], None] | None,
    *,
    workers: int,
    backend: str,
    ray_address: str | None,
    retry_errors: bool,
    progress: bool | None,
    stream: TextIO | None,
) -> SweepResult:
    """`run_sweep` once the store exists: skip finished runs, prepare, run, append."""
    with store.writing():
        finished = store.finished()
        todo = []
        for scenario in scenarios:
            outcome = finished.get(scenario_hash(scenario))
            if outcome is None or (retry_errors and outcome == "error"):
                todo.append(scenario)
        bar = Progress(len(todo), len(scenarios) - len(todo), stream=stream, enabled=progress)
        result = SweepResult(store=store.root, total=len(scenarios), skipped=bar.skipped)
        status = "done"
        try:
            if todo and prepare is not None:
                prepare(todo)
            if todo:
                rows = (
                    run_ray(run, todo, workers, ray_address)
                    if backend == "ray"
                    else run_local(run, todo, workers, deaths=result.worker_deaths)
                )
                for _, row in rows:
                    store.append(row)
                    bar.update(row)
        except KeyboardInterrupt:
            status = "interrupted"
            raise
        except BaseException:
            status = "stopped by an error"
            raise
        finally:
            result.counts = dict(bar.counts)
            result.wall_time_s = time.perf_counter() - bar.t0
            result.status = status
            result.summary_line = bar.close(store.root, status, result.worker_deaths)
            with contextlib.suppress(OptobalError, OSError):
                store.compact()
    return result


# ---------------------------------------------------------------- command line


def _csv(option: str, text: str) -> list[str]:
    items = [item.strip() for item in text.split(",")]
    if any(not item for item in items):
        raise ConfigError(f"{option} {text!r}: expected a comma-separated list with no empty item")
    return items


def _floats(option: str, text: str) -> list[float]:
    values = []
    for item in _csv(option, text):
        try:
            value = float(item)
        except ValueError:
            raise ConfigError(f"{option}: {item!r} is not a number") from None
        if not math.isfinite(value):
            raise ConfigError(f"{option}: {item!r} is not a finite number")
        values.append(value)
    return values


def axes_from_args(args: argparse.Namespace) -> dict[str, list[Any]]:
    """Parameter axes of a `sweep` command line (see `add_parser`)."""
    axes: dict[str, list[Any]] = {"controller": _csv("--controllers", args.controllers)}
    if args.levels is not None and args.drop_heights is not None:
        raise ConfigError("--levels and --drop-heights: give one of them")
    if args.levels is not None:
        known = get_job(args.robot).levels
        if not known:
            raise ConfigError(
                f"--levels: robot {args.robot!r} has no named impact levels; give "
                "--drop-heights instead"
            )
        levels = list(known) if args.levels.strip() == "all" else _csv("--levels", args.levels)
        for level in levels:
            if level not in known:
                raise ConfigError(
                    f"--levels: {level!r} is not a level; allowed values are all, "
                    f"{', '.join(known)}"
                )
        axes["level"] = levels
    if args.drop_heights is not None:
        axes["drop_height_m"] = _floats("--drop-heights", args.drop_heights)
    if args.ball_mass is not None:
        axes["ball_mass_kg"] = _floats("--ball-mass", args.ball_mass)
    if args.azimuth is not None:
        axes["azimuth_deg"] = _floats("--azimuth", args.azimuth)
    if args.duration is not None:
        axes["duration_s"] = [args.duration]
    for spec in args.param or []:
        name, sep, values = spec.partition("=")
        if not sep or not name.strip():
            raise ConfigError(f"--param {spec!r}: expected NAME=VALUE[,VALUE...]")
        if name.strip() in axes:
            raise ConfigError(f"--param {spec!r}: {name.strip()} is already set by an option")
        axes[name.strip()] = _csv(f"--param {name.strip()}", values)
    return axes


def cmd_sweep(args: argparse.Namespace) -> int:
    axes = axes_from_args(args)
    scenarios = expand_grid(args.robot, axes, repeats=args.repeats, first_seed=args.first_seed)
    if args.backend != "ray" and args.ray_address:
        raise ConfigError("--ray-address: only with --backend ray")
    if args.dry_run:
        done = {}
        with contextlib.suppress(OptobalError):
            done = ResultStore(args.out).finished()
        todo = sum(scenario_hash(s) not in done for s in scenarios)
        print(f"sweep: {len(scenarios)} runs, {todo} not yet in {args.out}")
        return 0
    previous = os.environ.get(RERUN_DIR_ENV)
    if getattr(args, "rerun_dir", None):
        # read by the humanoid's job in each worker (spawned workers inherit the environment);
        # not part of any scenario, so the hashes (and resuming) are unaffected
        rerun_dir = Path(args.rerun_dir)
        try:
            rerun_dir.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise ConfigError(
                f"--rerun-dir {rerun_dir}: cannot create it ({err.strerror})"
            ) from err
        os.environ[RERUN_DIR_ENV] = str(rerun_dir.resolve())
    try:
        result = run_sweep(
            scenarios,
            args.out,
            workers=args.workers,
            backend=args.backend,
            ray_address=args.ray_address,
            retry_errors=args.retry_errors,
        )
    finally:
        if previous is None:
            os.environ.pop(RERUN_DIR_ENV, None)
        else:
            os.environ[RERUN_DIR_ENV] = previous
    return 0 if result.ok else 1


def _workers(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--workers must be an integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"--workers must be >= 1, got {value}")
    return value


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the `sweep` subcommand."""
    p = sub.add_parser(
        "sweep",
        help="run the Cartesian product of scenarios into a results store (resumable)",
        description="Run every combination of the given values x seeds. Rows go to "
        "DIR (Parquet, one row per run); rerunning the same command skips finished runs.",
    )
    p.add_argument("--controllers", required=True, metavar="A,B", help="controllers to run")
    p.add_argument("--levels", metavar="all|L1,L2", help="impact levels (all, or names)")
    p.add_argument("--drop-heights", metavar="M1,M2", help="drop heights [m] instead of levels")
    p.add_argument("--repeats", type=int, default=1, metavar="N", help="seeds 0..N-1 (default 1)")
    p.add_argument("--first-seed", type=int, default=0, metavar="S", help="first seed (default 0)")
    p.add_argument("--ball-mass", metavar="KG1,KG2", help="ball masses [kg]")
    p.add_argument("--azimuth", metavar="DEG1,DEG2", help="approach azimuths [deg]")
    p.add_argument("--duration", type=float, metavar="S", help="simulated time per run [s]")
    p.add_argument("--robot", default="coman", help="robot (default coman)")
    p.add_argument(
        "--param",
        action="append",
        metavar="NAME=V1,V2",
        help="any other scenario parameter and its values (repeatable)",
    )
    p.add_argument(
        "--workers",
        type=_workers,
        default=os.cpu_count() or 1,
        metavar="N",
        help="parallel runs (default: all cores)",
    )
    p.add_argument("--backend", choices=BACKENDS, default="local")
    p.add_argument("--ray-address", metavar="ADDR", help="Ray cluster to join (--backend ray)")
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="results store")
    p.add_argument("--retry-errors", action="store_true", help="run 'error' rows again")
    p.add_argument(
        "--rerun-dir",
        type=Path,
        metavar="DIR",
        help="write one Rerun recording per run into DIR (<scenario hash>.rrd; "
        f"camera images every {RERUN_IMAGES_EVERY}th frame)",
    )
    p.add_argument("--dry-run", action="store_true", help="print the run count and exit")
    p.set_defaults(func=cmd_sweep)
    return p
