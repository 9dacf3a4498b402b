"""t_res of the E-FSM biped's lean (paper 003 sec. III-C, for our vision variant).

"The time (t_res) taken ... to move ... from rest to a predefined position ... could be
computed beforehand via simulations": the robot stands (task ``stand``, no ball) for
`SETTLE_S`, then its CoM task is shifted by the full lean toward `direction`
(`lean.plan_lean` for a ball no lean can match, so the target is the front margin), and
t_res is the time from the lean's start until the capture point along the approach,
x + x' / omega (eq. 2 on that axis), is within `T_RES_TOLERANCE_M` of the lean's target
and stays there to the end of `WINDOW_S`. The capture point is what the knob moves (the
CoM follows it; `lean.py`); the full lean is the longest, so a smaller one is reached
sooner (t_res is conservative: the trigger fires earlier).

The loop is the walk's (`run_episode`, the controller before ``mj_step1``); the result is
cached per process and direction (`t_res_s`): a sweep worker measures it once.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import mujoco
import numpy as np

from optobal.control.episode import run_episode
from optobal.controllers.biped_efsm.controller import EfsmWalkingController, FootstepPlan
from optobal.controllers.biped_efsm.lean import LeanPlan, plan_lean, support_extent
from optobal.controllers.biped_efsm.params import EfsmParams, WbcParams
from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.controllers.biped_efsm.world import WalkWorld
from optobal.errors import OptobalError
from optobal.robots import biped_efsm as facts
from optobal.runs.disturbance import azimuth_direction
from optobal.runs.units import GRAVITY_M_S2

#: Standing before the lean starts [s]: the home keyframe's CoM settles within ~0.5 s
#: (1 mm of the sole centre from 0.5 s on, measured).
SETTLE_S = 1.0
#: How long the lean is watched [s]: the lean's phase 1 plans 0.22 s, the CoM's approach
#: of phase 2 a few 1 / omega = 0.31 s.
WINDOW_S = 1.5
#: The capture point within this of the target counts as reached [m]: the humanoid's
#: `lean_reached_m` (1 cm).
T_RES_TOLERANCE_M = 0.01
#: A ball no lean matches, for the full lean [kg, m/s] (dv = 2 m v / (m + M) = 10 m/s).
_FULL_LEAN_BALL = (1.0e6, 5.0)


class CalibrationError(OptobalError):
    """The lean was not reached within the calibration window."""


def omega_of(ctrl: EfsmWalkingController) -> float:
    """The LIPM's omega = sqrt(g / z_m0) of the controller's CoM height [1/s]."""
    return math.sqrt(GRAVITY_M_S2 / ctrl.z_m0)


def stand_controller(scenario: WalkScenario) -> EfsmWalkingController:
    """The paper controller of a standing scenario, as `walk.run_walk` builds it."""
    efsm = dataclasses.replace(EfsmParams(), use_epsilon=scenario.use_epsilon, r_m=scenario.r_m)
    plan = FootstepPlan(n_steps=scenario.steps, step_length_m=scenario.step_length_m)
    return EfsmWalkingController(efsm, WbcParams(), plan, scenario.controller)


def world_plan(
    world: WalkWorld, ctrl: EfsmWalkingController, start_s: float, impact_s: float,
    direction: np.ndarray, ball_mass_kg: float, ball_speed_m_s: float,
) -> LeanPlan:  # fmt: skip
    """The lean from the robot's present CoM (the controller's last period) and soles."""
    soles = [
        (world.sole_position(s), world.data.site_xmat[world.sole[s]].reshape(3, 3))
        for s in facts.SIDES
    ]
    return plan_lean(
        start_s, impact_s, float(direction @ ctrl.period.com), support_extent(soles, direction),
        ball_mass_kg, ball_speed_m_s, facts.ROBOT_MASS_KG, omega_of(ctrl), direction,
    )  # fmt: skip


class _Lean:
    """The hooks of one calibration lean (module docstring)."""

    def __init__(self, world: WalkWorld, ctrl: EfsmWalkingController, direction: np.ndarray):
        self.world, self.ctrl, self.direction = world, ctrl, direction
        self.plan: LeanPlan | None = None
        self.origin_m = math.nan  # the CoM along the direction when the lean starts [m]
        self.t: list[float] = []
        self.com: list[float] = []

    def tick(self, i: int) -> None:
        self.state = self.world.state()
        t = self.state.time_s
        if self.plan is None and t >= SETTLE_S:
            self.origin_m = float(self.direction @ self.ctrl.period.com)
            self.plan = world_plan(self.world, self.ctrl, t, math.inf, self.direction,
                                   *_FULL_LEAN_BALL)  # fmt: skip
        if self.plan is not None:
            self.ctrl.com_shift = self.plan.shift(t)

    def actuate(self, i: int) -> None:
        self.world.actuate(self.ctrl.step(self.state))
        self.t.append(self.state.time_s)
        self.com.append(float(self.direction @ self.ctrl.period.com))

    def physics(self) -> None:
        mujoco.mj_step1(self.world.model, self.world.data)
        mujoco.mj_step2(self.world.model, self.world.data)


def measure_t_res(direction: np.ndarray) -> float:
    """t_res of the full lean toward the unit vector `direction` [s] (module docstring)."""
    scenario = WalkScenario(task="stand", disturbance="none", duration_s=SETTLE_S + WINDOW_S)
    world = WalkWorld(scenario)
    ctrl = stand_controller(scenario)
    ctrl.reset(world.state(), world.setup())
    lean = _Lean(world, ctrl, np.asarray(direction, dtype=float))
    run_episode(lean, dt=float(world.model.opt.timestep), duration_s=scenario.duration_s)
    t, x = np.array(lean.t), np.array(lean.com)
    cp = x + np.gradient(x, t) / omega_of(ctrl)
    plan = lean.plan
    outside = np.flatnonzero(np.abs(cp - (lean.origin_m + plan.distance_m)) > T_RES_TOLERANCE_M)
    if outside.size == 0 or outside[-1] + 1 >= t.size:
        raise CalibrationError(
            f"the lean of {plan.distance_m:.3f} m toward {direction} was not reached within "
            f"{T_RES_TOLERANCE_M} m in {WINDOW_S} s"
        )
    return float(t[outside[-1] + 1] - plan.start_s)


@functools.cache
def t_res_s(azimuth_deg: float) -> float:
    """`measure_t_res` toward `azimuth_deg`, once per process."""
    return measure_t_res(azimuth_direction(azimuth_deg))
