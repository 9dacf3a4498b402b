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


#: The cross-robot protocol's fixed fields, the same for every robot: the ball pendulum,
#: swinging in from its release height with the hand's jitter, from ahead (where every
#: head camera looks).
PROTOCOL_FIELDS: Mapping[str, Any] = {
    "disturbance": "ball",
    "ball_release": "swing",
    "release_jitter": True,
    "azimuth_deg": 0.0,
}


@dataclass(frozen=True)
class CrossRobot:
    """A robot's part in the cross-robot comparison (docs/results_cross_robot.md).

    blind, vision, baseline: its controller names: the controller without the camera,
    the same with paper 003's perception trigger and the robot's own reaction, and the
    paper's own baseline. scenario: the robot's own fixed fields of its runs (its task,
    duration, onset); `fields` adds the protocol's, and the protocol sets the ball.
    robot_xml, standing_key: the robot alone and its standing keyframe, where the
    protocol measures its mass and CoM height. floor_xml: the robot on a flat floor
    without a pendulum (None: the scene holds one already). camera: its head RGB-D camera.
    """

    blind: str
    vision: str
    baseline: str
    robot_xml: str
    standing_key: str
    floor_xml: str | None
    camera: str
    scenario: Mapping[str, Any] = field(default_factory=dict)

    def fields(self) -> dict[str, Any]:
        """The fixed fields of its protocol runs: its own, then `PROTOCOL_FIELDS`."""
        return {**self.scenario, **PROTOCOL_FIELDS}

    def controllers(self) -> dict[str, str]:
        """role -> controller name, in the document's order."""
        return {"blind": self.blind, "vision": self.vision, "baseline": self.baseline}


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
    cross_robot: optional; its part in the cross-robot comparison (`CrossRobot`).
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
    cross_robot: CrossRobot | None = None

    def __post_init__(self) -> None:
        if self.cross_robot is not None:
            for role, name in self.cross_robot.controllers().items():
                if name not in self.controllers:
                    raise ConfigError(
                        f"cross_robot.{role}={name!r}: not a controller of robot {self.robot!r}"
                    )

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
