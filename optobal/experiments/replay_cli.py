"""The `replay` and `replay-template` commands (the job itself: ``replay``).

Every bad flag is one line on stderr and exit status 2, before anything is read or
written: the parser reports its own errors on one line too (``_one_line_errors``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from optobal.experiments.recording import print_progress
from optobal.experiments.replay import PREDICTORS, replay
from optobal.experiments.replay_settings import PLANE_FRAMES, ReplayRequest, write_template
from optobal.experiments.scenario import ESTIMATORS

__all__ = ["add_cli_commands"]


def _one_line_errors(parser: argparse.ArgumentParser) -> None:
    """Make parser (a subcommand's) report a bad flag on one line, without the usage."""

    def error(message: str) -> None:
        sys.stderr.write(f"{parser.prog}: error: {message}\n")
        sys.exit(2)

    parser.error = error  # type: ignore[method-assign]


def _cmd_replay(args: argparse.Namespace) -> int:
    request = ReplayRequest(
        fx=args.fx, fy=args.fy, cx=args.cx, cy=args.cy, ball_radius=args.ball_radius,
        ball_colour=args.ball_colour, camera_pose=args.camera_pose,
        camera_height=args.camera_height, camera_pitch=args.camera_pitch,
        impact_plane=args.impact_plane, impact_plane_frame=args.impact_plane_frame,
        rod_length=args.rod_length,
    )
    report = replay(
        args.dir, estimator=args.estimator, skip_bad_frames=args.skip_bad_frames,
        background_frames=args.background_frames, predictor=args.predictor,
        rerun_path=args.rerun, csv_path=args.csv, force=args.force, request=request,
        warn=print_progress,
    )
    if args.print_frames:
        for record in report.records:
            print(record.line())
    lines = report.lines()
    for line in lines[:-1]:
        print(line)
    extra = "".join(f"; {what}: {p}" for what, p in (("Rerun recording", args.rerun),
                                                       ("trajectory", args.csv)) if p)
    print(lines[-1] + extra)
    return 0


def _cmd_template(args: argparse.Namespace) -> int:
    file = write_template(args.dir, force=args.force)
    print(f"wrote {file}: fill in your sensor's intrinsics, the ball and the scene")
    return 0


def _add_sensor_args(p: argparse.ArgumentParser) -> None:
    for name in ("fx", "fy", "cx", "cy"):
        p.add_argument(f"--{name}", type=float, default=None, metavar="PX",
                       help=f"intrinsics {name} [px] (default: camera.json)")
    p.add_argument("--ball-radius", default=None, metavar="M",
                   help="ball radius [m], 0.01-0.5 (default: camera.json, else 0.1)")
    p.add_argument("--ball-colour", default=None, metavar="COLOUR",
                   help="auto (learned from the first moving ball-sized blob), a name (red, "
                   "orange, yellow, green, cyan, blue, purple, magenta, pink), R,G,B, "
                   "#RRGGBB or hsv:H,S,V-H,S,V (OpenCV HSV; default: camera.json, else orange)")
    p.add_argument("--camera-pose", default=None, metavar="POSE",
                   help="auto (floor plane fit: gravity and height) or TX,TY,TZ,QX,QY,QZ,QW "
                   "(camera in the world, TUM order; default: camera.json, else none)")
    p.add_argument("--camera-height", type=float, default=None, metavar="M",
                   help="tripod: camera height above the floor [m] (world: z up, x ahead)")
    p.add_argument("--camera-pitch", type=float, default=None, metavar="DEG",
                   help="tripod: downward pitch of the camera [deg] (default 0)")
    p.add_argument("--impact-plane", default=None, metavar="PX,PY,PZ,NX,NY,NZ",
                   help="impact plane: a point [m] and its normal toward the ball")
    p.add_argument("--impact-plane-frame", choices=list(PLANE_FRAMES), default="world",
                   help="frame of --impact-plane (default world; camera: optical frame)")


def add_cli_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``replay`` and ``replay-template`` on the main parser's subparsers."""
    p = sub.add_parser("replay", help="run perception on a recording and score it")
    _one_line_errors(p)
    p.add_argument("dir", type=Path, metavar="DIR", help="recording folder (TUM RGB-D layout)")
    p.add_argument("--rerun", type=Path, default=None, metavar="FILE.rrd",
                   help="also write a Rerun recording (removed if the replay fails)")
    p.add_argument("--csv", type=Path, default=None, metavar="FILE.csv",
                   help="write the estimated trajectory, one row per frame")
    p.add_argument("--force", action="store_true", help="overwrite --rerun / --csv files")
    p.add_argument("--print-frames", action="store_true",
                   help="print one line per frame: estimate, measured or predicted, sigma")
    p.add_argument("--estimator", choices=list(ESTIMATORS), default="kf")
    p.add_argument("--predictor", choices=list(PREDICTORS), default="auto",
                   help="time-to-impact model (default auto: the pendulum prior when the rod "
                   "length is known from camera.json or --rod-length)")
    p.add_argument("--rod-length", type=float, default=None, metavar="M",
                   help="pendulum rod length [m] (--estimator / --predictor pendulum)")
    p.add_argument("--skip-bad-frames", action="store_true",
                   help="warn about and skip missing or corrupt frames instead of stopping")
    p.add_argument("--background-frames", type=int, default=None, metavar="N",
                   help="frames to learn the background from (default: camera.json, else 8)")
    _add_sensor_args(p)
    p.set_defaults(func=_cmd_replay)
    p = sub.add_parser("replay-template", help="write a camera.json template into DIR")
    _one_line_errors(p)
    p.add_argument("dir", type=Path, metavar="DIR", help="recording folder")
    p.add_argument("--force", action="store_true", help="overwrite DIR/camera.json")
    p.set_defaults(func=_cmd_template)
