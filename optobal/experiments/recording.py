"""The `record` and `replay` jobs: film a pendulum swing at the head camera, replay frames.

record: a `SimulatedFrameSource` (robot standing with the fixed-high controller, ball held
for the background-learning frames, then released at a seeded instant) written in the TUM
RGB-D layout by `perception.recording.RecordingWriter`, with groundtruth.txt (ball centre,
200 Hz) and camera.json (intrinsics, per-frame camera pose, and this project's metadata:
``background_frames``, ``impact_plane``, ``pendulum``, ``seed``, ``noise``).

replay: runs the perception pipeline on a recording (this project's, or a real sensor's in
the same layout) and reports per-frame latency and, with ground truth, the accuracy.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from optobal.errors import ConfigError, OptobalError
from optobal.experiments.scenario import (
    ESTIMATORS,
    LEVELS,
    RELEASE_HEIGHT_SIGMA_M,
    level_drop_height,
)
from optobal.experiments.standing import StandingRobot
from optobal.sim.camera import CameraNoise, RGBDCamera
from optobal.sim.frame_source import SimulatedFrameSource
from optobal.sim.scene import PendulumConfig
from perception.evaluation import replay_summary, true_crossing_time
from perception.frame import Intrinsics
from perception.geometry import MeasurementConfig
from perception.pendulum import PendulumTrackerConfig
from perception.pipeline import PerceptionPipeline, PipelineConfig
from perception.prediction import time_to_plane, time_to_plane_model, time_to_plane_pendulum
from perception.recording import (
    RecordingError,
    RecordingSource,
    RecordingWarning,
    RecordingWriter,
    first_image_size,
)
from perception.tracker import BallEstimate

__all__ = [
    "BALL_RGB",
    "DEFAULT_HOLD_FRAMES",
    "PREDICTORS",
    "RecordingFailed",
    "ReplayReport",
    "add_cli_commands",
    "default_frames",
    "pendulum_source",
    "record",
    "replay",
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
#: Time-to-impact predictors of ``replay``: the filter's constant-acceleration path
#: (paper 003's model), or the pendulum prior (rod length from camera.json); "auto": the
#: pendulum where the rod length is known, else constant acceleration.
PREDICTORS = ("auto", "constant-acceleration", "pendulum")
#: A ball nearer than this to the camera is not scored for position (target's range) [m].
NEAR_RANGE_M = 0.5


class RecordingFailed(OptobalError):
    """A recording cannot be written or read; the message names the file (and line)."""


def default_frames(
    config: PendulumConfig, hold_frames: int = DEFAULT_HOLD_FRAMES, frame_period_s: float = 0.04
) -> int:
    """Frames covering the hold and the swing to the bottom plus 0.12 s.

    Quarter period of a pendulum of amplitude phi0: (pi/2) sqrt(L/g) (1 + phi0^2 / 16).
    """
    phi0 = config.release_angle_rad
    quarter = 0.5 * math.pi * math.sqrt(config.rod_length_m / 9.81) * (1 + phi0 * phi0 / 16)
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
            "impact_speed_mps": math.sqrt(2 * 9.81 * source.nominal_drop_height_m),  # type: ignore[attr-defined]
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


@dataclass(frozen=True)
class ReplayReport:
    """What ``replay`` measured; NaN where not available (no ground truth, no plane)."""

    frames: int
    background_frames: int
    skipped_frames: int
    estimates: int
    latency_median_s: float
    latency_p95_s: float
    position_rmse_m: float
    position_rmse_far_m: float
    velocity_rmse_mps: float
    impact_speed_mps: float
    tti_error_s: float
    tti_true_s: float
    nees_position: float
    predictor: str
    has_groundtruth: bool

    def lines(self) -> list[str]:
        """Human-readable report lines."""
        out = [
            f"frames: {self.frames} ({self.background_frames} for the background, "
            f"{self.skipped_frames} skipped as bad), estimates: {self.estimates}",
            f"latency per frame: median {1e3 * self.latency_median_s:.2f} ms, "
            f"p95 {1e3 * self.latency_p95_s:.2f} ms",
        ]
        if math.isfinite(self.position_rmse_m):
            out.append(
                f"position RMSE: {1e3 * self.position_rmse_m:.1f} mm (all frames "
                "before the impact), "
                f"{1e3 * self.position_rmse_far_m:.1f} mm (ball beyond "
                f"{NEAR_RANGE_M} m of the camera)"
            )
            pct = (
                f" = {100 * self.velocity_rmse_mps / self.impact_speed_mps:.1f} % of the "
                f"impact speed {self.impact_speed_mps:.2f} m/s"
                if math.isfinite(self.impact_speed_mps)
                else ""
            )
            out.append(f"velocity RMSE: {self.velocity_rmse_mps:.3f} m/s{pct}")
            out.append(f"position NEES (3 dof, ideal 3): {self.nees_position:.2f}")
            if math.isfinite(self.tti_true_s):
                out.append(
                    f"time-to-impact error ({self.predictor}) with "
                    f"{1e3 * self.tti_true_s:.0f} ms to go: "
                    f"{1e3 * self.tti_error_s:+.1f} ms"
                )
            else:
                out.append(
                    "time-to-impact error: n/a (no impact plane in camera.json, no "
                    "crossing, or no estimate 0.3 s before it)"
                )
        elif self.has_groundtruth:
            out.append("accuracy: n/a (no estimate overlaps the ground truth)")
        else:
            out.append("accuracy: n/a (no groundtruth.txt)")
        return out


def _rod_length(meta: dict, rod_length_m: float | None, needed_by: str) -> float:
    """The pendulum's rod length: the argument, else camera.json's; ConfigError if neither."""
    length = rod_length_m
    if length is None:
        length = (meta.get("pendulum") or {}).get("rod_length_m")
    if length is None:
        raise ConfigError(
            f"{needed_by} needs the rod length: camera.json has no pendulum.rod_length_m; "
            "pass --rod-length M"
        )
    return float(length)


def _predictor(name: str, meta: dict, rod_length_m: float | None, estimator: str = "kf"):
    """The time-to-impact function named `name` and the name actually used. "auto" is the
    tracked swing for the pendulum estimator, else the pendulum prior where the rod length
    is known, else constant acceleration."""
    known = rod_length_m is not None or (meta.get("pendulum") or {}).get("rod_length_m")
    if name == "auto":
        if estimator == "pendulum":
            return time_to_plane_model, "tracked pendulum"
        name = "pendulum" if known else "constant-acceleration"
    return _named_predictor(name, meta, rod_length_m), name


def _named_predictor(name: str, meta: dict, rod_length_m: float | None):
    if name == "constant-acceleration":
        return lambda est, point, normal: time_to_plane(est, point, normal)
    if name == "pendulum":
        length = _rod_length(meta, rod_length_m, "--predictor pendulum")
        return lambda est, point, normal: time_to_plane_pendulum(
            est, point, normal, length, with_uncertainty=False
        )
    raise ConfigError(f"--predictor {name!r}: allowed values are {', '.join(PREDICTORS)}")


def replay(
    path: Path,
    *,
    estimator: str = "kf",
    skip_bad_frames: bool = False,
    intrinsics: tuple[float, float, float, float] | None = None,
    background_frames: int | None = None,
    ball_radius_m: float | None = None,
    predictor: str = "auto",
    rod_length_m: float | None = None,
    rerun_path: Path | None = None,
    pipeline_config: PipelineConfig | None = None,
    warn: Callable[[str], None] | None = None,
) -> ReplayReport:
    """Run perception on the recording at `path` and score it against its ground truth.

    intrinsics: (fx, fy, cx, cy) [px] for a recording without camera.json (the image size
    is read from the first RGB image). background_frames: frames to learn the background
    from (default camera.json's ``background_frames``, else 8). predictor: time-to-impact
    model (``PREDICTORS``). rerun_path: also write a Rerun recording (.rrd) there.
    """
    path = Path(path)
    if estimator not in ESTIMATORS:
        raise ConfigError(f"--estimator {estimator!r}: allowed values are {', '.join(ESTIMATORS)}")
    if predictor not in PREDICTORS:
        raise ConfigError(f"--predictor {predictor!r}: allowed values are {', '.join(PREDICTORS)}")
    try:
        intr = None
        if intrinsics is not None:
            width, height = first_image_size(path)
            fx, fy, cx, cy = intrinsics
            try:
                intr = Intrinsics(fx, fy, cx, cy, width, height)
            except ValueError as err:
                raise ConfigError(f"--fx/--fy/--cx/--cy: {err}") from None
        elif not (path / "camera.json").is_file() and path.is_dir():
            raise ConfigError(
                f"{path / 'camera.json'}: not found, so the recording has no intrinsics; "
                "pass --fx FX --fy FY --cx CX --cy CY (pixels)"
            )
        source = RecordingSource(path, intrinsics=intr, skip_bad_frames=skip_bad_frames)
    except RecordingError as err:
        raise RecordingFailed(str(err)) from None
    meta = source.metadata
    n_bg = (
        background_frames
        if background_frames is not None
        else int(meta.get("background_frames", DEFAULT_HOLD_FRAMES))
    )
    if n_bg < 1:
        raise ConfigError(f"--background-frames {n_bg}: must be >= 1")
    radius = ball_radius_m or source.ball_radius_m or 0.1
    pendulum = PendulumTrackerConfig()
    if estimator == "pendulum":
        length = _rod_length(meta, rod_length_m, "--estimator pendulum")
        pendulum = PendulumTrackerConfig(rod_length_m=length)
    config = pipeline_config or PipelineConfig(
        estimator=estimator,  # type: ignore[arg-type]
        measurement=MeasurementConfig(ball_radius_m=float(radius)),
        pendulum=pendulum,
    )
    predict, predictor = _predictor(predictor, meta, rod_length_m, estimator)
    pipe = PerceptionPipeline(config)
    rec = None
    if rerun_path is not None:
        import rerun as rr

        from perception import rerun_log

        rec = rr.RecordingStream("optobal_replay")
        rec.save(str(rerun_path))
        rerun_log.log_world_axes(rec)
    gt = source.groundtruth
    background = []
    estimates: list[BallEstimate | None] = []
    far: list[bool] = []
    times: list[float] = []
    skipped = 0
    total = 0
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RecordingWarning)
            frames = iter(source.frames())
            for frame in frames:
                total += 1
                if len(background) < n_bg:
                    background.append(frame)
                    if len(background) == n_bg:
                        pipe.learn_background(background)
                    continue
                t0 = time.perf_counter()
                result = pipe.process(frame)
                times.append(time.perf_counter() - t0)
                estimates.append(result.estimate)
                true_p = None
                if gt is not None and gt[0][0] <= frame.stamp_s <= gt[0][-1]:
                    true_p = np.array(
                        [np.interp(frame.stamp_s, gt[0], gt[1][:, i]) for i in range(3)]
                    )
                far.append(
                    true_p is not None
                    and float(np.linalg.norm(true_p - frame.camera_to_world[:3, 3])) > NEAR_RANGE_M
                )
                if rec is not None:
                    from perception import rerun_log

                    rerun_log.set_time(frame.stamp_s, rec)
                    rerun_log.log_frame(frame, images=True, recording=rec)
                    rerun_log.log_detection(result.detection, recording=rec)
                    rerun_log.log_measurement(result.measurement, recording=rec)
                    rerun_log.log_estimate(result.estimate, recording=rec)
                    rerun_log.log_truth(true_p, recording=rec)
            for w in caught:
                if issubclass(w.category, RecordingWarning):
                    skipped += 1
                    if warn is not None:
                        warn(f"warning: {w.message}")
    except RecordingError as err:
        raise RecordingFailed(str(err)) from None
    if len(background) < n_bg:
        raise RecordingFailed(
            f"{path}: only {total} readable frames, fewer than the {n_bg} background frames"
        )
    nan = math.nan
    summary = None
    summary_far = None
    plane = meta.get("impact_plane")
    impact_plane = (plane["point"], plane["normal"]) if plane else None
    if gt is not None and len(gt[0]) >= 2:
        # score up to the impact: afterwards the ball bounces off the robot (no model)
        stamps = np.array([e.stamp_s if e is not None else nan for e in estimates])
        before = np.ones(len(estimates), dtype=bool)
        if impact_plane is not None:
            point = np.asarray(impact_plane[0], dtype=np.float64)
            normal = np.asarray(impact_plane[1], dtype=np.float64)
            t_hit = true_crossing_time(gt[0], gt[1], point, normal / np.linalg.norm(normal))
            if math.isfinite(t_hit):
                before = ~(stamps > t_hit)
        summary = replay_summary(
            estimates, gt, times, impact_plane=impact_plane, predictor=predict, include=before
        )
        summary_far = replay_summary(estimates, gt, include=np.array(far, dtype=bool))
    impact_speed = (meta.get("pendulum") or {}).get("impact_speed_mps", nan)
    lat = np.array(times) if times else np.array([nan])
    return ReplayReport(
        frames=total,
        background_frames=n_bg,
        skipped_frames=skipped,
        estimates=sum(e is not None for e in estimates),
        latency_median_s=float(np.median(lat)),
        latency_p95_s=float(np.percentile(lat, 95)),
        position_rmse_m=summary.position_rmse_m if summary else nan,
        position_rmse_far_m=summary_far.position_rmse_m if summary_far else nan,
        velocity_rmse_mps=summary.velocity_rmse_mps if summary else nan,
        impact_speed_mps=float(impact_speed) if impact_speed is not None else nan,
        tti_error_s=summary.tti_error_s if summary else nan,
        tti_true_s=summary.tti_true_s if summary else nan,
        nees_position=summary.nees_position if summary else nan,
        predictor=predictor,
        has_groundtruth=gt is not None,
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


def _cmd_replay(args: argparse.Namespace) -> int:
    given = [args.fx, args.fy, args.cx, args.cy]
    if any(v is not None for v in given) and not all(v is not None for v in given):
        raise ConfigError("--fx --fy --cx --cy: give all four intrinsics (pixels) or none")
    report = replay(
        args.dir,
        estimator=args.estimator,
        skip_bad_frames=args.skip_bad_frames,
        intrinsics=tuple(given) if given[0] is not None else None,  # type: ignore[arg-type]
        background_frames=args.background_frames,
        ball_radius_m=args.ball_radius,
        predictor=args.predictor,
        rod_length_m=args.rod_length,
        rerun_path=args.rerun,
        warn=print_progress,
    )
    lines = report.lines()
    for line in lines[:-1]:
        print(line)
    print(lines[-1] + (f"; Rerun recording: {args.rerun}" if args.rerun else ""))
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
    """Register the ``record`` and ``replay`` subcommands on the main parser's subparsers."""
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

    p = sub.add_parser("replay", help="run perception on a recording and score it")
    p.add_argument("dir", type=Path, metavar="DIR", help="recording folder (TUM RGB-D layout)")
    p.add_argument(
        "--rerun", type=Path, default=None, metavar="FILE.rrd", help="also write a Rerun recording"
    )
    p.add_argument("--estimator", choices=list(ESTIMATORS), default="kf")
    p.add_argument(
        "--predictor",
        choices=list(PREDICTORS),
        default="auto",
        help="time-to-impact model (default auto: the pendulum prior when the rod length "
        "is known from camera.json or --rod-length)",
    )
    p.add_argument(
        "--rod-length",
        type=float,
        default=None,
        metavar="M",
        help="pendulum rod length for --predictor pendulum [m]",
    )
    p.add_argument(
        "--skip-bad-frames",
        action="store_true",
        help="warn about and skip missing or corrupt frames instead of stopping",
    )
    p.add_argument(
        "--background-frames",
        type=int,
        default=None,
        metavar="N",
        help="frames to learn the background from (default: camera.json, else 8)",
    )
    p.add_argument(
        "--ball-radius",
        type=float,
        default=None,
        metavar="M",
        help="ball radius [m] (default: camera.json, else 0.1)",
    )
    for name in ("fx", "fy", "cx", "cy"):
        p.add_argument(
            f"--{name}",
            type=float,
            default=None,
            metavar="PX",
            help=f"intrinsics {name} [px] for a recording without camera.json",
        )
    p.set_defaults(func=_cmd_replay)
