"""The humanoid's commands: ``impact`` (one pendulum impact) and ``calibrate`` (t_res).

Registered through the humanoid's job (`optobal.experiments.coman_job`); the defaults come
from `Scenario`'s fields.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from optobal.experiments.calibration import TresTable
from optobal.experiments.controllers import CONTROLLERS
from optobal.experiments.impact import format_summary, run_and_write
from optobal.experiments.scenario import (
    DEFAULT_LEVEL,
    DEFAULT_PRESET,
    ESTIMATORS,
    LEVELS,
    PENDULUM_PRESETS,
    READINGS,
    STANCES,
    Scenario,
)
from optobal.robots import coman
from optobal.runs.output import json_text


def _positive(name: str):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not value > 0:
            raise argparse.ArgumentTypeError(f"{name} must be > 0, got {value:g}")
        return value

    return parse


def _add_scenario_args(p: argparse.ArgumentParser) -> None:
    lv = p.add_mutually_exclusive_group()
    lv.add_argument("--level", choices=list(LEVELS), help=f"impact level (default {DEFAULT_LEVEL})")
    lv.add_argument(
        "--drop-height",
        type=_positive("--drop-height"),
        metavar="M",
        help="release height of the ball above its lowest point [m]",
    )
    p.add_argument(
        "--reading",
        choices=list(READINGS),
        default=Scenario.reading,
        help="which reading of paper 003's heights --level means: A, 68 cm is the impact "
        "height (drops 0.05-0.21 m, default); B, the heights are above the floor and the "
        "impact is at the model's CoM (drops 0.19-0.35 m)",
    )
    p.add_argument(
        "--preset",
        choices=list(PENDULUM_PRESETS),
        default=DEFAULT_PRESET,
        help="the pendulum (rod, ball): "
        + "; ".join(f"{k}: {v.about}" for k, v in PENDULUM_PRESETS.items())
        + f" (default {DEFAULT_PRESET}); --ball-mass, --ball-radius, --rod-length override it",
    )
    p.add_argument("--ball-mass", type=_positive("--ball-mass"), metavar="KG",
                   help="ball mass [kg] (default: the preset's)")
    p.add_argument("--ball-radius", type=_positive("--ball-radius"), metavar="M",
                   help="ball radius [m] (default: the preset's)")
    p.add_argument("--rod-length", type=_positive("--rod-length"), metavar="M",
                   help="rod length, pivot to ball centre [m] (default: the preset's)")
    p.add_argument(
        "--stance",
        choices=list(STANCES),
        default=Scenario.stance,
        help="where the robot stands: paper (default; fixed gains and the scheme at zero, "
        "blind centred, as in paper 003), zero (every joint 0) or centred (CoM over the "
        "middle of the soles) for every controller",
    )
    p.add_argument(
        "--azimuth",
        type=float,
        default=Scenario.azimuth_deg,
        metavar="DEG",
        help="direction the ball comes from, 0 = front (+x), 90 = left",
    )
    p.add_argument("--seed", type=int, default=Scenario.seed)
    p.add_argument(
        "--scene",
        type=str,
        default=None,
        metavar="XML",
        help="pendulum scene file (default scenes/coman/scene_pendulum.xml)",
    )
    p.add_argument(
        "--duration",
        type=_positive("--duration"),
        default=Scenario.duration_s,
        metavar="S",
        help="simulated time including the 0.5 s hold before release [s]",
    )


def scenario_from_args(args: argparse.Namespace) -> Scenario:
    preset = PENDULUM_PRESETS[args.preset].fields()
    given = dict(
        ball_mass_kg=args.ball_mass, ball_radius_m=args.ball_radius, rod_length_m=args.rod_length
    )
    common = dict(
        **{k: preset[k] if v is None else v for k, v in given.items()},
        stance=args.stance,
        reading=args.reading,
        azimuth_deg=args.azimuth,
        seed=args.seed,
        duration_s=args.duration,
        scene=args.scene,
        **(
            dict(latency_s=args.latency, frame_drop=args.frame_drop,
                 camera_noise=not args.no_noise, estimator=args.estimator)
            if hasattr(args, "latency") else {}
        ),
    )
    if args.drop_height is not None:
        return Scenario(controller=args.controller, drop_height_m=args.drop_height, **common)
    return Scenario.at_level(args.controller, args.level or DEFAULT_LEVEL, **common)


def cmd_impact(args: argparse.Namespace) -> int:
    scenario = scenario_from_args(args)
    out = args.out or Path("runs") / (
        f"impact-{scenario.controller}-{scenario.level or f'{scenario.drop_height_m:g}m'}"
        f"-seed{scenario.seed}"
    )
    summary = run_and_write(scenario, Path(out), force=args.force, rerun=args.rerun)
    print(json_text(summary) if args.json else format_summary(summary))
    return 0


def cmd_calibrate(args: argparse.Namespace) -> int:
    scene = Path(args.scene) if args.scene else coman.SCENE_PENDULUM_XML
    for stance in args.stance:
        table = TresTable(scene, stance=stance)
        for azimuth in args.azimuth:
            entry = table.calibrate(azimuth)
            pairs = ", ".join(
                f"{d * 100:.0f} cm: {'unreachable' if t is None else f'{t:.3f} s'}"
                for d, t in zip(entry["distances_m"], entry["t_res_s"], strict=True)
            )
            print(f"t_res standing {stance}, toward {azimuth:g} deg: {pairs}")
        print(f"cache: {table.path}")
    return 0


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``impact`` and ``calibrate``."""
    p = sub.add_parser("impact", help="one pendulum impact against the humanoid")
    p.add_argument("--controller", choices=list(CONTROLLERS), default="vision",
                   help="balance controller (default vision): " + "; ".join(
                       f"{k}: {v}" for k, v in CONTROLLERS.items()))
    _add_scenario_args(p)
    p.add_argument("--latency", type=float, default=Scenario.latency_s, metavar="S",
                   help="perception latency from capture to the controller [s] "
                        f"(default {Scenario.latency_s:g})")
    p.add_argument("--frame-drop", type=float, default=Scenario.frame_drop, metavar="P",
                   help="probability that a camera frame is lost (default 0)")
    p.add_argument("--no-noise", action="store_true", help="noise-free camera")
    p.add_argument("--estimator", choices=list(ESTIMATORS), default=Scenario.estimator,
                   help="ball state estimator: the pendulum-constrained filter (default), the "
                        "constant-acceleration Kalman filter or the paper's 5-frame differences")
    p.add_argument("--rerun", type=Path, metavar="FILE.rrd",
                   help="also write a Rerun recording of the run (its folder is created "
                        "if missing; an existing file needs --force)")
    p.add_argument("--json", action="store_true",
                   help="print the summary (result.json's content) as JSON instead of the block")
    p.add_argument("--out", type=Path, help="output folder (default runs/impact-...)")
    p.add_argument("--force", action="store_true", help="overwrite results already in --out")
    p.set_defaults(func=cmd_impact)
    p = sub.add_parser("calibrate", help="measure t_res (time to reach a lean) by simulation")
    p.add_argument("--azimuth", type=float, nargs="+", default=[0.0], metavar="DEG",
                   help="lean directions to calibrate (default 0 = toward a frontal ball)")
    p.add_argument("--scene", type=str, default=None, metavar="XML")
    p.add_argument("--stance", choices=list(coman.STANCE_KEYS), nargs="+",
                   default=list(coman.STANCE_KEYS),
                   help="stances to calibrate (default all: the scheme leans from each)")
    p.set_defaults(func=cmd_calibrate)
