"""`run_experiment walk`: one paper 001 scenario; prints the summary row as JSON."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

ROBOTS = ("biped_efsm",)


def add_walk_subcommand(sub: argparse._SubParsersAction) -> None:
    from optobal.controllers.biped_efsm.walk import DISTURBANCES, SCENARIOS

    p = sub.add_parser("walk", help="paper 001 walking scenarios (E-FSM + OS-WBC biped)")
    p.add_argument("--robot", choices=ROBOTS, default="biped_efsm")
    p.add_argument("--scenario", choices=SCENARIOS, default="forward")
    p.add_argument("--no-epsilon", action="store_true", help="without the transition parameter")
    p.add_argument("--disturbance", choices=DISTURBANCES, default=None)
    p.add_argument("--steps", type=int, default=None, help="footsteps (default per scenario)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--duration", type=float, default=30.0, metavar="S", help="time cap [s]")
    p.add_argument("--out", type=Path, default=None, help="write the summary JSON here")
    p.set_defaults(func=cmd_walk)


def cmd_walk(args: argparse.Namespace) -> int:
    from optobal.controllers.biped_efsm.walk import WalkConfig, run_walk
    from optobal.errors import ConfigError

    try:
        config = WalkConfig(
            scenario=args.scenario,
            epsilon=not args.no_epsilon,
            seed=args.seed,
            steps=args.steps,
            disturbance=args.disturbance,
            duration_s=args.duration,
        )
    except ValueError as err:
        raise ConfigError(str(err)) from None
    summary = run_walk(config).summary()
    text = json.dumps(summary, indent=2, sort_keys=True)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text + "\n")
    print(text)
    return 0
