"""What the cross-robot document reports, computed from the rows of its store.

Nothing here runs a simulation: `summarise(rows, seeds, steps)` replays the bisection on
the stored rows (`runs.bisect` with a lookup instead of a run), so the document follows
from the store alone, and a store written by `scripts/reproduce_cross_robot.py` gives
the same document every time.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Mapping, Sequence
from typing import Any

from optobal.errors import ConfigError
from optobal.runs.identity import scenario_hash

from .protocol import ball_for, level_severities, proportions
from .runs import (
    ROLES,
    Bracket,
    bisect,
    cross_robots,
    initial_bracket,
    protocol_scenario,
    size_of,
)

Row = Mapping[str, Any]


def _median(values) -> float:
    xs = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    return statistics.median(xs) if xs else math.nan


def _lead_s(row: Row) -> float:
    """Trigger lead before the impact [s] (NaN without a trigger or an impact)."""
    impact, trigger = row.get("metric.impact_time_s"), row.get("metric.trigger_time_s")
    if impact is None or trigger is None:
        return math.nan
    return float(impact) - float(trigger)


def _cell(rows: Sequence[Row]) -> dict[str, Any]:
    leads = [_lead_s(r) for r in rows]
    return {
        "runs": len(rows),
        "survived": sum(r["outcome"] == "survived" for r in rows),
        "errors": sum(r["outcome"] == "error" for r in rows),
        "triggered": sum(math.isfinite(x) for x in leads),
        "lead_s": _median(leads),
    }


def _rows_of(by_hash: Mapping[str, Row], scenarios: Sequence[dict]) -> list[Row]:
    missing = [s for s in scenarios if scenario_hash(s) not in by_hash]
    if missing:
        s = missing[0]
        raise ConfigError(
            f"the store lacks {len(missing)} run(s) of the protocol, e.g. {s['robot']} "
            f"{s['controller']} seed {s['seed']}: run scripts/reproduce_cross_robot.py "
            "again to complete it"
        )
    return [by_hash[scenario_hash(s)] for s in scenarios]


def level_cells(
    robot: str, by_hash: Mapping[str, Row], seeds: int
) -> tuple[dict[str, dict[str, dict]], dict[tuple[str, str], Bracket]]:
    """role -> level -> cell of `robot`'s level runs, and the bisection's first brackets
    (`initial_bracket` on the majority of seeds at each level)."""
    levels = level_severities()
    table: dict[str, dict[str, dict]] = {}
    brackets: dict[tuple[str, str], Bracket] = {}
    for role in ROLES:
        cells = {}
        for name, s in levels.items():
            scenarios = [protocol_scenario(robot, role, s, k) for k in range(seeds)]
            cells[name] = _cell(_rows_of(by_hash, scenarios))
        table[role] = cells
        majority = {levels[n]: 2 * c["survived"] > c["runs"] for n, c in cells.items()}
        brackets[(robot, role)] = initial_bracket(majority)
    return table, brackets


def robot_summary(robot: str, by_hash: Mapping[str, Row], seeds: int, steps: int) -> dict:
    """Levels, bisection and ratio of one robot from the stored rows."""
    cross = cross_robots()[robot]
    size = size_of(robot)
    levels = level_severities()
    table, brackets = level_cells(robot, by_hash, seeds)

    def lookup(scenarios: list[dict]) -> list[Row]:
        return _rows_of(by_hash, scenarios)

    bisect(brackets, steps, seeds, lookup)
    largest = {role: brackets[(robot, role)].low for role in ROLES}
    blind = largest["blind"]
    return {
        "controllers": cross.controllers(),
        "mass_kg": size.mass_kg,
        "com_height_m": size.com_height_m,
        "balls": {name: ball_for(size, s).fields() for name, s in levels.items()},
        "levels": table,
        "largest": largest,
        "brackets": {role: (b.low, b.high) for (_, role), b in brackets.items()},
        "ratio": largest["vision"] / blind if blind > 0 else math.inf,
    }


def summarise(rows: Sequence[Row], robots: Sequence[str], seeds: int, steps: int) -> dict:
    """Everything the document shows (module docstring)."""
    by_hash = {str(r["scenario_hash"]): r for r in rows}
    p = proportions()
    return {
        "seeds": seeds,
        "steps": steps,
        "proportions": {
            "mass_ratio": p.mass_ratio,
            "rod_per_height": p.rod_per_height,
            "radius_per_height": p.radius_per_height,
        },
        "levels": level_severities(),
        "robots": {robot: robot_summary(robot, by_hash, seeds, steps) for robot in robots},
        "runs": len(rows),
        "errors": sum(r["outcome"] == "error" for r in rows),
        # every run's own wall time, summed (a resumed store was filled by several calls)
        "run_minutes": sum(float(r.get("wall_time_s") or 0.0) for r in rows) / 60.0,
    }
