"""Per-frame cost of the perception chain at 640x480 on one core (not a test).

Side by side in one run, on the same pre-rendered synthetic frames of a pendulum swing:
  ours        detector (ROI once tracking) + 3D measurement + Kalman filter (also with
              the pendulum EKF, ``PipelineConfig(estimator="pendulum")``)
  naive       the paper's pipeline read literally: full-frame MOG2 with OpenCV defaults,
              erode / dilate / blur, colour filter, moments, median depth, five-frame
              differences, every frame
  lower bound one cv2.absdiff pass over the frame
plus 16-bit depth PNG encode / decode per frame. Prints a markdown table; with
--breakdown a second one: ours per drop height and per frame kind (whole ball with depth,
plus an outline calibration fit, or measured from its outline), each beside the lower
bound of the same frames.

    /work/venv/bin/python benchmarks/perception_speed.py [--repeats 5] [--breakdown]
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


#: What a tracked frame cost besides detection, depth measurement and filter step
KINDS = {
    "depth": "whole ball with depth",
    "calibration": "whole ball with depth + outline calibration fit",
    "outline": "outline measurement (ball cut by the border or inside the minimum range)",
}


def time_pipeline(config: PipelineConfig, learn, frames, repeats: int, only_tracking: bool,
                  kinds: list | None = None):
    """Per-frame times; kinds, when given, receives each kept frame's KINDS key (or
    "none": no measurement)."""
    times = []
    for _ in range(repeats):
        pipe = PerceptionPipeline(config)
        pipe.learn_background(learn)
        for f in frames:
            tracking = pipe.estimator.is_tracking
            calibrations = pipe.outline_calibrations
            t0 = time.perf_counter()
            result = pipe.process(f)
            dt = time.perf_counter() - t0
            if tracking or not only_tracking:
                times.append(dt)
                if kinds is not None:
                    m = result.measurement
                    kinds.append("none" if m is None else "outline" if m.n_depth_pixels == 0
                                 else "calibration" if pipe.outline_calibrations > calibrations
                                 else "depth")
    return np.array(times)


def lower_bound(learn, frames, repeats: int) -> np.ndarray:
    """One cv2.absdiff of each frame against the background, repeated."""
    background = learn[-1].rgb.copy()
    lower = []
    for _ in range(repeats):
        for f in frames:
            t0 = time.perf_counter()
            cv2.absdiff(f.rgb, background)
            lower.append(time.perf_counter() - t0)
    return np.array(lower)


def print_breakdown(repeats: int) -> None:
    """Ours once tracking per frame kind and per drop height, with the lower bound of the
    same frames (ratios within a row are fair)."""
    print()
    print("| dh [m] | tracked frames per swing | kinds (d depth, c calibration, o outline) "
          "| ours median [ms] | / lower bound | whole ball with depth only [ms] | "
          "/ lower bound | with an outline fit [ms] | / lower bound |")
    print("|---|---|---|---|---|---|---|---|---|")
    for dh in (0.05, 0.09, 0.13, 0.17, 0.21):
        _, src = scene(dh, seed=0)
        frames = list(src.frames())
        learn = [f for f in frames if f.stamp_s < 0.0]
        run = [f for f in frames if f.stamp_s >= 0.0]
        kinds: list[str] = []
        t = time_pipeline(PipelineConfig(), learn, run, repeats, True, kinds)
        low = float(np.median(lower_bound(learn, run, repeats)))
        k = np.array(kinds)
        depth = t[k == "depth"]
        fit = t[(k == "calibration") | (k == "outline")]
        letters = "".join({"depth": "d", "calibration": "c", "outline": "o"}.get(x, "-")
                          for x in kinds[: len(kinds) // repeats])

        cells = " | ".join(
            f"{1e3 * np.median(x):.3f} | {np.median(x) / low:.1f}x" if x.size else "- | -"
            for x in (t, depth, fit))
        print(f"| {dh:.2f} | {len(t) // repeats} | {letters} | {cells} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--breakdown", action="store_true",
                        help="also time each drop height's swing per frame kind")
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
    lower_a = lower_bound(learn, run, args.repeats)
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
    if args.breakdown:
        print_breakdown(args.repeats)


if __name__ == "__main__":
    main()
