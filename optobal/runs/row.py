"""The summary every run returns, and the flat result row made of it.

Every robot's run returns a nested summary (`run_summary`): ``robot``, ``controller``,
``scenario`` (the full flat scenario), ``outcome``, ``reason``, ``metrics`` (floats),
``wall_time_s``, ``sim_time_s`` and further scalars or mappings. `flatten_summary` turns it
into one row of the results store; `error_row` is the row of a run that raised.

Row schema (one row per run, every value a plain str / float / int / bool / None):

- ``robot``, ``controller``, ``scenario_hash`` (16 hex digits, `scenario_hash`),
  ``scenario_json`` (the full scenario, sorted-key JSON), ``scenario.<field>`` per field;
- ``outcome`` in `OUTCOMES`, ``reason`` (for ``error``: ``"<ExceptionType>: message"``),
  ``traceback`` (``error`` only);
- ``metric.<name>`` (float, NaN when undefined; null in ``error`` rows), ``info.<name>``
  for anything else a run reports (e.g. ``info.release_time_s``; nested mappings as
  ``info.<name>.<key>``, lists as a JSON string);
- ``wall_time_s``, ``sim_time_s``, ``finished_at_utc`` (ISO 8601), ``host``;
- ``version.optobal``, ``version.mujoco``, ``version.numpy``, ``version.python``.

`VOLATILE_COLUMNS` (and any column with "wall" in its name, `is_volatile`) differ
between two executions of the same run; everything else is deterministic (same
scenario and seed -> same row, DESIGN.md "Conventions").
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import platform
import socket
import traceback
from collections.abc import Mapping
from functools import lru_cache
from importlib.metadata import PackageNotFoundError, version
from typing import Any

from optobal.runs.identity import ScenarioIdentity, scenario_hash

Row = dict[str, Any]

#: Every outcome a row can have: the run's own verdict, or ``error`` when it raised.
OUTCOMES = ("survived", "fell", "diverged", "error")
#: Columns that differ between two executions of the same scenario. By convention any
#: other column measured by the wall clock has "wall" in its name (e.g.
#: ``metric.compute_wall_ms_per_step``) and is volatile too (`is_volatile`).
VOLATILE_COLUMNS = ("wall_time_s", "finished_at_utc", "host")


def is_volatile(column: str) -> bool:
    """True for columns that may differ between two executions of the same run."""
    return column in VOLATILE_COLUMNS or "wall" in column


@lru_cache(maxsize=1)
def versions() -> dict[str, str]:
    """Versions of the software that produced a row (of this worker, not the driver)."""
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


def stamp(row: Row) -> Row:
    """Add when, where and with which software versions the row was made."""
    row["finished_at_utc"] = _dt.datetime.now(_dt.UTC).isoformat(timespec="milliseconds")
    row["host"] = socket.gethostname()
    for name, value in versions().items():
        row[f"version.{name}"] = value
    return row


def run_summary(
    robot: str,
    controller: str,
    config: ScenarioIdentity,
    outcome: str,
    reason: str,
    metrics: Mapping[str, float],
    wall_time_s: float,
    sim_time_s: float,
    **extra: Any,
) -> dict[str, Any]:
    """The nested summary every robot's run returns (the row shape of
    `optobal.experiments.jobs`): identity, outcome, float metrics, times, extras."""
    return {
        "robot": robot,
        "controller": controller,
        "scenario": config.to_dict(),
        "scenario_hash": config.hash(),
        "outcome": str(outcome),
        "reason": reason,
        "metrics": {k: float(v) for k, v in metrics.items()},
        "wall_time_s": float(wall_time_s),
        "sim_time_s": float(sim_time_s),
        **extra,
    }


def summary_of(result: Any, config: ScenarioIdentity | None = None, **extra: Any) -> dict[str, Any]:
    """`run_summary` of a robot's result object: its scenario (``result.config``, or
    `config`) names the robot and the controller; ``outcome``, ``reason``, ``metrics``,
    ``wall_time_s`` and ``sim_time_s`` are read from the result."""
    config = result.config if config is None else config
    return run_summary(
        config.robot,  # type: ignore[attr-defined]
        config.controller,  # type: ignore[attr-defined]
        config,
        result.outcome,
        result.reason,
        result.metrics,
        result.wall_time_s,
        result.sim_time_s,
        **extra,
    )
