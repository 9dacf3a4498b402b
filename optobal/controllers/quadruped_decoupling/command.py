"""The ``run_experiment trot`` subcommand: parse, validate (TrotConfig), run, write.

Writes ``result.json`` (the summary row) and two figures (``states.png``,
``forces.png``) to ``--out``. Command-line glue only: it reuses the experiments'
output-folder helpers, imported when the command runs.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .trot import DISTURBANCES, ROBOT, TrotConfig, run_trot


def add_trot_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``trot`` on the run_experiment subparsers."""
    p = sub.add_parser("trot", help="a quadruped trot (paper 000: decoupling + RIC)")
    p.add_argument("--robot", default=ROBOT, choices=[ROBOT, "quadruped_zmp3d"],
                   help=f"robot (default {ROBOT!r})")  # fmt: skip
    from optobal.controllers.quadruped_zmp3d.command import add_arguments

    add_arguments(p)  # --terrain, --method, ... (paper 002)
    p.add_argument("--no-ric", action="store_true", help="without region intervention")
    p.add_argument("--speed", type=float, default=0.5, metavar="M_S",
                   help="commanded average speed [m/s] (default 0.5)")  # fmt: skip
    p.add_argument("--duration", type=float, default=20.0, metavar="S",
                   help="simulated time [s] (default 20)")  # fmt: skip
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--disturbance", default="none", metavar="KIND",
                   help=f"one of {', '.join(DISTURBANCES)}")  # fmt: skip
    p.add_argument("--magnitude", type=float, default=None,
                   help="impulse [N s] or ball drop height [m] (default per kind)")  # fmt: skip
    p.add_argument("--disturbance-time", type=float, default=10.0, metavar="S")
    p.add_argument("--out", type=Path, help="output folder (default runs/trot-...)")
    p.add_argument("--force", action="store_true", help="overwrite results already in --out")
    p.set_defaults(func=cmd_trot)
    return p


def cmd_trot(args: argparse.Namespace) -> int:
    if args.robot == "quadruped_zmp3d":
        from optobal.controllers.quadruped_zmp3d.command import cmd_trot as cmd_zmp3d

        return cmd_zmp3d(args)
    from optobal.runs.output import prepare_out_dir, write_json_atomic

    from .figures import plot_forces, plot_states

    config = TrotConfig(
        robot=args.robot,
        speed_m_s=args.speed,
        duration_s=args.duration,
        ric=not args.no_ric,
        seed=args.seed,
        disturbance=args.disturbance,
        disturbance_magnitude=args.magnitude,
        disturbance_time_s=args.disturbance_time,
    )
    out = args.out or Path("runs") / (
        f"trot-{config.controller}-{config.speed_m_s:g}mps-{config.disturbance}-seed{config.seed}"
    )
    out = prepare_out_dir(Path(out), args.force)
    result = run_trot(config)
    plot_states(result, out / "states.png")
    plot_forces(result, out / "forces.png")
    summary = result.summary()
    summary["files"] = {"states": "states.png", "forces": "forces.png"}
    write_json_atomic(out / "result.json", summary)
    m = {k: result.metrics.get(k, float("nan"))
         for k in ("average_speed_m_s", "lateral_max_m", "evaluation_index")}  # fmt: skip
    print(
        f"{config.controller} {config.speed_m_s:g} m/s, {config.disturbance}, seed "
        f"{config.seed}: {result.outcome} [{result.reason}] | average speed "
        f"{m['average_speed_m_s']:.3f} m/s, lateral max "
        f"{m['lateral_max_m']:.4f} m, E {m['evaluation_index']:.4f}"
        f" | wall {result.wall_time_s:.1f} s for {result.sim_time_s:.1f} s simulated -> {out}"
    )
    return 0
