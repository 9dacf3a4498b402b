"""The `replay` job: run the perception pipeline on a recording (this project's, or a real
sensor's in the TUM RGB-D layout) and report what can be checked.

Per frame (``FrameRecord``, written by ``--csv``): the estimate and its position sigma,
whether it was measured (from depth, or from the ball's outline where depth is missing)
or predicted (the ball out of view, in a depth hole, or gated out), the measurement's
residual against the filter's prediction, the processing latency and, with an impact
plane, the predicted time to impact. Without ground truth the report gives detections
per second, the residuals and the latency; with groundtruth.txt (ball centres in the world
frame) the position and velocity RMSE, for measured and for predicted frames apart, and
the time-to-impact error.
"""

from __future__ import annotations

import csv
import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from optobal.errors import ConfigError, RecordingFailed
from optobal.experiments.replay_report import FrameRecord, ReplayReport, summarise, truth_at
from optobal.experiments.replay_settings import (
    ReplayRequest,
    ReplaySettings,
    resolve_settings,
)
from optobal.experiments.scenario import ESTIMATORS
from perception.camera_pose import FloorNotFound, fit_floor
from perception.colour import ColourBand, ColourLearningError, learn_ball_colour
from perception.detector import DetectorConfig
from perception.frame import Frame, Intrinsics
from perception.geometry import MeasurementConfig
from perception.pendulum import PendulumTrackerConfig
from perception.pipeline import PerceptionPipeline, PipelineConfig
from perception.prediction import time_to_plane, time_to_plane_model, time_to_plane_pendulum
from perception.recording import (
    RecordingError,
    RecordingSource,
    RecordingWarning,
    check_recording_dir,
    first_image_size,
)

__all__ = ["PREDICTORS", "RecordingFailed", "replay"]

#: Time-to-impact predictors: the filter's constant-acceleration path (paper 003's model),
#: or the pendulum prior (rod length known); "auto": the tracked swing for the pendulum
#: estimator, the pendulum prior where the rod length is known, else constant acceleration.
PREDICTORS = ("auto", "constant-acceleration", "pendulum")
#: Frames to learn the background from when camera.json does not say.
DEFAULT_BACKGROUND_FRAMES = 8
#: Depth frames the floor is fitted to (--camera-pose auto), from the background frames.
FLOOR_FIT_FRAMES = 3


def _predictor(name: str, rod_length_m: float | None, estimator: str):
    """The time-to-impact function named `name` and the name actually used."""
    if name == "auto":
        if estimator == "pendulum":
            return time_to_plane_model, "tracked pendulum"
        name = "pendulum" if rod_length_m is not None else "constant-acceleration"
    if name == "constant-acceleration":
        return (lambda est, point, normal: time_to_plane(est, point, normal)), name
    if rod_length_m is None:
        raise ConfigError("--predictor pendulum needs the rod length: camera.json has no "
                          "pendulum.rod_length_m; pass --rod-length M")
    return (lambda est, point, normal: time_to_plane_pendulum(
        est, point, normal, rod_length_m, with_uncertainty=False)), name


def _check_output(flag: str, path: Path | None, force: bool) -> None:
    if path is None:
        return
    if path.exists() and not force:
        raise ConfigError(f"{flag} {path}: exists; pass --force to overwrite it (nothing was "
                          "written)")
    if not path.parent.is_dir():
        raise ConfigError(f"{flag} {path}: folder {path.parent} does not exist")


def _intrinsics(path: Path, settings: ReplaySettings) -> Intrinsics | None:
    if settings.intrinsics is None:
        if not (path / "camera.json").is_file():
            raise ConfigError(f"{path / 'camera.json'}: not found, so the recording has no "
                              "intrinsics; pass --fx FX --fy FY --cx CX --cy CY (pixels)")
        return None
    width, height = first_image_size(path)
    try:
        return Intrinsics(*settings.intrinsics, width, height)
    except ValueError as err:
        raise ConfigError(f"--fx/--fy/--cx/--cy: {err}") from None


@dataclass
class _Setup:
    source: RecordingSource
    pipeline_config: PipelineConfig
    background_frames: int
    has_gravity: bool
    notes: list[str]
    setup_s: dict[str, float]


def _fit_pose(path: Path, intr: Intrinsics | None, n_bg: int, skip: bool, notes: list[str],
              setup_s: dict[str, float]) -> np.ndarray:
    first = RecordingSource(path, intrinsics=intr, camera_to_world=np.eye(4),
                            skip_bad_frames=skip)
    frames: list[Frame] = []
    with warnings.catch_warnings():  # bad frames are reported once, by the replay itself
        warnings.simplefilter("ignore", RecordingWarning)
        for frame in first.frames():
            frames.append(frame)
            if len(frames) >= min(n_bg, FLOOR_FIT_FRAMES):
                break
    t0 = time.perf_counter()
    try:
        fit = fit_floor(frames)
    except FloorNotFound as err:
        raise RecordingFailed(f"{path}: {err}") from None
    setup_s["floor fit"] = time.perf_counter() - t0
    notes.append(fit.describe())
    return fit.camera_to_world


def _learn_colour(source: RecordingSource, n_bg: int, radius_m: float, notes: list[str],
                  setup_s: dict[str, float]) -> ColourBand:
    frames = iter(source.frames())
    t0 = time.perf_counter()
    with warnings.catch_warnings():  # bad frames are reported once, by the replay itself
        warnings.simplefilter("ignore", RecordingWarning)
        background = [f for _, f in zip(range(n_bg), frames, strict=False)]
        try:
            learned = learn_ball_colour(background, frames, radius_m)
        except ColourLearningError as err:
            raise RecordingFailed(f"{source.path}: {err}") from None
    setup_s["colour learning"] = time.perf_counter() - t0
    notes.append(learned.describe())
    return learned.band


def _setup(path: Path, settings: ReplaySettings, estimator: str, skip: bool,
           background_frames: int | None) -> _Setup:
    notes: list[str] = []
    setup_s: dict[str, float] = {}
    intr = _intrinsics(path, settings)
    meta = RecordingSource(path, intrinsics=intr).metadata
    n_bg = (background_frames if background_frames is not None
            else int(meta.get("background_frames", DEFAULT_BACKGROUND_FRAMES)))
    if n_bg < 1:
        raise ConfigError(f"--background-frames {n_bg}: must be >= 1")
    has_gravity = settings.camera_pose is not None or settings.pose_source != "none"
    if estimator == "pendulum":
        missing = [what for what, ok in (
            ("gravity (no camera pose: pass --camera-pose auto|TX,TY,TZ,QX,QY,QZ,QW or "
             "--camera-height M [--camera-pitch DEG], or set camera.json camera_pose)",
             has_gravity),
            ("the rod length (pass --rod-length M or set camera.json pendulum.rod_length_m)",
             settings.rod_length_m is not None)) if not ok]
        if missing:
            raise ConfigError("--estimator pendulum needs " + " and ".join(missing))
    pose = settings.camera_pose
    if isinstance(pose, str):  # auto
        pose = _fit_pose(path, intr, n_bg, skip, notes, setup_s)
    source = RecordingSource(path, intrinsics=intr, camera_to_world=pose, skip_bad_frames=skip)
    band = settings.colour
    if isinstance(band, str):  # auto
        band = _learn_colour(source, n_bg, settings.ball_radius_m, notes, setup_s)
    config = PipelineConfig(
        detector=DetectorConfig(hsv_lower=band.hsv_lower, hsv_upper=band.hsv_upper),
        estimator=estimator,  # type: ignore[arg-type]
        measurement=MeasurementConfig(ball_radius_m=settings.ball_radius_m),
        pendulum=(PendulumTrackerConfig(rod_length_m=settings.rod_length_m)
                  if estimator == "pendulum" else PendulumTrackerConfig()),
    )
    return _Setup(source, config, n_bg, has_gravity, notes, setup_s)


def _record(frame: Frame, result, prior, latency_s: float, previous_used: int | None,
            plane: tuple[np.ndarray, np.ndarray] | None, predict) -> FrameRecord:
    est, m = result.estimate, result.measurement
    status = "none"
    if est is not None:
        fused = m is not None and est.measurements_used != previous_used
        status = ("measured-depth" if m.n_depth_pixels > 0 else "measured-outline") if fused \
            else "predicted"
    residual = math.nan
    if m is not None and prior is not None:
        residual = float(np.linalg.norm(m.position_world - prior.position))
    tti = math.nan
    if est is not None and plane is not None:
        crossing = predict(est, plane[0], plane[1])
        tti = crossing.time_s if crossing is not None else math.nan
    return FrameRecord(result.stamp_s, status, result.detection is not None, est, residual,
                       latency_s, tti, frame.camera_to_world[:3, 3].copy())


def _run(setup: _Setup, plane, predict, rec, warn) -> tuple[list[FrameRecord], int, int]:
    pipe = PerceptionPipeline(setup.pipeline_config)
    background: list[Frame] = []
    records: list[FrameRecord] = []
    skipped = total = 0
    previous_used: int | None = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RecordingWarning)
        for frame in setup.source.frames():
            total += 1
            if len(background) < setup.background_frames:
                background.append(frame)
                if len(background) == setup.background_frames:
                    pipe.learn_background(background)
                continue
            prior = pipe.estimator.predict(frame.stamp_s) if pipe.estimator.is_tracking \
                else None
            t0 = time.perf_counter()
            result = pipe.process(frame)
            latency = time.perf_counter() - t0
            records.append(_record(frame, result, prior, latency, previous_used, plane, predict))
            previous_used = None if result.estimate is None else \
                result.estimate.measurements_used
            if rec is not None:
                _log_rerun(rec, frame, result, truth_at(setup.source.groundtruth, frame.stamp_s))
        for w in caught:
            if issubclass(w.category, RecordingWarning):
                skipped += 1
                if warn is not None:
                    warn(f"warning: {w.message}")
    if len(background) < setup.background_frames:
        raise RecordingFailed(f"{setup.source.path}: only {total} readable frames, fewer than "
                              f"the {setup.background_frames} background frames")
    return records, total, skipped


def _log_rerun(rec, frame: Frame, result, truth: np.ndarray | None) -> None:
    from perception import rerun_log

    rerun_log.set_time(frame.stamp_s, rec)
    rerun_log.log_frame(frame, images=True, recording=rec)
    rerun_log.log_detection(result.detection, recording=rec)
    rerun_log.log_measurement(result.measurement, recording=rec)
    rerun_log.log_estimate(result.estimate, recording=rec)
    rerun_log.log_truth(truth, recording=rec)


def _open_rerun(path: Path):
    import rerun as rr

    from perception import rerun_log

    rec = rr.RecordingStream("optobal_replay")
    rec.save(str(path))
    rerun_log.log_world_axes(rec)
    return rec


def write_csv(path: Path, records: list[FrameRecord]) -> None:
    """The estimated trajectory, one row per frame after the background frames."""
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["stamp_s", "status", "detected", "x_m", "y_m", "z_m", "vx_mps", "vy_mps",
                    "vz_mps", "position_sigma_m", "residual_m", "latency_ms",
                    "time_to_impact_s"])
        for r in records:
            w.writerow(r.csv_row())


def replay(
    path: Path, *, estimator: str = "kf", skip_bad_frames: bool = False,
    background_frames: int | None = None, predictor: str = "auto",
    rerun_path: Path | None = None, csv_path: Path | None = None, force: bool = False,
    request: ReplayRequest | None = None, warn: Callable[[str], None] | None = None,
) -> ReplayReport:
    """Run perception on the recording at `path` (module docstring). request: the sensor
    and scene settings as flags give them (``replay_settings``); rerun_path: also write a
    Rerun recording (removed again if the replay fails); csv_path: the per-frame table.
    Every setting is checked before any output is written; an existing output file is
    refused unless force."""
    path = Path(path)
    if estimator not in ESTIMATORS:
        raise ConfigError(f"--estimator {estimator!r}: allowed values are {', '.join(ESTIMATORS)}")
    if predictor not in PREDICTORS:
        raise ConfigError(f"--predictor {predictor!r}: allowed values are {', '.join(PREDICTORS)}")
    try:
        check_recording_dir(path)
        settings = resolve_settings(path, request or ReplayRequest())
        _check_output("--rerun", rerun_path, force)
        _check_output("--csv", csv_path, force)
        predict, predictor_used = _predictor(predictor, settings.rod_length_m, estimator)
        setup = _setup(path, settings, estimator, skip_bad_frames, background_frames)
    except RecordingError as err:
        raise RecordingFailed(str(err)) from None
    if warn is not None:
        for note in setup.notes:
            warn(note)
    pose0 = setup.source.first_pose()
    plane = None if settings.impact_plane is None else settings.impact_plane.in_world(pose0)
    rec = None
    try:
        if rerun_path is not None:
            rec = _open_rerun(rerun_path)
        records, total, skipped = _run(setup, plane, predict, rec, warn)
        if csv_path is not None:
            write_csv(csv_path, records)
    except BaseException as err:
        if rec is not None:
            rec.disconnect()
            rerun_path.unlink(missing_ok=True)  # type: ignore[union-attr]
        if isinstance(err, RecordingError):
            raise RecordingFailed(str(err)) from None
        raise
    if rec is not None:
        rec.flush()
    return summarise(records, setup.source, total, skipped, setup.background_frames, plane,
                     predict, predictor_used, setup.setup_s, settings)
