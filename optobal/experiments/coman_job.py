"""The humanoid's job: its scenario, its run, its controllers and its commands.

Registered under the ``optobal.jobs`` entry point ``coman`` (pyproject.toml). A ``level``
without a ``drop_height_m`` sets the drop height from `LEVELS_BY_READING`.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from optobal.errors import ConfigError
from optobal.experiments.calibration import TresTable
from optobal.experiments.coman_cli import add_commands
from optobal.experiments.controllers import CONTROLLERS, NEEDS_CAMERA, NEEDS_ESTIMATES
from optobal.experiments.preflight import check_scenes
from optobal.experiments.runner import run_impact
from optobal.experiments.scenario import DEFAULT_LEVEL, LEVELS, Scenario, level_drop_height
from optobal.robots import coman
from optobal.runs.job import CrossRobot, Job
from optobal.runs.output import RERUN_DIR_ENV, RERUN_IMAGES_EVERY
from optobal.sim.gl import select_backend


def coman_scenario(partial: dict) -> dict:
    """Full validated scenario dict of the humanoid; without a level or a drop height,
    the `DEFAULT_LEVEL` (as the ``impact`` command)."""
    d = dict(partial)
    d.setdefault("robot", "coman")
    if d.get("drop_height_m") is None:
        if d.get("level") is None:
            d["level"] = DEFAULT_LEVEL
        d["drop_height_m"] = level_drop_height(str(d["level"]), str(d.get("reading", "A")))
    if d.get("controller") is None:
        raise ConfigError("controller: required for robot 'coman'")
    return Scenario.from_dict(d, coerce=True).to_dict()


def coman_prepare(scenarios: Sequence[dict]) -> None:
    """Choose the headless GL backend once (probed in subprocesses, exported in
    ``MUJOCO_GL`` for the workers) when a run renders; fails before any run if none works,
    or if a scene holds a non-finite value or too large a time step (`check_scenes`).
    No GL context is created here: each worker creates its own. Calibrates t_res for the
    lean directions the vision/oracle runs need (no GL: calibration is blind)."""
    check_scenes([Scenario(**s) for s in scenarios])
    if any(s.get("controller") in NEEDS_CAMERA for s in scenarios):
        select_backend()
    wanted = {
        (s.get("scene"), Scenario.from_dict(s).robot_stance, float(s.get("azimuth_deg", 0.0)))
        for s in scenarios
        if s.get("controller") in NEEDS_ESTIMATES
    }
    for scene, stance, azimuth in sorted(wanted, key=str):  # once here, not in every worker
        TresTable(scene or coman.SCENE_PENDULUM_XML, stance=stance).entry(azimuth)


def coman_run(scenario: dict) -> dict:
    """`run_impact(Scenario(**scenario)).summary()`; with ``$OPTOBAL_RERUN_DIR`` set (the
    sweep's ``--rerun-dir``) also a Rerun recording ``<scenario hash>.rrd`` there."""
    s = Scenario(**scenario)
    recorder = None
    rerun_dir = os.environ.get(RERUN_DIR_ENV)
    if rerun_dir:
        from optobal.viz.rerun_run import RunRecorder  # optional: rerun-sdk

        recorder = RunRecorder(Path(rerun_dir) / f"{s.hash()}.rrd", images_every=RERUN_IMAGES_EVERY)
    return run_impact(s, recorder=recorder).summary()


JOB = Job(
    robot="coman",
    config=Scenario,
    run=coman_run,
    controllers=CONTROLLERS,
    headline_metric="peak_cop_excursion",
    complete=coman_scenario,
    prepare=coman_prepare,
    add_commands=add_commands,
    about="COMAN-like compliant humanoid, paper 003's optical impedance balancing",
    levels=LEVELS,
    # paper 003's own comparison: the scheme with vision, blind balancing and fixed-high
    # gains (Fig. 6-8), each where the paper stands it (stance "paper"), the paper's
    # scenario otherwise (its defaults: release jitter, 3.5 s, release at 0.5 s)
    cross_robot=CrossRobot(
        blind="blind",
        vision="vision",
        baseline="fixed-high",
        robot_xml=str(coman.ROBOT_XML),
        standing_key=coman.STANCE_KEYS["zero"],
        floor_xml=None,
        camera=coman.CAMERA,
    ),
)
