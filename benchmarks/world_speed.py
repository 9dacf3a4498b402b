"""World benchmark: physics step, control step, render (one pass vs two), run speed.

    python benchmarks/world_speed.py [--steps 3000] [--frames 40]

Prints a markdown table; paste it into docs/benchmarks.md with the date and machine.
All numbers of one table come from one run, side by side.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from optobal.balance.fixed_gain import fixed_high
from optobal.control.sea import SEAController
from optobal.experiments.runner import robot_model, run_impact
from optobal.experiments.scenario import PREVIOUS_DEFAULT, Scenario
from optobal.robots import coman
from optobal.sim.camera import RGBDCamera
from optobal.sim.scene import PendulumConfig
from optobal.sim.world import World


def _median_us(samples: list[float]) -> float:
    return float(np.median(samples) * 1e6)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--frames", type=int, default=40)
    args = parser.parse_args()

    world = World.pendulum_impact(PendulumConfig(0.13))
    controller = fixed_high()
    world.reset(spring_preload=controller.reset(world.state(), robot_model()))
    sea = SEAController(
        np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS]),
        np.array([coman.torque_limit(j) for j in coman.SEA_JOINTS]),
    )
    model = robot_model()
    physics, state_read, control, pin_gravity = [], [], [], []
    for _ in range(args.steps):
        t0 = time.perf_counter()
        state = world.state()
        t1 = time.perf_counter()
        tau = sea.command(controller.step(state), state.theta, state.dtheta)
        t2 = time.perf_counter()
        q = model.configuration(state.base_position, state.base_quat_wxyz, state.q)
        model.contact_consistent_gravity(q)
        t3 = time.perf_counter()
        world.step(tau)
        t4 = time.perf_counter()
        state_read.append(t1 - t0)
        control.append(t2 - t1)
        pin_gravity.append(t3 - t2)
        physics.append(t4 - t3)

    cam = RGBDCamera(world.model, coman.CAMERA)
    cam.render(world.data)  # warm-up
    one, two = [], []
    for _ in range(args.frames):
        t0 = time.perf_counter()
        cam.render(world.data, single_pass=True)
        t1 = time.perf_counter()
        cam.render(world.data, single_pass=False)
        t2 = time.perf_counter()
        one.append(t1 - t0)
        two.append(t2 - t1)
    cam.close()

    # the first default (rod 1 m, 6 kg, centred): fixed-high survives it, the run lasts 3 s
    scenario = Scenario.at_level("fixed-high", "moderate", duration_s=3.0, **PREVIOUS_DEFAULT)
    run = run_impact(scenario)
    sim_s = float(run.trace.time_s[-1])

    print(f"machine: {platform.processor() or platform.machine()}, {platform.python_version()}")
    print("| quantity | median |")
    print("|---|---|")
    print(f"| physics step (mj_step, 1 ms) | {_median_us(physics):.0f} us |")
    print(f"| state read (World.state: sensors, CoP, polygon) | {_median_us(state_read):.0f} us |")
    print(f"| control step (fixed-gain reference + SEA eq. 5) | {_median_us(control):.0f} us |")
    print(
        f"| Pinocchio contact-consistent gravity (not per step in fixed-gain runs) "
        f"| {_median_us(pin_gravity):.0f} us |"
    )
    print(f"| render RGB+depth, one pass | {np.median(one) * 1e3:.1f} ms |")
    print(f"| render RGB+depth, two passes | {np.median(two) * 1e3:.1f} ms |")
    print(f"| two passes / one pass | {np.median(two) / np.median(one):.2f}x |")
    print(
        f"| 3 s fixed-gain run (no camera): wall / sim | {run.wall_time_s / sim_s:.2f} "
        f"({run.wall_time_s:.1f} s for {sim_s:.1f} s) |"
    )


if __name__ == "__main__":
    main()
