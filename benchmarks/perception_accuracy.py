"""Perception accuracy on synthetic 640x480 frames of the pendulum impact (not a test).

Geometry: robot at the origin facing +x; head camera at (0, 0, 0.9) m pitched 30 degrees
down (58 x 45 degree field of view); pendulum pivot at (0.25, 0, 1.55) m, rod 1.0 m, ball
radius 0.1 m, so the ball centre reaches the bottom at (0.25, 0, 0.55) m, touching a
chest at x = 0.15 m. Impact plane: x = 0.25 m (ball centre), normal +x. The ball is held
at its release point while the background is learned (0.32 s), then released at t = 0.
Default sensor noise (Nguyen depth model, RGB sigma 2). Drop heights 0.05-0.21 m,
10 seeds. For each estimator ("kf", "finite-diff"):
  position RMSE while the ball is beyond 0.5 m of the camera (target <= 1 cm),
  velocity RMSE as % of the impact speed sqrt(2 g dh) (target <= 5 %),
  time-to-impact error at the frame 0.3 s before impact (target <= 10 ms), also the error
  of the same constant-acceleration prediction from the true state (model error),
  KF / finite-diff velocity RMSE ratio (target >= 2x), position NEES (3 dof, ideal 3).

    /work/venv/bin/python benchmarks/perception_accuracy.py [--seeds 10]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from perception_speed import scene  # noqa: E402

from perception.evaluation import replay_summary  # noqa: E402
from perception.pipeline import PerceptionPipeline, PipelineConfig  # noqa: E402
from perception.prediction import time_to_plane  # noqa: E402
from perception.tracker import BallEstimate  # noqa: E402

DROPS = (0.05, 0.09, 0.13, 0.17, 0.21)
PLANE = ([0.25, 0.0, 0.0], [1.0, 0.0, 0.0])
EYE = np.array([0.0, 0.0, 0.9])


def model_tti_error(pend, remaining_s: float = 0.3) -> float:
    """Error of the constant-acceleration t_B from the true state (no perception)."""
    t = pend.bottom_time_s - remaining_s
    h = 1e-4
    p = pend.position(t)
    v = pend.velocity(t)
    a = (pend.velocity(t + h) - pend.velocity(t - h)) / (2 * h)
    est = BallEstimate(p, v, a, np.eye(9) * 1e-9, t, 1)
    crossing = time_to_plane(est, *PLANE)
    return math.nan if crossing is None else crossing.time_s - remaining_s


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    args = parser.parse_args()
    cv2.setNumThreads(1)
    print("| dh [m] | estimator | pos RMSE [mm] | vel RMSE [% v_impact] | TTI err @0.3 s "
          "[ms] mean / max abs | model TTI err [ms] | NEES pos | frames tracked |")
    print("|---|---|---|---|---|---|---|---|")
    totals: dict[str, list[float]] = {"kf": [], "finite-diff": []}
    for dh in DROPS:
        per: dict[str, dict[str, list[float]]] = {
            k: {"pos": [], "vel": [], "tti": [], "nees": [], "n": []} for k in totals
        }
        for seed in range(args.seeds):
            pend, src = scene(dh, seed)
            frames = list(src.frames())
            learn = [f for f in frames if f.stamp_s < 0.0]
            run = [f for f in frames if f.stamp_s >= 0.0]
            gt_t = np.arange(-0.4, pend.bottom_time_s + 0.05, 0.002)
            gt_p = np.array([pend.position(t) for t in gt_t])
            far = np.array([np.linalg.norm(pend.position(f.stamp_s) - EYE) > 0.5 for f in run])
            for kind in totals:
                pipe = PerceptionPipeline(PipelineConfig(estimator=kind))
                pipe.learn_background(learn)
                ests = [pipe.process(f).estimate for f in run]
                s = replay_summary(ests, (gt_t, gt_p), impact_plane=PLANE, include=far)
                per[kind]["pos"].append(s.position_rmse_m)
                per[kind]["vel"].append(s.velocity_rmse_mps / pend.impact_speed_mps)
                per[kind]["tti"].append(s.tti_error_s)
                per[kind]["nees"].append(s.nees_position)
                per[kind]["n"].append(s.estimates)
        model = model_tti_error(pend)
        for kind, m in per.items():
            tti = np.array(m["tti"])
            totals[kind].append(float(np.sqrt(np.nanmean(np.square(m["vel"])))))
            print(
                f"| {dh:.2f} | {kind} | {1e3 * np.sqrt(np.nanmean(np.square(m['pos']))):.2f} | "
                f"{100 * np.sqrt(np.nanmean(np.square(m['vel']))):.2f} | "
                f"{1e3 * np.nanmean(tti):+.1f} / {1e3 * np.nanmax(np.abs(tti)):.1f} "
                f"({np.count_nonzero(np.isfinite(tti))}/{len(tti)}) | {1e3 * model:+.1f} | "
                f"{np.nanmean(m['nees']):.2f} | {np.mean(m['n']):.1f}/{len(run)} |"
            )
    ratio = np.array(totals["finite-diff"]) / np.array(totals["kf"])
    print()
    print("finite-diff / kf velocity RMSE ratio per drop height: "
          + ", ".join(f"{r:.2f}" for r in ratio) + " (target >= 2)")


if __name__ == "__main__":
    main()
