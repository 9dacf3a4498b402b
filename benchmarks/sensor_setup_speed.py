"""One-off costs of replaying a user's recording, and the per-frame cost after them (not a
test).

On pre-rendered synthetic Kinect frames (640x480, fx = fy = 525, 30 Hz; a 9 cm ball on a
1 m pendulum, tripod camera 1.2 m high pitched 15 deg down, textured wall and floor):
  colour learning  ``perception.colour.learn_ball_colour`` (MOG2 over the frames after the
                   background until a ball-sized moving blob is confirmed), blue ball
  floor fit        ``perception.camera_pose.fit_floor`` on the first 3 depth frames
  per frame        ``PerceptionPipeline.process`` over the swing, mean per frame after the
                   background: the orange ball with the default band and with its learned
                   band, the blue ball with the named band and with its learned band, a
                   red ball with its learned band (hue wrapping through 0: two ranges)
Decoding PNGs is not included (the same for every setting). One OpenCV thread. Prints a
markdown table.

    .venv/bin/python benchmarks/sensor_setup_speed.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from perception.camera_pose import fit_floor  # noqa: E402
from perception.colour import learn_ball_colour, parse_ball_colour  # noqa: E402
from perception.detector import DetectorConfig  # noqa: E402
from perception.frame import Intrinsics  # noqa: E402
from perception.geometry import MeasurementConfig  # noqa: E402
from perception.pipeline import PerceptionPipeline, PipelineConfig  # noqa: E402
from perception.synthetic import (  # noqa: E402
    PendulumTrajectory,
    SceneConfig,
    SyntheticBall,
    SyntheticFrameSource,
    look_at,
)

KINECT = Intrinsics(525.0, 525.0, 319.5, 239.5, 640, 480)
HOLD = 8
RATE_HZ = 30.0


def frames(rgb: tuple[int, int, int]) -> list:
    pend = PendulumTrajectory((1.6, 0.0, 2.0), 1.0, 0.3, release_s=HOLD / RATE_HZ)
    p = math.radians(15.0)
    eye = np.array([0.0, 0.0, 1.2])
    cam = look_at(eye, eye + np.array([math.cos(p), 0.0, -math.sin(p)]))
    stamps = np.arange(int((pend.bottom_time_s + 0.1) * RATE_HZ) + 1) / RATE_HZ
    src = SyntheticFrameSource(stamps, SyntheticBall(pend, 0.09, rgb), cam,
                               SceneConfig(intrinsics=KINECT, wall_x_m=3.2, seed=0))
    return list(src.frames())


def median_time(fn, repeats: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def per_frame(frames_, detector: DetectorConfig, repeats: int) -> float:
    """Median over repeats of the mean process() time per frame after the background [s]."""
    config = PipelineConfig(detector=detector, measurement=MeasurementConfig(ball_radius_m=0.09))

    def run() -> float:
        pipe = PerceptionPipeline(config)
        pipe.learn_background(frames_[:HOLD])
        t0 = time.perf_counter()
        for f in frames_[HOLD:]:
            pipe.process(f)
        return (time.perf_counter() - t0) / len(frames_[HOLD:])

    return float(np.median([run() for _ in range(repeats)]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    cv2.setNumThreads(1)
    blue, orange, red = frames((30, 70, 200)), frames((230, 90, 20)), frames((210, 30, 30))
    t_colour, learned = median_time(
        lambda: learn_ball_colour(blue[:HOLD], blue[HOLD:], 0.09), args.repeats)
    t_red, learned_red = median_time(
        lambda: learn_ball_colour(red[:HOLD], red[HOLD:], 0.09), args.repeats)
    t_floor, fit = median_time(lambda: fit_floor(blue[:3]), args.repeats)
    learned_orange = learn_ball_colour(orange[:HOLD], orange[HOLD:], 0.09)
    named_blue = parse_ball_colour("blue")

    def det(b) -> DetectorConfig:
        return DetectorConfig(hsv_lower=b.hsv_lower, hsv_upper=b.hsv_upper)

    cases = [
        ("orange ball, default band", orange, DetectorConfig()),
        ("orange ball, learned band", orange, det(learned_orange.band)),
        ("blue ball, --ball-colour blue", blue, det(named_blue)),
        ("blue ball, learned band", blue, det(learned.band)),
        ("red ball, learned band (wraps through 0)", red, det(learned_red.band)),
    ]
    rows = [
        ("colour learning, blue ball (once)",
         f"{1e3 * t_colour:.1f} ms over {learned.frames_examined} frames "
         f"({1e3 * t_colour / learned.frames_examined:.1f} ms per frame examined)"),
        ("colour learning, red ball (once)",
         f"{1e3 * t_red:.1f} ms over {learned_red.frames_examined} frames"),
        ("floor fit, 3 depth frames (once)",
         f"{1e3 * t_floor:.1f} ms ({fit.inliers} of {fit.points} points)"),
    ]
    for name, frames_, detector in cases:
        rows.append((f"per frame: {name}",
                     f"{1e3 * per_frame(frames_, detector, args.repeats):.2f} ms"))
    print(f"learned: {learned.band.describe()}; red: {learned_red.band.describe()}")
    print(f"{fit.describe()}\n")
    print("| step | cost |\n|---|---|")
    for name, value in rows:
        print(f"| {name} | {value} |")


if __name__ == "__main__":
    main()
