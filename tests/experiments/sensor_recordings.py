"""Recordings "from a user's sensor", made by the tests with the analytic renderer
(``perception.synthetic``, no MuJoCo): a ball pendulum or a thrown ball in front of a
textured wall and floor, seen by a tripod camera with a Kinect's or a RealSense's
intrinsics and rate, written in the TUM layout with groundtruth.txt and, by default, no
camera.json.

The camera pose is built here with ``synthetic.look_at`` (not with the code under test):
camera at (0, 0, height) above the floor z = 0, looking along +x pitched down, so the
world frame of the ground truth is the floor frame that ``--camera-pose auto`` estimates.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from perception.frame import Intrinsics
from perception.recording import RecordingWriter
from perception.synthetic import (
    PendulumTrajectory,
    SceneConfig,
    SyntheticBall,
    SyntheticFrameSource,
    look_at,
)

KINECT = Intrinsics(525.0, 525.0, 319.5, 239.5, 640, 480)
KINECT_RATE_HZ = 30.0
#: A RealSense D435's colour stream at 640x480 (fx, fy ~ 615 px), 60 Hz.
REALSENSE = Intrinsics(615.9, 616.2, 319.6, 243.9, 640, 480)
REALSENSE_RATE_HZ = 60.0
BLUE = (30, 70, 200)
HOLD_FRAMES = 8


def tripod(height_m: float, pitch_deg: float) -> np.ndarray:
    p = math.radians(pitch_deg)
    eye = np.array([0.0, 0.0, height_m])
    return look_at(eye, eye + np.array([math.cos(p), 0.0, -math.sin(p)]))


@dataclass
class SensorScene:
    """What the test films. trajectory: t -> ball centre (None: the default pendulum:
    pivot (1.6, 0, 2.0), rod 1 m, 0.3 m drop, released after the hold frames)."""

    intrinsics: Intrinsics = KINECT
    rate_hz: float = KINECT_RATE_HZ
    height_m: float = 1.2
    pitch_deg: float = 15.0
    ball_rgb: tuple[int, int, int] = BLUE
    radius_m: float = 0.09
    duration_s: float | None = None
    trajectory: Callable[[float], np.ndarray] | None = None
    depth_holes: tuple[tuple[int, int, int, int], ...] = ()
    depth_dropout: float = 0.0
    distractors: tuple[SyntheticBall, ...] = ()
    wall_x_m: float = 3.2
    seed: int = 0
    pendulum: PendulumTrajectory | None = field(default=None, init=False)

    def __post_init__(self) -> None:
        if self.trajectory is None:
            self.pendulum = PendulumTrajectory((1.6, 0.0, 2.0), 1.0, 0.3,
                                               release_s=HOLD_FRAMES / self.rate_hz)
            self.trajectory = self.pendulum
            if self.duration_s is None:
                self.duration_s = self.pendulum.bottom_time_s + 0.1
        if self.duration_s is None:
            raise ValueError("duration_s is needed with a trajectory of your own")

    @property
    def pose(self) -> np.ndarray:
        return tripod(self.height_m, self.pitch_deg)

    def source(self) -> SyntheticFrameSource:
        n = int(self.duration_s * self.rate_hz) + 1
        config = SceneConfig(intrinsics=self.intrinsics, wall_x_m=self.wall_x_m, seed=self.seed,
                             depth_holes=self.depth_holes, depth_dropout=self.depth_dropout)
        return SyntheticFrameSource(np.arange(n) / self.rate_hz,
                                    SyntheticBall(self.trajectory, self.radius_m, self.ball_rgb),
                                    self.pose, config, distractors=self.distractors)


def write_recording(path: Path, scene: SensorScene, camera_json: bool = False) -> Path:
    """Film scene into path (TUM layout, ground truth at every frame and between frames at
    200 Hz); camera.json is removed unless camera_json. Returns path."""
    source = scene.source()
    with RecordingWriter(path) as writer:
        for frame in source.frames():
            writer.write(frame, scene.trajectory(frame.stamp_s))
        for t in np.arange(0.0, scene.duration_s, 0.005):
            writer.add_groundtruth(float(t), scene.trajectory(float(t)))
    if not camera_json:
        (path / "camera.json").unlink()
    return path


def intrinsics_flags(k: Intrinsics) -> list[str]:
    return ["--fx", str(k.fx), "--fy", str(k.fy), "--cx", str(k.cx), "--cy", str(k.cy)]
