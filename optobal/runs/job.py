"""A robot's job: how its runs are described and executed, registered by its package.

Each robot package exposes one `Job` as ``JOB`` in its ``job`` module and names it under
the ``optobal.jobs`` entry-point group in pyproject.toml; `optobal.experiments.jobs`
discovers them there. Every attribute is a module-level function or class, so a job
pickles by reference into sweep workers.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

from optobal.errors import ConfigError
from optobal.runs.identity import ScenarioIdentity

#: A parser hook: registers the robot's own commands on ``run_experiment``'s subparsers.
AddCommands = Callable[[argparse._SubParsersAction], None]


@dataclass(frozen=True)
class Job:
    """How one robot's runs are described and executed.

    robot: registry name (the ``robot`` column).
    config: the scenario dataclass (a `ScenarioIdentity` embedding
        `optobal.runs.disturbance.Disturbance`); one field per scenario parameter.
    run: full flat scenario dict -> nested summary (`optobal.runs.row.run_summary`).
    controllers: controller name -> one line on what it is. A controller is one
        scenario axis: it never also sets another field (an ablation is its own name).
    headline_metric: the metric `compare` plots and `report` box-plots by default.
    complete: partial flat scenario dict -> full, validated, typed one (default:
        `config.from_dict(partial, coerce=True).to_dict()`); raises ConfigError naming
        the parameter and the allowed values.
    prepare: optional; called in the sweep's process with the scenarios about to run,
        before any worker starts (e.g. choose the GL backend once, fail early). It must
        not create GL contexts or other state that workers would need.
    add_commands: optional; registers the robot's own ``run_experiment`` commands.
    about: one line on the robot and its paper (``run_experiment robots``).
    levels: named impact levels (name -> ball drop height [m]) the robot's scenario
        accepts as ``level`` (the sweep's ``--levels``); empty: none.
    """

    robot: str
    config: type[ScenarioIdentity]
    run: Callable[[dict], dict]
    controllers: Mapping[str, str]
    headline_metric: str
    complete: Callable[[dict], dict] | None = None
    prepare: Callable[[Sequence[dict]], None] | None = None
    add_commands: AddCommands | None = None
    about: str = ""
    levels: Mapping[str, float] = field(default_factory=dict)

    def parameters(self) -> tuple[str, ...]:
        """The scenario field names this job accepts."""
        return tuple(f.name for f in fields(self.config))  # type: ignore[arg-type]

    def scenario(self, partial: Mapping[str, Any]) -> dict:
        """The full, validated, typed scenario dict of a partial one."""
        d = dict(partial)
        if d.get("robot", self.robot) != self.robot:
            raise ConfigError(f"robot={d['robot']!r}: this job runs robot {self.robot!r}")
        controller = d.get("controller")
        if controller is not None and controller not in self.controllers:
            raise ConfigError(
                f"controller={controller!r}: allowed values for robot {self.robot!r} are "
                f"{', '.join(self.controllers)}"
            )
        if self.complete is not None:
            return self.complete(d)
        if "robot" not in self.parameters():
            d.pop("robot", None)
        full = self.config.from_dict(d, coerce=True).to_dict()
        return {**full, "robot": self.robot}

    def describe(self) -> dict[str, Any]:
        """What ``run_experiment robots --json`` prints for this robot."""
        return {
            "robot": self.robot,
            "about": self.about,
            "controllers": dict(self.controllers),
            "headline_metric": self.headline_metric,
            "levels": dict(self.levels),
            "disturbances": list(getattr(self.config, "DISTURBANCES", ())),
            "parameters": self.config.defaults(),
        }
