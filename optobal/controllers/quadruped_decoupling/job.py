"""The decoupling quadruped's job (paper 000): registered under the ``optobal.jobs``
entry point."""

from __future__ import annotations

from optobal.controllers.quadruped_decoupling.command import add_trot_parser
from optobal.controllers.quadruped_decoupling.trot import TrotConfig, run_trot
from optobal.errors import ConfigError
from optobal.runs.job import Job

#: Controller names: the paper's method with and without region intervention control.
CONTROLLERS = {"decoupling-ric": True, "decoupling": False}


def _config(partial: dict) -> tuple[str, TrotConfig]:
    d = {k: v for k, v in partial.items() if k != "robot"}
    controller = d.pop("controller", "decoupling-ric")
    if controller not in CONTROLLERS:
        raise ConfigError(f"controller={controller!r}: allowed values are {', '.join(CONTROLLERS)}")
    d["ric"] = CONTROLLERS[controller]
    return controller, TrotConfig.from_dict(d, coerce=True)


def complete(partial: dict) -> dict:
    controller, config = _config(partial)
    return {**config.to_dict(), "controller": controller}


def run(scenario: dict) -> dict:
    controller, config = _config(scenario)
    summary = run_trot(config).summary()
    summary["controller"] = controller
    return summary


JOB = Job(
    robot="quadruped_decoupling",
    config=TrotConfig,
    run=run,
    controllers={
        "decoupling-ric": "paper 000: decoupling + region intervention control",
        "decoupling": "paper 000 without region intervention control",
    },
    headline_metric="average_speed_m_s",
    complete=complete,
    add_commands=add_trot_parser,
    about="Spotmini-like quadruped, paper 000's GRF decoupling trot",
)
