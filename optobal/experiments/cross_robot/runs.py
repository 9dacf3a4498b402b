"""The cross-robot runs: every robot x role x severity x seed, in one results store.

`protocol_scenario` writes the full scenario of one run (the robot's `CrossRobot.scenario`,
the protocol ball of the severity, the role's controller, the seed); `run_levels` runs
paper 003's five levels and `bisect` the largest survivable severity of each robot and
role, both through `optobal.experiments.sweep.run_sweep`, so the store resumes, and
`run_experiment report` and `compare --a vision --b blind` read it like any sweep's.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from optobal.errors import ConfigError
from optobal.experiments.jobs import get_job, jobs
from optobal.experiments.sweep import SweepResult, run_sweep
from optobal.runs.identity import scenario_hash
from optobal.runs.job import CrossRobot, Job
from optobal.sim.robot_size import RobotSize, measure_size

from .protocol import ball_for, level_severities, max_severity, severity

#: The roles of every robot, in the document's order.
ROLES = ("blind", "vision", "baseline")
#: Seeds of the bisection: apart from the level runs' (0 .. seeds-1).
BISECTION_FIRST_SEED = 100


def cross_robots() -> dict[str, CrossRobot]:
    """robot -> its `CrossRobot`, for every registered job that has one."""
    return {name: job.cross_robot for name, job in jobs().items() if job.cross_robot is not None}


def size_of(robot: str) -> RobotSize:
    cross = _cross(robot)
    return measure_size(cross.robot_xml, cross.standing_key)


def _cross(robot: str) -> CrossRobot:
    cross = get_job(robot).cross_robot
    if cross is None:
        raise ConfigError(f"robot={robot!r}: not part of the cross-robot comparison")
    return cross


def protocol_scenario(robot: str, role: str, s: float, seed: int) -> dict:
    """The full scenario of `robot`'s `role` controller at severity `s`, seed `seed`."""
    if role not in ROLES:
        raise ConfigError(f"role={role!r}: allowed values are {', '.join(ROLES)}")
    job = get_job(robot)
    cross = _cross(robot)
    partial = {
        **cross.fields(),
        **ball_for(size_of(robot), s).fields(),
        "robot": robot,
        "controller": cross.controllers()[role],
        "seed": seed,
    }
    return job.scenario(partial)


def severity_of(row: Mapping) -> float:
    """The severity of a stored row (its robot, ball mass and drop height)."""
    robot = str(row["robot"])
    return severity(
        float(row["scenario.ball_mass_kg"]), float(row["scenario.drop_height_m"]), size_of(robot)
    )


def role_of(row: Mapping) -> str | None:
    """The role of a stored row's controller for its robot (None: not a protocol role)."""
    cross = get_job(str(row["robot"])).cross_robot
    if cross is None:
        return None
    for role, name in cross.controllers().items():
        if name == row["controller"]:
            return role
    return None


def run_any(scenario: dict) -> dict:
    """One run of any robot: its job's run (module level: pickles into workers)."""
    return get_job(str(scenario["robot"])).run(scenario)


def _prepare(scenarios: Sequence[dict]) -> None:
    """Each robot's `Job.prepare` with its own scenarios, before any worker starts."""
    by_robot: dict[str, list[dict]] = {}
    for s in scenarios:
        by_robot.setdefault(str(s["robot"]), []).append(s)
    for robot, mine in by_robot.items():
        job: Job = get_job(robot)
        if job.prepare is not None:
            job.prepare(mine)


def run_scenarios(
    scenarios: Sequence[dict], out: Path, workers: int, stream=None
) -> SweepResult:
    """`run_sweep` over robots: prepared per robot, each run by its robot's job."""
    _prepare(scenarios)
    # the bar also when stderr is a log file: the comparison runs for tens of minutes
    return run_sweep(scenarios, out, workers=workers, run=run_any, stream=stream, progress=True)


def level_scenarios(robots: Iterable[str], seeds: int) -> list[dict]:
    """Paper 003's five levels (as severities) x roles x seeds for `robots`."""
    levels = level_severities()
    return [
        protocol_scenario(robot, role, s, seed)
        for seed in range(seeds)
        for robot in robots
        for role in ROLES
        for s in levels.values()
    ]


@dataclass
class Bracket:
    """[survived, fell] of one robot and role: the bisection's state."""

    low: float
    high: float

    @property
    def middle(self) -> float:
        return 0.5 * (self.low + self.high)


def initial_bracket(survived_at: Mapping[float, bool]) -> Bracket:
    """From the level runs (severity -> survived by majority): between the largest level
    survived below the first one fallen and that one; all survived: up to the protocol's
    largest severity; none: from 0."""
    low, high = 0.0, max_severity()
    for s in sorted(survived_at):
        if survived_at[s]:
            low = s
        else:
            high = s
            break
    return Bracket(low, high)


def bisect(
    brackets: dict[tuple[str, str], Bracket],
    steps: int,
    seeds: int,
    execute: Callable[[list[dict]], list[Mapping]],
) -> None:
    """`steps` halvings of every bracket, each by the majority of `seeds` seeds at its
    middle; `execute` runs a list of scenarios and returns their rows."""
    for _ in range(steps):
        todo = {
            key: [
                protocol_scenario(key[0], key[1], b.middle, BISECTION_FIRST_SEED + k)
                for k in range(seeds)
            ]
            for key, b in brackets.items()
        }
        rows = execute([s for scenarios in todo.values() for s in scenarios])
        outcome = {(r["robot"], r["scenario_hash"]): r["outcome"] for r in rows}
        for key, scenarios in todo.items():
            survived = sum(
                outcome.get((key[0], scenario_hash(s))) == "survived" for s in scenarios
            )
            b = brackets[key]
            if 2 * survived > len(scenarios):
                b.low = b.middle
            else:
                b.high = b.middle
