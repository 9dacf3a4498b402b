"""Paper-003 scheme benchmark: control step against the physics step; wall / sim time.

    python benchmarks/scheme_speed.py [--steps 2000] [--level moderate] [--repeats 3]

Control step = the scheme's supervisor tick (state read, energy, supervisor, gain
schedule, Pinocchio gravity at reference changes) amortised over its 5 physics steps, plus
the SEA law of eq. 5 every step. All numbers of one table come from one run.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np

from optobal.balance.scheme import OpticalImpedanceController
from optobal.control.sea import SEAController
from optobal.experiments.runner import TICK_STEPS, robot_model, run_impact
from optobal.experiments.scenario import PREVIOUS_DEFAULT, Scenario
from optobal.robots import coman
from optobal.sim.scene import PendulumConfig
from optobal.sim.world import World


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--level", default="moderate")
    parser.add_argument("--repeats", type=int, default=3, help="runs per controller (median)")
    args = parser.parse_args()

    world = World.pendulum_impact(PendulumConfig(0.13))
    ctl = OpticalImpedanceController("blind", vision=False)
    world.reset(spring_preload=ctl.reset(world.state(), robot_model()))
    sea = SEAController(
        np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS]),
        np.array([coman.torque_limit(j) for j in coman.SEA_JOINTS]),
    )
    physics, tick, sea_law = [], [], []
    ref = None
    for i in range(args.steps):
        t0 = time.perf_counter()
        if i % TICK_STEPS == 0:
            ref = ctl.step(world.state())
        t1 = time.perf_counter()
        theta, dtheta = world.motor_state()
        tau = sea.command(ref, theta, dtheta)
        t2 = time.perf_counter()
        world.step(tau)
        t3 = time.perf_counter()
        if i % TICK_STEPS == 0:
            tick.append(t1 - t0)
        sea_law.append(t2 - t1)
        physics.append(t3 - t2)
    t_pin = []
    q = ctl.ds.home.q_pin
    for _ in range(200):
        t0 = time.perf_counter()
        robot_model().contact_consistent_gravity(q)
        t_pin.append(time.perf_counter() - t0)

    # wall / sim: each run repeated, the median kept; vision with its frames rendered on a
    # second thread (the default) and inline, alternated in the same process
    variants = {
        "blind": ("blind", True),
        "oracle": ("oracle", True),
        "vision (render thread)": ("vision", True),
        "vision (render inline)": ("vision", False),
    }
    # optobal's first default scenario (rod 1 m, 6 kg, centred): every controller survives
    # the moderate level there, so each run simulates the whole 3 s (a fall ends a run early)
    scenario = dict(duration_s=3.0, **PREVIOUS_DEFAULT)
    run_impact(Scenario.at_level("blind", args.level, **scenario))  # warm: cache, model
    samples: dict[str, list] = {name: [] for name in variants}
    for _ in range(args.repeats):
        for name, (controller, overlap) in variants.items():
            r = run_impact(
                Scenario.at_level(controller, args.level, **scenario), overlap_render=overlap
            )
            samples[name].append((r.wall_time_s / float(r.trace.time_s[-1]), r))

    med = lambda xs: float(np.median(xs)) * 1e6  # noqa: E731
    per_step = med(tick) / TICK_STEPS + med(sea_law)
    print(f"machine: {platform.machine()}, Python {platform.python_version()}")
    print("| quantity | median |")
    print("|---|---|")
    print(f"| physics step (mj_step) | {med(physics):.0f} us |")
    print(f"| supervisor tick (every {TICK_STEPS} steps: state, energy, modes, gains) "
          f"| {med(tick):.0f} us |")
    print(f"| SEA law eq. 5 (every step) | {med(sea_law):.0f} us |")
    print(f"| control per physics step (tick / {TICK_STEPS} + SEA law) | {per_step:.0f} us "
          f"({per_step / med(physics):.2f}x the physics step) |")
    print(f"| Pinocchio contact-consistent gravity (at each reference change) "
          f"| {med(t_pin):.0f} us |")
    for name, rows in samples.items():
        ratios = sorted(x for x, _ in rows)
        r = rows[0][1]
        extra = ""
        if r.perception is not None and r.perception.camera is not None:
            p = r.perception
            extra = (f"; render {1e3 * p.render_s / max(p.frames, 1):.1f} ms/frame, perception "
                     f"{1e3 * p.perception_s / max(p.frames, 1):.1f} ms/frame, main thread "
                     f"waited {p.wait_s:.2f} s")
        print(f"| {name} run, {args.level}, 3 s: wall / sim (median of {len(ratios)}) | "
              f"{statistics.median(ratios):.2f} (range {ratios[0]:.2f}-{ratios[-1]:.2f}){extra} |")
    thread = statistics.median(x for x, _ in samples["vision (render thread)"])
    inline = statistics.median(x for x, _ in samples["vision (render inline)"])
    print(f"| vision inline / render thread | {inline / thread:.2f}x |")
    print(f"load average at the end: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
