"""Jobs: one run from a flat scenario dict to one flat result row, per robot.

A *job* is what a sweep worker executes. Each robot registers one `Job` under its name:
``scenario(d)`` validates a partial flat scenario dict and returns the full one (every
field, defaults filled, values coerced to their types), and ``run(d)`` simulates that
full scenario and returns its summary. `execute` wraps ``run`` for the workers: it never
raises, turns the summary into a flat row (`flatten_summary`) and records a run that
raised as outcome ``error`` with its message.

Row schema (one row per run, every value a plain str / float / int / bool / None):

- ``robot``, ``controller``, ``scenario_hash`` (16 hex digits, `scenario_hash`),
  ``scenario_json`` (the full scenario, sorted-key JSON), ``scenario.<field>`` per field;
- ``outcome`` in `OUTCOMES`, ``reason`` (for ``error``: ``"<ExceptionType>: message"``),
  ``traceback`` (``error`` only);
- ``metric.<name>`` (float, NaN when undefined; null in ``error`` rows), ``info.<name>``
  for anything else a job reports (e.g. ``info.release_time_s``; nested mappings as
  ``info.<name>.<key>``, lists as a JSON string);
- ``wall_time_s``, ``sim_time_s``, ``finished_at_utc`` (ISO 8601), ``host``;
- ``version.optobal``, ``version.mujoco``, ``version.numpy``, ``version.python``.

`VOLATILE_COLUMNS` (and any column with "wall" in its name, `is_volatile`) differ
between two executions of the same run; everything else is deterministic (same
scenario and seed -> same row, DESIGN.md "Conventions").

Other robots (quadrupeds, bipeds) register their own job with `register_job`; their
``run`` returns the same nested summary shape as `RunResult.summary`: ``scenario``,
``outcome``, ``reason``, ``metrics`` and optionally ``wall_time_s``, ``sim_time_s`` and
further scalars.

Worker processes pin OpenCV and BLAS/OpenMP threads to one (`THREAD_ENV`,
`init_worker`): N workers on N cores, never N x N threads. GL contexts are created by
the runs themselves, i.e. inside the workers, never in the sweep's parent process.
"""

from __future__ import annotations

import dataclasses
import datetime as _dt
import json
import math
import os
import platform
import socket
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from optobal.errors import ConfigError
from optobal.experiments.identity import scenario_hash

#: Every outcome a row can have: the run's own verdict, or ``error`` when it raised.
OUTCOMES = ("survived", "fell", "diverged", "error")
#: Columns that differ between two executions of the same scenario. By convention any
#: other column measured by the wall clock has "wall" in its name (e.g.
#: ``metric.compute_wall_ms_per_step``) and is volatile too (`is_volatile`).
VOLATILE_COLUMNS = ("wall_time_s", "finished_at_utc", "host")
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

Row = dict[str, Any]


@dataclass(frozen=True)
class Job:
    """How one robot's runs are described and executed.

    robot: registry name (the ``robot`` column).
    run: full flat scenario dict -> nested summary (see the module docstring).
    scenario: partial flat scenario dict -> full, validated, typed one; raises
        ConfigError naming the parameter and the allowed values.
    parameters: the scenario field names this job accepts (called: it may import).
    controllers: the controller names this job accepts (called, so late registrations
        are seen).
    prepare: optional; called in the sweep's process with the scenarios about to run,
        before any worker starts (e.g. choose the GL backend once, fail early). It must
        not create GL contexts or other state that workers would need.
    """

    robot: str
    run: Callable[[dict], dict]
    scenario: Callable[[dict], dict]
    parameters: Callable[[], Sequence[str]]
    controllers: Callable[[], Sequence[str]]
    prepare: Callable[[Sequence[dict]], None] | None = None

    def __call__(self, scenario: dict) -> Row:
        """Run one scenario (partial dicts are completed first) and return its flat row."""
        return execute(self.run, self.scenario(scenario))


JOBS: dict[str, Job] = {}


def register_job(job: Job) -> Job:
    """Add (or replace) the job of `job.robot`."""
    JOBS[job.robot] = job
    return job


def get_job(robot: str) -> Job:
    try:
        return JOBS[robot]
    except KeyError:
        raise ConfigError(f"robot={robot!r}: allowed values are {', '.join(JOBS)}") from None


def is_volatile(column: str) -> bool:
    """True for columns that may differ between two executions of the same run."""
    return column in VOLATILE_COLUMNS or "wall" in column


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
    try:
        import cv2

        cv2.setNumThreads(1)
    except ImportError:  # pragma: no cover - opencv is a dependency
        pass


@lru_cache(maxsize=1)
def versions() -> dict[str, str]:
    """Versions of the software that produced a row (of this worker, not the driver)."""
    from importlib.metadata import PackageNotFoundError, version

    out: dict[str, str] = {"python": platform.python_version()}
    for name, dist in (("optobal", "optobal"), ("mujoco", "mujoco"), ("numpy", "numpy")):
        try:
            out[name] = version(dist)
        except PackageNotFoundError:
            out[name] = "unknown"
    return out


def _scalar(value: Any) -> Any:
    """A plain, Parquet-friendly scalar: numpy scalars unwrapped, others kept or str()."""
    if value is None or isinstance(value, str | bool | int | float):
        return value
    item = getattr(value, "item", None)
    if callable(item):
        value = item()
        if isinstance(value, str | bool | int | float):
            return value
    return str(value)


def flatten_summary(summary: Mapping[str, Any], scenario: Mapping[str, Any]) -> Row:
    """The flat row of one run from its nested summary (schema in the module docstring)."""
    outcome = str(summary.get("outcome", ""))
    if outcome not in OUTCOMES:
        raise ValueError(f"outcome={outcome!r}: allowed values are {', '.join(OUTCOMES)}")
    row: Row = _identity_columns(scenario)
    row["outcome"] = outcome
    row["reason"] = str(summary.get("reason", ""))
    for name, value in dict(summary.get("metrics") or {}).items():
        row[f"metric.{name}"] = float(value) if value is not None else math.nan
    for key in ("wall_time_s", "sim_time_s"):
        row[key] = float(summary.get(key, math.nan))
    skip = {"scenario", "scenario_hash", "outcome", "reason", "metrics", "wall_time_s"}
    skip.add("sim_time_s")
    for key, value in summary.items():
        if key not in skip:
            _put_info(row, f"info.{key}", value)
    return row


def _put_info(row: Row, name: str, value: Any) -> None:
    """Nested mappings become dotted columns; lists a JSON string; scalars stay."""
    if isinstance(value, Mapping):
        for key, sub in value.items():
            _put_info(row, f"{name}.{key}", sub)
    elif isinstance(value, list | tuple):
        row[name] = json.dumps([_scalar(v) for v in value])
    else:
        row[name] = _scalar(value)


def _identity_columns(scenario: Mapping[str, Any]) -> Row:
    row: Row = {
        "robot": str(scenario.get("robot", "")),
        "controller": str(scenario.get("controller", "")),
        "scenario_hash": scenario_hash(scenario),
        "scenario_json": json.dumps(dict(scenario), sort_keys=True, separators=(",", ":")),
    }
    for key, value in scenario.items():
        row[f"scenario.{key}"] = _scalar(value)
    return row


def error_row(scenario: Mapping[str, Any], err: BaseException, wall_time_s: float) -> Row:
    """The row of a run that raised: outcome ``error``, its message and traceback."""
    row = _identity_columns(scenario)
    row["outcome"] = "error"
    row["reason"] = f"{type(err).__name__}: {err}"
    row["traceback"] = "".join(traceback.format_exception(err))[-4000:]
    row["wall_time_s"] = float(wall_time_s)
    row["sim_time_s"] = math.nan
    return row


def _stamp(row: Row) -> Row:
    row["finished_at_utc"] = _dt.datetime.now(_dt.UTC).isoformat(timespec="milliseconds")
    row["host"] = socket.gethostname()
    for name, value in versions().items():
        row[f"version.{name}"] = value
    return row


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
    return _stamp(row)


# ---------------------------------------------------------------- the humanoid


def _coerce(name: str, value: Any, annotation: str) -> Any:
    """`value` (possibly a string from the command line) as the field's declared type."""
    kinds = {part.strip() for part in str(annotation).split("|")}
    if value is None or (isinstance(value, str) and value.lower() in ("none", "null")):
        if "None" in kinds:
            return None
        raise ConfigError(f"{name}=None: a value of type {annotation} is required")
    try:
        if "float" in kinds and not isinstance(value, bool):
            return float(value)
        if "int" in kinds and not isinstance(value, bool):
            number = float(value)
            if not number.is_integer():
                raise ValueError
            return int(number)
        if "str" in kinds:
            return str(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}={value!r}: expected a value of type {annotation}") from None
    return value


def coman_parameters() -> tuple[str, ...]:
    from optobal.experiments.scenario import Scenario

    return tuple(f.name for f in dataclasses.fields(Scenario))


def coman_controllers() -> tuple[str, ...]:
    from optobal.experiments.controllers import CONTROLLERS

    return tuple(CONTROLLERS)


def coman_scenario(partial: dict) -> dict:
    """Full validated scenario dict of the humanoid. A ``level`` without a
    ``drop_height_m`` sets the drop height from `LEVELS`."""
    from optobal.experiments.scenario import Scenario, level_drop_height

    allowed = coman_parameters()
    unknown = sorted(set(partial) - set(allowed))
    if unknown:
        raise ConfigError(
            f"unknown scenario parameter {unknown[0]!r} for robot 'coman': allowed "
            f"parameters are {', '.join(allowed)}"
        )
    d = dict(partial)
    d.setdefault("robot", "coman")
    if d.get("drop_height_m") is None and d.get("level") is not None:
        d["drop_height_m"] = level_drop_height(str(d["level"]), str(d.get("reading", "A")))
    for name in ("controller", "drop_height_m"):
        if d.get(name) is None:
            raise ConfigError(f"{name}: required for robot 'coman' (give a level or a drop height)")
    controllers = coman_controllers()
    if d["controller"] not in controllers:
        raise ConfigError(
            f"controller={d['controller']!r}: allowed values are {', '.join(controllers)}"
        )
    types = {f.name: f.type for f in dataclasses.fields(Scenario)}
    for name in list(d):
        annotation = types[name]
        if not isinstance(annotation, str):  # annotations evaluated: a class or a union
            annotation = getattr(annotation, "__name__", str(annotation))
        d[name] = _coerce(name, d[name], annotation)
    return Scenario(**d).to_dict()


def coman_prepare(scenarios: Sequence[dict]) -> None:
    """Choose the headless GL backend once (probed in subprocesses, exported in
    ``MUJOCO_GL`` for the workers) when a run renders; fails before any run if none works,
    or if a scene holds a non-finite value or too large a time step (`preflight`).
    No GL context is created here: each worker creates its own. Calibrates t_res for the
    lean directions the vision/oracle runs need (no GL: calibration is blind)."""
    from optobal.experiments.controllers import NEEDS_CAMERA, NEEDS_ESTIMATES
    from optobal.experiments.preflight import check_scenes  # mujoco: not in every worker
    from optobal.experiments.scenario import Scenario
    from optobal.robots import coman

    check_scenes([Scenario(**s) for s in scenarios])  # NaN in a scene, too large a step
    if any(s.get("controller") in NEEDS_CAMERA for s in scenarios):
        from optobal.sim.gl import select_backend

        select_backend()
    # t_res calibration once here, not concurrently in every worker (each direction once)
    wanted = {
        (s.get("scene"), Scenario.from_dict(s).robot_stance, float(s.get("azimuth_deg", 0.0)))
        for s in scenarios
        if s.get("controller") in NEEDS_ESTIMATES
    }
    if wanted:
        from optobal.experiments.calibration import TresTable

        for scene, stance, azimuth in sorted(wanted, key=str):
            TresTable(scene or coman.SCENE_PENDULUM_XML, stance=stance).entry(azimuth)


def coman_run(scenario: dict) -> dict:
    """`run_impact(Scenario(**scenario)).summary()`; with ``$OPTOBAL_RERUN_DIR`` set (the
    sweep's ``--rerun-dir``) also a Rerun recording ``<scenario hash>.rrd`` there."""
    from pathlib import Path

    from optobal.experiments.runner import run_impact
    from optobal.experiments.scenario import Scenario
    from optobal.experiments.sweep import RERUN_DIR_ENV, RERUN_IMAGES_EVERY

    s = Scenario(**scenario)
    recorder = None
    rerun_dir = os.environ.get(RERUN_DIR_ENV)
    if rerun_dir:
        from optobal.viz.rerun_run import RunRecorder

        recorder = RunRecorder(Path(rerun_dir) / f"{s.hash()}.rrd", images_every=RERUN_IMAGES_EVERY)
    return run_impact(s, recorder=recorder).summary()


register_job(
    Job(
        robot="coman",
        run=coman_run,
        scenario=coman_scenario,
        parameters=coman_parameters,
        controllers=coman_controllers,
        prepare=coman_prepare,
    )
)


# --- paper 000: the quadruped decoupling trot -------------------------------------------
#: Controller names of the quadruped job: the paper's method with and without region
#: intervention control (TrotConfig.ric).
QUADRUPED_DECOUPLING_CONTROLLERS = {"decoupling-ric": True, "decoupling": False}


def _trot_config(partial: dict):
    from optobal.controllers.quadruped_decoupling.trot import TrotConfig

    d = dict(partial)
    controller = d.pop("controller", "decoupling-ric")
    if controller not in QUADRUPED_DECOUPLING_CONTROLLERS:
        raise ConfigError(
            f"controller={controller!r}: allowed values are "
            f"{', '.join(QUADRUPED_DECOUPLING_CONTROLLERS)}"
        )
    d["ric"] = QUADRUPED_DECOUPLING_CONTROLLERS[controller]
    return controller, TrotConfig.from_dict(d)


def quadruped_decoupling_scenario(partial: dict) -> dict:
    controller, config = _trot_config(partial)
    return {"controller": controller, **config.to_dict()}


def quadruped_decoupling_run(scenario: dict) -> dict:
    from optobal.controllers.quadruped_decoupling.trot import run_trot

    controller, config = _trot_config(scenario)
    summary = run_trot(config).summary()
    summary["controller"] = controller
    return summary


def quadruped_decoupling_parameters() -> tuple[str, ...]:
    from optobal.controllers.quadruped_decoupling.trot import TrotConfig

    return ("controller",) + tuple(
        f.name for f in dataclasses.fields(TrotConfig) if f.name != "ric"
    )


register_job(
    Job(
        robot="quadruped_decoupling",
        run=quadruped_decoupling_run,
        scenario=quadruped_decoupling_scenario,
        parameters=quadruped_decoupling_parameters,
        controllers=lambda: tuple(QUADRUPED_DECOUPLING_CONTROLLERS),
    )
)


# --- comparison controllers that expose run_job / scenario_from_dict / CONTROLLERS --------
def module_job(robot: str, module: str, controller_field: str | None) -> Job:
    """A Job for a controller module with ``run_job(dict) -> summary``,
    ``scenario_from_dict(partial) -> full dict`` and ``CONTROLLERS`` (names). The sweep's
    ``controller`` value goes into the module's `controller_field` (None: the module's
    scenario has a ``controller`` field of its own)."""
    import importlib

    def mod():
        return importlib.import_module(module)

    def names() -> tuple[str, ...]:
        return tuple(mod().CONTROLLERS)

    def to_module(partial: dict) -> tuple[str | None, dict]:
        d = dict(partial)
        if d.get("robot", robot) != robot:
            raise ConfigError(f"robot={d['robot']!r}: this job runs robot {robot!r}")
        if "robot" not in mod().scenario_from_dict({}):
            d.pop("robot", None)
        controller = d.pop("controller", None) if controller_field else d.get("controller")
        if controller is not None and controller not in names():
            raise ConfigError(
                f"controller={controller!r}: allowed values for robot {robot!r} are "
                f"{', '.join(names())}"
            )
        if controller_field and controller is not None:
            d[controller_field] = controller
        return controller, d

    def scenario(partial: dict) -> dict:
        _, d = to_module(partial)
        full = mod().scenario_from_dict(d)
        controller = full[controller_field] if controller_field else full["controller"]
        return {**full, "robot": robot, "controller": controller}

    def run(full: dict) -> dict:
        _, d = to_module(full)
        summary = mod().run_job(d)
        summary["controller"] = d[controller_field] if controller_field else d["controller"]
        return summary

    def parameters() -> tuple[str, ...]:
        keys = [k for k in mod().scenario_from_dict({}) if k != controller_field]
        return ("controller", *[k for k in keys if k not in ("controller", "robot")])

    return Job(robot=robot, run=run, scenario=scenario, parameters=parameters, controllers=names)


register_job(
    module_job("quadruped_zmp3d", "optobal.controllers.quadruped_zmp3d.experiment", "method")
)
register_job(module_job("biped_efsm", "optobal.controllers.biped_efsm.walk", None))
register_job(
    module_job(
        "biped_force_distribution", "optobal.controllers.biped_force_distribution_stand", None
    )
)
