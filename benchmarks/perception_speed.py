"""Per-frame cost of the perception chain at 640x480 on one core (not a test).

Side by side in one run, on the same pre-rendered synthetic frames of a pendulum swing:
  ours        detector (ROI once tracking) + 3D measurement + Kalman filter (also with
              the pendulum EKF, ``PipelineConfig(estimator="pendulum")``)
  naive       the paper's pipeline read literally: full-frame MOG2 with OpenCV defaults,
              erode / dilate / blur, colour filter, moments, median depth, five-frame
              differences, every frame
  lower bound one cv2.absdiff pass over the frame
plus 16-bit depth PNG encode / decode per frame. Prints a markdown table.

    /work/venv/bin/python benchmarks/perception_speed.py [--repeats 5]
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

from perception.detector import DetectorConfig  # noqa: E402
from perception.frame import Intrinsics  # noqa: E402
from perception.pipeline import PerceptionPipeline, PipelineConfig  # noqa: E402
from perception.recording import encode_depth  # noqa: E402
from perception.synthetic import (  # noqa: E402
    PendulumTrajectory,
    SceneConfig,
    SyntheticBall,
    SyntheticFrameSource,
    look_at,
)


def scene(drop_height_m: float, seed: int):
    pend = PendulumTrajectory([0.25, 0.0, 1.55], 1.0, drop_height_m)
    cam = look_at([0.0, 0.0, 0.9], [1.0, 0.0, 0.9 - math.tan(math.radians(30.0))])
    stamps = np.arange(-0.32, pend.bottom_time_s, 0.04)
    cfg = SceneConfig(intrinsics=Intrinsics.from_fov(640, 480, 45.0), seed=seed)
    return pend, SyntheticFrameSource(stamps, SyntheticBall(pend, radius_m=0.1), cam, cfg)


def time_pipeline(config: PipelineConfig, learn, frames, repeats: int, only_tracking: bool):
    times = []
    for _ in range(repeats):
        pipe = PerceptionPipeline(config)
        pipe.learn_background(learn)
        for f in frames:
            tracking = pipe.estimator.is_tracking
            t0 = time.perf_counter()
            pipe.process(f)
            dt = time.perf_counter() - t0
            if tracking or not only_tracking:
                times.append(dt)
    return np.array(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    cv2.setNumThreads(1)
    pend, src = scene(0.21, seed=0)
    frames = list(src.frames())
    learn = [f for f in frames if f.stamp_s < 0.0]
    run = [f for f in frames if f.stamp_s >= 0.0]

    ours = time_pipeline(PipelineConfig(), learn, run, args.repeats, only_tracking=True)
    pendulum = time_pipeline(PipelineConfig(estimator="pendulum"), learn, run, args.repeats,
                             only_tracking=True)
    naive_cfg = PipelineConfig(
        detector=DetectorConfig(nmixtures=5, learning_rate=-1.0), estimator="finite-diff",
        use_roi=False,
    )
    naive = time_pipeline(naive_cfg, learn, run, args.repeats, only_tracking=False)
    background = learn[-1].rgb.copy()
    lower = []
    for _ in range(args.repeats):
        for f in run:
            t0 = time.perf_counter()
            cv2.absdiff(f.rgb, background)
            lower.append(time.perf_counter() - t0)
    lower_a = np.array(lower)
    enc, dec = [], []
    for _ in range(args.repeats):
        for f in run:
            t0 = time.perf_counter()
            ok, buf = cv2.imencode(".png", encode_depth(f.depth))
            t1 = time.perf_counter()
            img = cv2.imdecode(buf, cv2.IMREAD_UNCHANGED)
            t2 = time.perf_counter()
            assert ok and img.dtype == np.uint16
            enc.append(t1 - t0)
            dec.append(t2 - t1)

    def row(name: str, x: np.ndarray) -> str:
        return (f"| {name} | {len(x)} | {1e3 * np.median(x):.3f} | "
                f"{1e3 * np.percentile(x, 95):.3f} |")

    print("| per 640x480 frame, one core | samples | median [ms] | p95 [ms] |")
    print("|---|---|---|---|")
    print(row("ours: ROI detector + 3D + KF, once tracking", ours))
    print(row("ours with the pendulum EKF, once tracking", pendulum))
    print(row("naive: full-frame default MOG2 + 5-frame differences", naive))
    print(row("lower bound: one cv2.absdiff", lower_a))
    print(row("16-bit depth PNG encode", np.array(enc)))
    print(row("16-bit depth PNG decode", np.array(dec)))
    m_ours, m_naive, m_low = np.median(ours), np.median(naive), np.median(lower_a)
    print()
    print(f"naive / ours = {m_naive / m_ours:.1f}x (target >= 3x); "
          f"ours / lower bound = {m_ours / m_low:.1f}x (target <= 10x); "
          f"ours median {1e3 * m_ours:.2f} ms (target <= 2 ms); with the pendulum EKF "
          f"{1e3 * np.median(pendulum):.2f} ms = {np.median(pendulum) / m_low:.1f}x the "
          "lower bound")


if __name__ == "__main__":
    main()
