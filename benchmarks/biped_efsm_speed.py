#!/usr/bin/env python
"""Paper 001 controller cost: one E-FSM + OS-WBC control step against one physics step.

    .venv/bin/python benchmarks/biped_efsm_speed.py [--seconds 2.0]

Runs the forward-walking task for --seconds of simulated time and times, per 1 ms
period: MuJoCo's mj_step1 + mj_step2, the whole controller step (reading the state
included), and inside it the
Pinocchio evaluation (CRBA, nonlinear effects, Jacobians) and the contact-dynamics algebra
(A^-1, Lambda_c, W and its eigen-decomposition) for single and double support.
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

from optobal.controllers.biped_efsm import wbc
from optobal.controllers.biped_efsm.controller import EfsmWalkingController, FootstepPlan
from optobal.controllers.biped_efsm.params import EfsmParams
from optobal.controllers.biped_efsm.scenario import R_MODEL_M, WalkScenario
from optobal.controllers.biped_efsm.world import WalkWorld


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seconds", type=float, default=2.0)
    args = ap.parse_args()
    world = WalkWorld(WalkScenario(task="forward", initial_perturbation_rad=0.0))
    model, data = world.model, world.data
    ctrl = EfsmWalkingController(EfsmParams(r_m=R_MODEL_M), plan=FootstepPlan(n_steps=20))
    ctrl.reset(world.state(), world.setup())
    phys, step = [], []
    for _ in range(int(args.seconds / model.opt.timestep)):
        t0 = time.perf_counter()
        mujoco.mj_step1(model, data)
        t1 = time.perf_counter()
        world.actuate(ctrl.step(world.state()))
        t2 = time.perf_counter()
        mujoco.mj_step2(model, data)
        t3 = time.perf_counter()
        phys.append((t1 - t0) + (t3 - t2))
        step.append(t2 - t1)
    dyn = ctrl.dyn
    q, v = dyn.configuration(world.state())
    ev, ss, ds = [], [], []
    for _ in range(300):
        t0 = time.perf_counter()
        kin = dyn.evaluate(q, v)
        t1 = time.perf_counter()
        jc = kin.j_sole["left"]
        wbc.contact_dynamics(kin.a, kin.nle, jc, kin.sole_bias["left"], dyn.s)
        t2 = time.perf_counter()
        jc2 = np.vstack([kin.j_sole["right"], jc])
        jb2 = np.concatenate([kin.sole_bias["right"], kin.sole_bias["left"]])
        wbc.contact_dynamics(kin.a, kin.nle, jc2, jb2, dyn.s)
        t3 = time.perf_counter()
        ev.append(t1 - t0)
        ss.append(t2 - t1)
        ds.append(t3 - t2)

    def line(name: str, x: list[float]) -> str:
        a = np.array(x) * 1e3
        return f"| {name} | {a.size} | {np.median(a):.3f} | {np.percentile(a, 95):.3f} |"

    print("| per 1 ms period | samples | median [ms] | p95 [ms] |")
    print("|---|---|---|---|")
    print(line("physics: mj_step1 + mj_step2", phys))
    print(line("controller step (E-FSM + OS-WBC, total)", step))
    print(line("  Pinocchio evaluation (CRBA, nle, Jacobians, CoM)", ev))
    print(line("  contact dynamics, single support (c = 6)", ss))
    print(line("  contact dynamics, double support (c = 12)", ds))
    print(f"controller / physics = {np.median(step) / np.median(phys):.1f}x; "
          f"real-time factor of the closed loop = "
          f"{1e-3 / (np.median(step) + np.median(phys)):.2f}")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
