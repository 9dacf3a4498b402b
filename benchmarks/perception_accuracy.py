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

With ``--source sim`` the frames are RENDERED by MuJoCo at the robot's head camera
(``optobal.experiments.recording.pendulum_source``: scenes/coman/scene_pendulum.xml, robot
standing with the fixed-high controller, ball held for 8 frames then released at a seeded
instant, seeded release height +-2 mm, default camera noise), ground truth at 200 Hz, impact
plane through the ball's rest position at the bottom of the swing, normal +x. Both
time-to-impact predictors are scored: the filter's constant-acceleration path and the
pendulum prior (``prediction.time_to_plane_pendulum``, rod length 1 m). Seeds start at
--seed-offset (default 100: held out from the seeds 0-9 the fixes were developed on).
Estimators: "kf" (constant acceleration), "pendulum" (``perception.pendulum``, the
pendulum EKF; its own time-to-impact is ``prediction.time_to_plane_tracked``) and
"finite-diff" (paper 003). Also printed: the velocity RMSE on the frames where all
estimators have an estimate (the fair comparison with finite differences, which start two
frames later), beyond 0.5 m and before impact at any range, and the first estimate's
delay after the release.

    /work/venv/bin/python benchmarks/perception_accuracy.py --source sim [--seeds 10]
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


ESTIMATORS_SIM = ("kf", "pendulum", "finite-diff")
METRICS = ("pos", "vel", "velfar", "velc", "ca", "prior", "model", "nees", "neesfar", "n", "of",
           "first", "velca")


def score_run(samples, plane, release_time_s: float, kinds=ESTIMATORS_SIM,
              rod_length_m: float = 1.0) -> dict[str, dict[str, float]]:
    """Run each estimator on one rendered swing and score it (``sim_main``'s columns).

    samples: the ``SimulatedFrame``s of ``pendulum_source(...).samples()`` (or dicts with
    the same keys: frame, held, centre, ts, tp); plane: (point, normal) of the impact."""
    from optobal.experiments.replay_report import NEAR_RANGE_M
    from perception.evaluation import true_crossing_time
    from perception.prediction import time_to_plane_model, time_to_plane_pendulum

    def get(s, key, attr):
        return s[key] if isinstance(s, dict) else getattr(s, attr)

    frames = [get(s, "frame", "frame") for s in samples]
    held = [get(s, "held", "ball_held") for s in samples]
    centres = [get(s, "centre", "ball_centre_world") for s in samples]
    gt = sorted([(f.stamp_s, c) for f, c in zip(frames, centres, strict=True)]
                + [(t, p) for s in samples
                   for t, p in zip(get(s, "ts", "truth_stamps_s"), get(s, "tp", "truth_positions"),
                                   strict=True)], key=lambda x: x[0])
    gt_t = np.array([t for t, _ in gt])
    gt_p = np.array([p for _, p in gt])
    t_hit = true_crossing_time(gt_t, gt_p, plane[0], plane[1])
    learn = [f for f, h in zip(frames, held, strict=True) if h]
    run = [(f, c) for f, c, h in zip(frames, centres, held, strict=True) if not h]
    far = np.array([np.linalg.norm(c - f.camera_to_world[:3, 3]) > NEAR_RANGE_M for f, c in run])
    before = np.array([f.stamp_s <= t_hit for f, _ in run])
    runs = {}
    for kind in kinds:
        pipe = PerceptionPipeline(PipelineConfig(estimator=kind))
        pipe.learn_background(learn)
        runs[kind] = [pipe.process(f).estimate for f, _ in run]
    # frames where every estimator has an estimate: the fair velocity comparison
    common = np.array([all(runs[k][i] is not None for k in kinds) for i in range(len(run))])
    out = {}
    for kind in kinds:
        ests = runs[kind]
        s_common = replay_summary(ests, (gt_t, gt_p), include=far & common)
        s_common_all = replay_summary(ests, (gt_t, gt_p), include=before & common)
        stamps = [e.stamp_s for e in ests if e is not None]
        s_far = replay_summary(ests, (gt_t, gt_p), include=far)
        s_all = replay_summary(ests, (gt_t, gt_p), impact_plane=plane, include=before)
        s_prior = replay_summary(
            ests, (gt_t, gt_p), impact_plane=plane, include=before,
            predictor=lambda e, pt, n: time_to_plane_pendulum(
                e, pt, n, rod_length_m, with_uncertainty=False))
        s_model = replay_summary(ests, (gt_t, gt_p), impact_plane=plane, include=before,
                                 predictor=time_to_plane_model)
        out[kind] = {
            "pos": s_far.position_rmse_m, "vel": s_all.velocity_rmse_mps,
            "velfar": s_far.velocity_rmse_mps, "velc": s_common.velocity_rmse_mps,
            "velca": s_common_all.velocity_rmse_mps,
            "first": stamps[0] - release_time_s if stamps else math.nan,
            "ca": s_all.tti_error_s, "prior": s_prior.tti_error_s, "model": s_model.tti_error_s,
            "nees": s_all.nees_position, "neesfar": s_far.nees_position,
            "n": sum(e is not None and e.stamp_s <= t_hit for e in ests),
            "of": int(before.sum()),
        }
    return out


def print_table(results: dict[float, list[dict[str, dict[str, float]]]], kinds=ESTIMATORS_SIM
                ) -> None:
    """The markdown table and the finite-diff / estimator velocity ratios of ``sim_main``."""
    print("| dh [m] | estimator | pos RMSE beyond 0.5 m [mm] | vel RMSE beyond 0.5 m "
          "[% v_impact] | vel RMSE beyond 0.5 m, common frames [% v_impact] | vel RMSE all "
          "before impact [% v_impact] | TTI err @0.3 s, const. accel. [ms] mean / max abs | "
          "TTI err @0.3 s, pendulum prior [ms] mean / max abs | TTI err @0.3 s, own model "
          "[ms] mean / max abs | NEES pos all / beyond 0.5 m | frames tracked | "
          "first estimate after release [ms] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    common_totals: dict[str, list[float]] = {k: [] for k in kinds}
    far_totals: dict[str, list[float]] = {k: [] for k in kinds}
    common_all_totals: dict[str, list[float]] = {k: [] for k in kinds}

    def tti(x: np.ndarray) -> str:
        if not np.any(np.isfinite(x)):
            return f"n/a (0/{len(x)})"
        return (f"{1e3 * np.nanmean(x):+.1f} / {1e3 * np.nanmax(np.abs(x)):.1f} "
                f"({np.count_nonzero(np.isfinite(x))}/{len(x)})")

    for dh, per_seed in results.items():
        v_imp = math.sqrt(2 * 9.81 * dh)
        for kind in kinds:
            m = {key: np.array([r[kind][key] for r in per_seed], dtype=float) for key in METRICS}

            def rms(x: np.ndarray) -> float:
                return float(np.sqrt(np.nanmean(np.square(x))))

            velfar, velc = rms(m["velfar"]) / v_imp, rms(m["velc"]) / v_imp
            far_totals[kind].append(velfar)
            common_totals[kind].append(velc)
            common_all_totals[kind].append(rms(m["velca"]) / v_imp)
            print(f"| {dh:.2f} | {kind} | {1e3 * rms(m['pos']):.2f} | {100 * velfar:.2f} "
                  f"| {100 * velc:.2f} | {100 * rms(m['vel']) / v_imp:.2f} | {tti(m['ca'])} "
                  f"| {tti(m['prior'])} | {tti(m['model'])} "
                  f"| {np.nanmean(m['nees']):.2f} / {np.nanmean(m['neesfar']):.2f} "
                  f"| {np.mean(m['n']):.1f}/{np.mean(m['of']):.1f} "
                  f"| {1e3 * np.nanmean(m['first']):.0f} |")
    print()
    for kind in kinds:
        if kind == "finite-diff" or "finite-diff" not in kinds:
            continue
        ratio = np.array(far_totals["finite-diff"]) / np.array(far_totals[kind])
        ratio_c = np.array(common_totals["finite-diff"]) / np.array(common_totals[kind])
        ratio_ca = np.array(common_all_totals["finite-diff"]) / np.array(common_all_totals[kind])
        print(f"finite-diff / {kind} velocity RMSE ratio per drop height, beyond 0.5 m: "
              + ", ".join(f"{r:.2f}" for r in ratio) + "; on the common frames: "
              + ", ".join(f"{r:.2f}" for r in ratio_c)
              + "; on the common frames before impact, any range: "
              + ", ".join(f"{r:.2f}" for r in ratio_ca) + " (target >= 2)")


def sim_main(seeds: range) -> None:
    """The benchmark on rendered head-camera frames (see the module docstring)."""
    from optobal.experiments.recording import pendulum_source

    results: dict[float, list] = {}
    for dh in DROPS:
        results[dh] = []
        for seed in seeds:
            source = pendulum_source(dh, seed=seed, noise=True)
            samples = list(source.samples())
            source.camera.close()
            geometry = source.world.pendulum
            plane = (geometry.rest_ball_center_world, geometry.approach_direction)
            results[dh].append(score_run(samples, plane, source.release_time_s))
    print_table(results)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--source", choices=["synthetic", "sim"], default="synthetic",
                        help="synthetic ray-traced frames (default) or MuJoCo renders")
    parser.add_argument("--seed-offset", type=int, default=None,
                        help="first seed (default 0 synthetic, 100 sim)")
    args = parser.parse_args()
    cv2.setNumThreads(1)
    if args.source == "sim":
        offset = 100 if args.seed_offset is None else args.seed_offset
        sim_main(range(offset, offset + args.seeds))
        return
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
