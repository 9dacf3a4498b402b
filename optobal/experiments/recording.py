"""The `record` job: film a pendulum swing at the head camera (replay: ``replay``).

record: a `SimulatedFrameSource` (robot standing with the fixed-high controller, ball held
for the background-learning frames, then released at a seeded instant) written in the TUM
RGB-D layout by `perception.recording.RecordingWriter`, with groundtruth.txt (ball centre,
200 Hz) and camera.json (intrinsics, per-frame camera pose, the ball's colour and radius,
and this project's metadata: ``background_frames``, ``impact_plane``, ``pendulum``,
``seed``, ``noise``).
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

from optobal.errors import ConfigError, RecordingFailed
from optobal.experiments.scenario import LEVELS, level_drop_height
from optobal.experiments.standing import StandingRobot
from optobal.robots import coman
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.camera import CameraNoise, RGBDCamera
from optobal.sim.disturbance import RELEASE_HEIGHT_SIGMA_M
from optobal.sim.frame_source import SimulatedFrameSource
from optobal.sim.scene import PendulumConfig
from perception.recording import RecordingWriter

__all__ = [
    "BALL_RGB",
    "DEFAULT_HOLD_FRAMES",
    "RecordingFailed",
    "add_cli_commands",
    "default_frames",
    "pendulum_source",
    "print_progress",
    "record",
]

HEAD_CAMERA = "head_rgbd"
#: The ball's colour in scenes/coman/scene_pendulum.xml (rgba 0.9 0.35 0.08).
BALL_RGB = (230, 89, 20)
#: Frames with the ball held (0.32 s at 25 fps) for learning the background.
DEFAULT_HOLD_FRAMES = 8
#: Ground truth is written every this many physics steps (5 ms: 200 Hz).
GROUNDTRUTH_EVERY_STEPS = 5
#: Files that make a folder "a recording" (refused without --force).
RECORDING_FILES = ("rgb.txt", "depth.txt", "groundtruth.txt", "camera.json")


def default_frames(
    config: PendulumConfig, hold_frames: int = DEFAULT_HOLD_FRAMES,
    frame_period_s: float = coman.CAMERA_FRAME_PERIOD_S,
) -> int:
    """Frames covering the hold and the swing to the bottom plus 0.12 s.

    Quarter period of a pendulum of amplitude phi0: (pi/2) sqrt(L/g) (1 + phi0^2 / 16).
    """
    phi0 = config.release_angle_rad
    quarter = 0.5 * math.pi * math.sqrt(config.rod_length_m / GRAVITY_M_S2) * (1 + phi0 * phi0 / 16)
    return hold_frames + int(math.ceil((quarter + 0.12) / frame_period_s)) + 1


def pendulum_source(
    drop_height_m: float,
    *,
    frames: int | None = None,
    seed: int = 0,
    noise: bool = True,
    hold_frames: int = DEFAULT_HOLD_FRAMES,
    **pendulum: float,
) -> SimulatedFrameSource:
    """A head-camera source of one pendulum swing, deterministic per seed.

    The seed draws, in this order, the realised release height (drop_height_m + N(0, 2 mm),
    as the impact runner does), the release instant within a frame period, and the camera
    noise (default ``CameraNoise()``: Nguyen depth noise, RGB sigma 2) when noise is on.
    pendulum: further ``PendulumConfig`` fields. frames: None = ``default_frames``.
    """
    if not (isinstance(seed, int) and seed >= 0):
        raise ConfigError(f"seed={seed!r}: must be an integer >= 0")
    rng = np.random.default_rng(seed)
    release_rng, noise_rng = rng.spawn(2)
    nominal = PendulumConfig(drop_height_m, **pendulum)
    drop = float(drop_height_m + RELEASE_HEIGHT_SIGMA_M * rng.standard_normal())
    config = replace(nominal, drop_height_m=min(max(drop, 1e-3), nominal.rod_length_m))
    robot = StandingRobot.pendulum(config)
    camera = RGBDCamera(
        robot.world.model,
        HEAD_CAMERA,
        noise=CameraNoise() if noise else None,
        rng=noise_rng if noise else None,
    )
    n = default_frames(config, hold_frames) if frames is None else frames
    source = SimulatedFrameSource(
        robot.world,
        camera,
        robot.step,
        frames=n,
        hold_frames=hold_frames,
        release_rng=release_rng,
        truth_every_steps=GROUNDTRUTH_EVERY_STEPS,
    )
    source.pendulum_config = config  # type: ignore[attr-defined]
    source.nominal_drop_height_m = float(drop_height_m)  # type: ignore[attr-defined]
    return source


def _metadata(
    source: SimulatedFrameSource, seed: int, noise: bool, level: str | None
) -> dict[str, object]:
    geometry = source.world.pendulum
    assert geometry is not None
    config: PendulumConfig = source.pendulum_config  # type: ignore[attr-defined]
    return {
        "source": f"optobal SimulatedFrameSource, camera {HEAD_CAMERA}",
        "background_frames": source.hold_frames,
        "impact_plane": {
            "point": geometry.rest_ball_center_world.tolist(),
            "normal": geometry.approach_direction.tolist(),
            "note": "through the ball's rest position at the bottom of the swing, normal "
            "along the approach direction (toward the incoming ball)",
        },
        "pendulum": {
            "pivot_world": geometry.pivot_world.tolist(),
            "rod_length_m": config.rod_length_m,
            "ball_mass_kg": config.ball_mass_kg,
            "azimuth_deg": config.azimuth_deg,
            "drop_height_m": config.drop_height_m,
            "nominal_drop_height_m": source.nominal_drop_height_m,  # type: ignore[attr-defined]
            "level": level,
            "impact_speed_mps": math.sqrt(2 * GRAVITY_M_S2 * source.nominal_drop_height_m),  # type: ignore[attr-defined]
            "release_time_s": source.release_time_s,
        },
        "seed": seed,
        "noise": noise,
    }


def _check_out(out: Path, force: bool) -> None:
    if out.exists() and not out.is_dir():
        raise ConfigError(f"--out {out}: exists and is not a directory")
    if out.is_dir():
        existing = [f for f in RECORDING_FILES if (out / f).exists()]
        if existing and not force:
            raise ConfigError(
                f"--out {out}: already holds a recording ({', '.join(existing)}); pass "
                "--force to overwrite it or choose another folder (nothing was written)"
            )
        if any(out.iterdir()) and not existing and not force:
            raise ConfigError(
                f"--out {out}: directory is not empty; pass --force or choose "
                "an empty or new folder (nothing was written)"
            )


def record(
    drop_height_m: float,
    out: Path,
    *,
    frames: int | None = None,
    seed: int = 0,
    noise: bool = True,
    force: bool = False,
    level: str | None = None,
    hold_frames: int = DEFAULT_HOLD_FRAMES,
    progress: Callable[[str], None] | None = None,
) -> str:
    """Record one swing into `out` (TUM RGB-D layout); returns the final summary line.

    Refuses a folder that already holds a recording unless force (then the old images and
    lists are removed first). progress: called with a short line every few frames.
    """
    out = Path(out)
    _check_out(out, force)  # before any simulation
    source = pendulum_source(
        drop_height_m, frames=frames, seed=seed, noise=noise, hold_frames=hold_frames
    )
    if force and out.is_dir():
        for name in ("rgb", "depth"):
            if (out / name).is_dir():
                shutil.rmtree(out / name)
        for name in RECORDING_FILES:
            (out / name).unlink(missing_ok=True)
    wall0 = time.perf_counter()
    contact_frame: int | None = None
    try:
        writer = RecordingWriter(
            out,
            ball_radius_m=source.pendulum_config.ball_radius_m,  # type: ignore[attr-defined]
            ball_rgb=BALL_RGB,
            ball_colour="orange",  # the detector's default band, as the simulated pipeline
            force=True,
        )
    except (OSError, ValueError) as err:
        raise RecordingFailed(f"--out {out}: {err}") from err
    n = source.n_frames
    with writer:
        for k, sample in enumerate(source.samples()):
            writer.write(sample.frame, sample.ball_centre_world)
            for stamp, pos in zip(sample.truth_stamps_s, sample.truth_positions, strict=True):
                writer.add_groundtruth(float(stamp), pos)
            if sample.ball_touches_robot and contact_frame is None:
                contact_frame = k
            if progress is not None and (k % 5 == 4 or k == n - 1):
                progress(
                    f"  frame {k + 1}/{n}  t = {sample.frame.stamp_s:.3f} s"
                    f"{'  (ball held)' if sample.ball_held else ''}"
                )
        writer.metadata.update(_metadata(source, seed, noise, level))
        writer.metadata["first_contact_frame"] = contact_frame
    source.camera.close()
    wall = time.perf_counter() - wall0
    name = level or f"{drop_height_m:g} m"
    contact = (
        f"ball touches the robot from frame {contact_frame + 1}"
        if contact_frame is not None
        else "no contact yet"
    )
    return (
        f"recorded {n} frames ({source.hold_frames} held, {n - source.hold_frames} "
        f"swinging; {contact}) of a {name} swing (drop {drop_height_m:g} m, seed {seed}, "
        f"noise {'on' if noise else 'off'}) to {out} in {wall:.1f} s"
    )


def print_progress(line: str) -> None:
    """Progress lines go to stderr, so stdout holds only the final line."""
    print(line, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------- command line
def _cmd_record(args: argparse.Namespace) -> int:
    line = record(
        level_drop_height(args.level),
        args.out,
        frames=args.frames,
        seed=args.seed,
        noise=args.noise,
        force=args.force,
        level=args.level,
        progress=print_progress,
    )
    print(line)
    return 0


def _frames_arg(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--frames must be an integer, got {text!r}") from None
    if value < DEFAULT_HOLD_FRAMES + 1:
        raise argparse.ArgumentTypeError(
            f"--frames must be >= {DEFAULT_HOLD_FRAMES + 1} (the {DEFAULT_HOLD_FRAMES} "
            f"background frames and at least one swinging), got {value}"
        )
    return value


def add_cli_commands(sub: argparse._SubParsersAction) -> None:
    """Register the ``record`` subcommand on the main parser's subparsers."""
    p = sub.add_parser("record", help="record a pendulum swing at the head camera (TUM RGB-D)")
    p.add_argument(
        "--level", choices=list(LEVELS), default="moderate", help="impact level (default moderate)"
    )
    p.add_argument(
        "--frames",
        type=_frames_arg,
        default=None,
        metavar="N",
        help=f"frames to record, the {DEFAULT_HOLD_FRAMES} background frames "
        "included (default: to the bottom of the swing + 0.12 s)",
    )
    p.add_argument("--seed", type=int, default=0, help="release height, instant and noise")
    p.add_argument(
        "--noise",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="camera noise (Nguyen depth model, RGB sigma 2; default on)",
    )
    p.add_argument("--out", type=Path, required=True, metavar="DIR", help="recording folder")
    p.add_argument("--force", action="store_true", help="overwrite a recording in --out")
    p.set_defaults(func=_cmd_record)
