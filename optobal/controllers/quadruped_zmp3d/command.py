"""``run_experiment trot --robot quadruped_zmp3d``: this robot's part of the shared
``trot`` command (`optobal.runs.commands.shared_command`), registered by its job.

The shared options (``--controller --seed --disturbance --azimuth --onset --drop-height
--ball-mass --push-impulse --push-force --push-duration --out --force --json``) come from
`optobal.runs.commands`; this robot adds ``--terrain --steps --reduction
--body-feedback`` (defaults: `TrotConfig`'s). Writes result.json and trot.png (base path,
height over terrain, tumbling moments) to ``--out``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from optobal.errors import ConfigError
from optobal.runs.commands import (
    add_robot_handler,
    common_fields,
    shared_command,
    summary_block,
    write_run,
)
from optobal.runs.output import json_text
from optobal.viz.style import legend_outside, multi_panel_size, plt, save

from .experiment import TrotResult, run_experiment
from .moments import multibody_moments, point_mass_moments
from .paper_eval import table2, table2_markdown, write_figures
from .scenario import REDUCTIONS, ROBOT, TERRAIN_NAMES, TrotConfig, make_plan

TROT_HELP = "a quadruped trot (--robot quadruped_zmp3d: paper 002's 3D ZMP over uneven terrain)"
#: The metric the summary block shows first (the job's headline metric).
HEADLINE_METRIC = "peak_tumbling_moment_nm"
_DEFAULTS = TrotConfig.defaults()


def add_trot_options(p: argparse.ArgumentParser) -> None:
    """The options only this robot reads (the other robots ignore them); their defaults
    are `TrotConfig`'s."""
    g = p.add_argument_group(f"--robot {ROBOT} (paper 002)")
    g.add_argument("--terrain", choices=list(TERRAIN_NAMES), default=_DEFAULTS["terrain"],
                   help="terrain (default %(default)s)")  # fmt: skip
    g.add_argument("--steps", type=int, default=_DEFAULTS["n_steps"], metavar="N",
                   help="trot steps (default %(default)s)")  # fmt: skip
    g.add_argument("--reduction", choices=list(REDUCTIONS), default=_DEFAULTS["reduction"],
                   help="Table 2 tumbling-moment reduction (default %(default)s)")  # fmt: skip
    g.add_argument("--body-feedback", type=float, default=_DEFAULTS["body_feedback_gain"],
                   metavar="GAIN", help="beyond the paper: body-height feedback gain in "
                   "[0, 1] (default %(default)s)")  # fmt: skip


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register this robot's ``trot`` (the job's ``add_commands``)."""
    p = shared_command(sub, "trot", TROT_HELP)
    add_trot_options(p)
    add_robot_handler(p, ROBOT, cmd_trot)


def trot_config(args: argparse.Namespace) -> TrotConfig:
    """The scenario of a ``trot`` command line (ConfigError naming a bad option)."""
    given = common_fields(args)
    if "duration_s" in given:
        raise ConfigError(
            f"--duration {given['duration_s']:g}: {ROBOT}'s run lasts its plan (set by "
            "--steps) plus 0.5 s; give --steps instead"
        )
    given.update(terrain=args.terrain, n_steps=args.steps, reduction=args.reduction,
                 body_feedback_gain=args.body_feedback)  # fmt: skip
    return TrotConfig.from_dict(given)  # typed by argparse already


def cmd_trot(args: argparse.Namespace) -> int:
    """Run one trot, write result.json and trot.png into --out, print its summary."""
    config = trot_config(args)
    out = Path(args.out or f"runs/trot-{ROBOT}-{config.controller}-seed{config.seed}")

    def run() -> TrotResult:
        wall0 = time.perf_counter()
        try:
            plan = make_plan(config)
        except ValueError as exc:  # the planner's: no feasible plan for this scenario
            raise ConfigError(f"terrain={config.terrain!r}: no feasible trot plan: {exc}") from exc
        return run_experiment(config, plan, wall0)

    paper: dict = {}

    def summarise(result: TrotResult) -> dict:
        files = {"trot": "trot.png"}
        if config.terrain == "profile":  # the paper's own evaluation of its eq. 35 plan
            paper["table2"] = table2(config, result.plan)
            files.update({"fig8a": "fig8a.png", "fig9": "fig9.png", "fig12": "fig12.png",
                          "table2": "table2.md"})  # fmt: skip
            return {**result.summary(), "table2": paper["table2"], "files": files}
        return {**result.summary(), "files": files}

    def plot(result: TrotResult, folder: Path) -> None:
        plot_run(result, folder / "trot.png")
        if "table2" in paper:
            write_figures(result.plan, folder)
            (folder / "table2.md").write_text(table2_markdown(paper["table2"]))

    summary = write_run(out, args.force, run, summarise, plot)
    print(json_text(summary) if args.json else summary_block(summary, HEADLINE_METRIC, out))
    return 0


def plot_run(result: TrotResult, path: Path) -> None:
    """Base x-z path with the terrain, and the planned multibody M13 / M24 (Fig. 12)."""
    run, plan = result.run, result.plan
    fig, ax = plt.subplots(3, 1, figsize=multi_panel_size(9.0, 7.5), layout="constrained")
    xs = np.linspace(run.base_pos_m[:, 0].min() - 0.5, run.base_pos_m[:, 0].max() + 0.5, 400)
    ax[0].plot(xs, plan.terrain.height(xs, np.zeros_like(xs)), "k-", label="terrain")
    ax[0].plot(run.planned_base_pos_m[:, 0], run.planned_base_pos_m[:, 2], "b--", label="planned")
    ax[0].plot(run.base_pos_m[:, 0], run.base_pos_m[:, 2], "r-", label="simulated")
    ax[0].set(xlabel="x [m]", ylabel="base height z [m]", title=result.outcome)
    legend_outside(ax[0])
    mb, pm = multibody_moments(plan), point_mass_moments(plan)
    for a, key in ((ax[1], "m13_nm"), (ax[2], "m24_nm")):
        a.plot(mb.t_s, getattr(mb, key), label="multibody (planned)")
        a.plot(pm.t_s, getattr(pm, key), label="point mass")
        a.set(xlabel="t [s]", ylabel=key.replace("_nm", "").upper() + " tumbling moment [N m]")
        legend_outside(a)
    save(fig, path)
