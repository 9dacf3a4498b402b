#!/usr/bin/env python
"""Step cost of paper 000's decoupling against a QP distribution of the same wrench.

Paper 000's claim: the six-dimensional decoupling needs "only a 6x6 matrix inverse"
per control period, no iterations. This benchmark records the stance inputs of a real
trot (stance-foot positions in {B}, the eq. 3 wrench, the passive axis) and, on exactly
those inputs, times

- decoupling: M1 (eq. 6), the amendment (eq. 10-11 or 31) and the solve (eq. 9);
- QP: the standard quadruped force distribution over the same two stance feet,
  min ||M1 F - w||^2_W + alpha ||F||^2 subject to F_z >= f_min and the linearised
  friction cone |F_x|, |F_y| <= mu F_z, solved by OSQP (setup once, then per step an
  update of P and q and a warm-started solve, the way a controller would use it);
- the whole controller step (reading the typed state from MuJoCo + kinematics +
  decoupling + swing VMC).

    python benchmarks/quadruped_decoupling_speed.py [--steps 2000]

Prints a markdown table (median and 90th percentile per call, and the ratio).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import mujoco
import numpy as np

from optobal.controllers.quadruped_decoupling import decoupling as dc
from optobal.controllers.quadruped_decoupling.controller import DecouplingTrotController
from optobal.controllers.quadruped_decoupling.params import DIAGONALS
from optobal.controllers.quadruped_decoupling.state import StateReader
from optobal.robots.quadruped_decoupling import SCENE_XML, START_KEY

MU = 0.6  # friction coefficient of the QP's cone (a common conservative choice)
F_MIN_N = 5.0  # minimum normal force per stance foot [N]
ALPHA = 1e-4  # force regulariser (makes the 6x6 Hessian definite despite M1's rank 5)
WRENCH_WEIGHTS = np.array([1.0, 1.0, 1.0, 10.0, 10.0, 10.0])  # torques matter more


def record_inputs(steps: int) -> tuple[list, float]:
    """Run the RIC trot from the start keyframe; returns per-step stance inputs and the
    median cost of one full controller step [s]."""
    model = mujoco.MjModel.from_xml_path(str(SCENE_XML))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(START_KEY).id)
    mujoco.mj_forward(model, data)
    reader = StateReader(model)
    ctl = DecouplingTrotController(0.5, ric=True)
    ctl.reset(reader.read(data), reader.home_joint_angles(model))
    actuators = reader.actuators.reshape(-1)
    inputs, costs = [], []
    for _ in range(steps):
        mujoco.mj_step1(model, data)
        t0 = time.perf_counter()
        state = reader.read(data)
        data.ctrl[actuators] = ctl.step(state)
        costs.append(time.perf_counter() - t0)
        tl = ctl.last
        feet, _, _ = ctl.feet_in_body(state)
        i, j = DIAGONALS[tl.stance]
        contact = feet - np.array([0.0, 0.0, ctl.geometry.foot_radius_m])
        inputs.append((contact[i].copy(), contact[j].copy(), tl.wrench_desired.copy(),
                       "y" if tl.intervening else "x"))  # fmt: skip
        mujoco.mj_step2(model, data)
    return inputs, statistics.median(costs)


def time_calls(fn, inputs, repeat: int = 3) -> list[float]:
    best = None
    for _ in range(repeat):
        per = []
        for args in inputs:
            t0 = time.perf_counter()
            fn(*args)
            per.append(time.perf_counter() - t0)
        best = per if best is None or statistics.median(per) < statistics.median(best) else best
    return best


class QpDistribution:
    """The OSQP force distribution over two stance feet, set up once."""

    def __init__(self) -> None:
        import osqp
        from scipy import sparse

        self._sparse = sparse
        a = np.zeros((10, 6))  # friction pyramid (4 per foot) and f_z >= f_min (1 per foot)
        for k in range(2):
            x, y, z = 3 * k, 3 * k + 1, 3 * k + 2
            r = 5 * k
            a[r, [x, z]] = [1.0, -MU]
            a[r + 1, [x, z]] = [-1.0, -MU]
            a[r + 2, [y, z]] = [1.0, -MU]
            a[r + 3, [y, z]] = [-1.0, -MU]
            a[r + 4, z] = 1.0
        lower = np.tile([-np.inf] * 4 + [F_MIN_N], 2)
        upper = np.tile([0.0] * 4 + [np.inf], 2)
        p0 = sparse.triu(np.ones((6, 6)), format="csc")  # full upper pattern, fixed
        self._triu = np.triu_indices(6)
        order = np.lexsort((self._triu[0], self._triu[1]))  # CSC: column-major upper part
        self._rows, self._cols = self._triu[0][order], self._triu[1][order]
        self.solver = osqp.OSQP()
        self.solver.setup(P=p0, q=np.zeros(6), A=sparse.csc_matrix(a), l=lower, u=upper,
                          verbose=False, eps_abs=1e-6, eps_rel=1e-6, polish=False,
                          warm_start=True)  # fmt: skip

    def solve(self, foot_i, foot_j, wrench, passive=None) -> np.ndarray:
        m1 = dc.decoupling_matrix(foot_i, foot_j)
        mw = m1 * WRENCH_WEIGHTS[:, None]
        hess = m1.T @ mw + ALPHA * np.eye(6)
        self.solver.update(Px=hess[self._rows, self._cols], q=-(mw.T @ wrench))
        return self.solver.solve().x


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="recorded control steps")
    args = parser.parse_args(argv)
    inputs, step_cost = record_inputs(args.steps)
    qp = QpDistribution()
    dec = time_calls(dc.ground_reaction_forces, inputs)
    qpt = time_calls(qp.solve, inputs)
    # Same inputs, same wrench: how far apart are the answers (passive force aside)?
    errs = []
    for fi, fj, w, passive in inputs[:: max(1, len(inputs) // 200)]:
        a = dc.wrench_of_forces(fi, fj, dc.ground_reaction_forces(fi, fj, w, passive))
        b = dc.wrench_of_forces(fi, fj, qp.solve(fi, fj, w))
        errs.append(float(np.abs(a[2:] - b[2:]).max()))

    def us(values: list[float], q: float) -> float:
        return 1e6 * float(np.quantile(values, q))

    print(f"| method | median [us] | p90 [us] |  (n = {len(inputs)} recorded stance inputs)")
    print("|---|---|---|")
    print(f"| decoupling, eq. 6 + 10-11/31 + 9 | {us(dec, 0.5):.1f} | {us(dec, 0.9):.1f} |")
    print(f"| OSQP distribution (update + warm solve) | {us(qpt, 0.5):.1f} | {us(qpt, 0.9):.1f} |")
    print(f"| whole controller step | {1e6 * step_cost:.1f} | - |")
    print(f"\nratio QP / decoupling (median): {np.median(qpt) / np.median(dec):.1f}")
    print(f"max |difference| of F_z, T_x, T_y, T_z between the two: {max(errs):.2g} N / N m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
