"""What every robot's run command shares: ``--out DIR`` and ``--force``, one summary block
per run, and commands that several robots serve (``trot --robot R``).

A robot's package registers its command through its job's ``add_commands``; it uses
`add_output_args` for the output options, `write_run` to write ``result.json`` and its
figures into the checked folder, and `summary_block` to print the run. A command two
robots serve is made once by `shared_command` and each robot adds its own option group
and handler (`add_robot_handler`), so neither robot's package imports the other's.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from optobal.errors import ConfigError
from optobal.runs.output import check_out_dir, created_folders, write_json_atomic

Handler = Callable[[argparse.Namespace], int]
#: How many metrics a summary block shows at most (the headline one first).
SUMMARY_METRICS = 8


#: Options: flag -> (scenario field, type, help). Their defaults are None: the robot's
#: scenario dataclass holds the real defaults.
Options = Mapping[str, tuple[str, type, str]]
#: The options every run command shares.
COMMON_OPTIONS: Options = {
    "--controller": ("controller", str, "controller (`run_experiment robots` lists them)"),
    "--seed": ("seed", int, "seed of the run's random streams"),
    "--duration": ("duration_s", float, "simulated time [s]"),
    "--disturbance": ("disturbance", str, "ball, push or none"),
    "--azimuth": ("azimuth_deg", float, "where the disturbance comes from [deg], 0 = ahead"),
    "--onset": ("onset_s", float, "when the disturbance starts [s]"),
    "--drop-height": ("drop_height_m", float, "ball release height above its lowest point [m]"),
    "--ball-mass": ("ball_mass_kg", float, "ball mass [kg]"),
    "--ball-radius": ("ball_radius_m", float, "ball radius [m]"),
    "--rod-length": ("rod_length_m", float, "pendulum rod, pivot to ball centre [m]"),
    "--push-impulse": ("push_impulse_n_s", float, "push impulse [N s]"),
    "--push-force": ("push_force_n", float, "push force [N] (instead of an impulse)"),
    "--push-duration": ("push_duration_s", float, "push duration [s]"),
}


def add_options(p: argparse.ArgumentParser, options: Options, defaults: str = "") -> None:
    """Add `options`, each defaulting to None (help: `defaults`, e.g. "the robot's")."""
    for flag, (_, kind, text) in options.items():
        p.add_argument(flag, type=kind, default=None,
                       help=f"{text} (default: {defaults})" if defaults else text)  # fmt: skip


def given_fields(args: argparse.Namespace, options: Options = COMMON_OPTIONS) -> dict[str, Any]:
    """The scenario fields of `options` given on the command line (the others left out,
    so the dataclass's defaults apply)."""
    out = {}
    for flag, (name, _, _) in options.items():
        value = getattr(args, flag.lstrip("-").replace("-", "_"))
        if value is not None:
            out[name] = value
    return out


def common_fields(args: argparse.Namespace) -> dict[str, Any]:
    """The scenario fields the shared options set (those given on the command line)."""
    return given_fields(args, COMMON_OPTIONS)


def add_run_args(p: argparse.ArgumentParser, default_out: str) -> None:
    """The options every run command shares (`COMMON_OPTIONS`, each defaulting to the
    robot's scenario default), ``--out DIR`` (a folder: result.json and figures),
    ``--force`` and ``--json``."""
    add_options(p, COMMON_OPTIONS, "the robot's")
    p.add_argument("--out", type=Path, metavar="DIR",
                   help=f"output folder: result.json and figures (default {default_out})")
    p.add_argument("--force", action="store_true", help="overwrite results already in --out")
    p.add_argument("--json", action="store_true",
                   help="print the summary (result.json's content) as JSON instead of the block")


def write_run(
    out: Path,
    force: bool,
    run: Callable[[], Any],
    summary_of: Callable[[Any], dict],
    figures: Callable[[Any, Path], None] | None = None,
) -> dict:
    """Check `out` before any work, run, write ``result.json`` (the summary) and the
    figures into it, and return the summary. A run that raises leaves no empty folder."""
    out = check_out_dir(Path(out), force)
    with created_folders(out):
        result = run()
        summary = summary_of(result)
        write_json_atomic(out / "result.json", summary)
        if figures is not None:
            figures(result, out)
    return summary


def _value(value: Any) -> str:
    if isinstance(value, float):
        return "n/a" if not math.isfinite(value) else f"{value:.4g}"
    return str(value)


def summary_block(summary: Mapping[str, Any], headline: str, out: Path | None = None) -> str:
    """The run in a few aligned lines: the outcome at once, then the headline metric and
    the next few, the simulated and wall time, and where the results are."""
    metrics = dict(summary.get("metrics") or {})
    names = [headline] if headline in metrics else []
    names += [k for k in metrics if k != headline][: SUMMARY_METRICS - len(names)]
    rows = [(name.replace("_", " "), _value(metrics[name])) for name in names]
    rows.append(
        (
            "simulated",
            f"{float(summary.get('sim_time_s', math.nan)):.2f} s "
            f"in {float(summary.get('wall_time_s', math.nan)):.1f} s wall",
        )
    )
    if out is not None:
        rows.append(("results", str(out)))
    width = max(len(k) for k, _ in rows)
    title = (
        f"{summary.get('robot')} {summary.get('controller')}: {summary.get('outcome')} "
        f"({summary.get('reason')})"
    )
    return "\n".join([title] + [f"  {k:<{width}}  {v}" for k, v in rows])


def shared_command(
    sub: argparse._SubParsersAction, name: str, help: str
) -> argparse.ArgumentParser:
    """The parser of command `name`, made on first use with a ``--robot`` option; each
    robot then adds itself with `add_robot_handler`."""
    existing = sub.choices.get(name)
    if existing is not None:
        return existing
    p = sub.add_parser(name, help=help)
    p.add_argument("--robot", required=True, choices=[], help="the robot to run")
    add_run_args(p, f"runs/{name}-<robot>-<controller>-seed<seed>")
    p.set_defaults(func=_dispatch, _handlers={})
    return p


def add_robot_handler(
    p: argparse.ArgumentParser, robot: str, handler: Handler, default: bool = False
) -> None:
    """Serve ``--robot robot`` of the shared command `p` with `handler`."""
    action = next(a for a in p._actions if a.dest == "robot")
    action.choices = [*action.choices, robot]
    action.help = f"the robot to run: {', '.join(action.choices)}"
    if default:
        action.required, action.default = False, robot
    p.get_default("_handlers")[robot] = handler


def _dispatch(args: argparse.Namespace) -> int:
    handlers = args._handlers
    if args.robot not in handlers:
        raise ConfigError(f"--robot {args.robot!r}: allowed values are {', '.join(handlers)}")
    return handlers[args.robot](args)
