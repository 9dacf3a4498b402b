"""Camera frames in, ball state out (paper 003 section III). Imports nothing from optobal
or mujoco, so it runs on recordings from a real RGB-D sensor too. See docs/perception.md."""

from perception.detector import BallDetector, Detection, DetectorConfig, DetectorMode
from perception.evaluation import ReplaySummary, replay_summary
from perception.frame import Frame, FrameSource, Intrinsics, depth_sigma_m
from perception.geometry import (
    Measurement,
    MeasurementConfig,
    ball_measurement,
    project_world_points,
)
from perception.pipeline import PerceptionPipeline, PerceptionResult, PipelineConfig
from perception.prediction import PlaneCrossing, closest_approach, threat, time_to_plane
from perception.recording import RecordingError, RecordingSource, RecordingWriter
from perception.synthetic import PendulumTrajectory, SyntheticBall, SyntheticFrameSource
from perception.tracker import BallEstimate, make_estimator

__all__ = [
    "BallDetector",
    "BallEstimate",
    "Detection",
    "DetectorConfig",
    "DetectorMode",
    "Frame",
    "FrameSource",
    "Intrinsics",
    "Measurement",
    "MeasurementConfig",
    "PendulumTrajectory",
    "PerceptionPipeline",
    "PerceptionResult",
    "PipelineConfig",
    "PlaneCrossing",
    "RecordingError",
    "RecordingSource",
    "RecordingWriter",
    "ReplaySummary",
    "SyntheticBall",
    "SyntheticFrameSource",
    "ball_measurement",
    "closest_approach",
    "depth_sigma_m",
    "make_estimator",
    "project_world_points",
    "replay_summary",
    "threat",
    "time_to_plane",
]
