"""t_res of the vision variant (paper 003 eq. 16-17): this robot's own reaction time.

`reaction_time_s(azimuth_deg)` stands the biped in its ``home`` keyframe on the flat
floor (no ball, no joint noise), lets it settle `CALIBRATION_SETTLE_S`, starts the lean
the trigger would start (`lean.lean_target` at its clamp, toward a ball from
`azimuth_deg`: eq. 14 saturates there for every protocol level, `params`), and measures
the time until the CoM and its capture point are both within `LEAN_REACHED_M` of the
lean (`CALIBRATION_TIMEOUT_S` if never). Cached: a worker measures it once per azimuth.
`calibrate_lean` returns the run's trace for tests and notes.
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import mujoco
import numpy as np

from optobal.control.episode import run_episode
from optobal.robots import biped_force_distribution as facts
from optobal.runs.disturbance import azimuth_direction
from optobal.runs.units import GRAVITY_M_S2

from .lean import lean_target
from .params import CALIBRATION_SETTLE_S, CALIBRATION_TIMEOUT_S, LEAN_REACHED_M
from .state import StateReader
from .vision import VisionForceDistributionController

#: A ball that saturates eq. 14 (any ball does, `params.IMPACT_STIFFNESS_N_PER_M`): the
#: calibration asks for the clamp, whatever the level.
_SATURATING_BALL = (1.0, 1.0)  # mass [kg], speed [m/s]


class LeanCalibration(NamedTuple):
    """One calibration run: t_res [s], the lean asked for along the approach [m], and the
    trace (time [s], CoM along the approach [m], capture point along it [m], measured ZMP
    along it [m]; support frame, from the lean's start)."""

    t_res_s: float
    lean_m: float
    time_s: np.ndarray
    com_m: np.ndarray
    capture_m: np.ndarray
    zmp_m: np.ndarray


class _Calibration:
    """The episode hooks of one calibration run (`run_episode`)."""

    def __init__(self, direction: np.ndarray) -> None:
        self.model = model = mujoco.MjModel.from_xml_path(str(facts.SCENE_XML))
        self.data = data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key(facts.HOME_KEY).id)
        mujoco.mj_forward(model, data)
        self.reader = StateReader(model)
        self.controller = VisionForceDistributionController()
        self.controller.reset(self.reader.read(data), model)
        self.u = direction
        self.omega = 0.0
        self.target = math.nan
        self.rows: list[tuple[float, float, float, float]] = []

    def tick(self, i: int) -> None:
        state = self.reader.read(self.data)
        com = state.com_m - state.support_origin_m
        along = float(com[:2] @ self.u[:2])
        if self.controller.plan is None and state.time_s >= CALIBRATION_SETTLE_S:
            self.target = lean_target(along, along, float(com[2]), *_SATURATING_BALL, self.u)
            shift = (self.target - along) * np.array([self.u[0], self.u[1], 0.0])
            self.controller.lean_to(state.time_s, math.inf, shift)
            self.omega = math.sqrt(GRAVITY_M_S2 / float(com[2]))
        self.command = self.controller.step(state)
        if self.controller.plan is not None:
            zmp = self.controller.latest.zmp_measured_m
            capture = along + float(state.com_velocity_m_s[:2] @ self.u[:2]) / self.omega
            self.rows.append((state.time_s, along, capture, float(zmp @ self.u[:2])))

    def actuate(self, i: int) -> None:
        self.data.ctrl[:] = self.command

    def physics(self) -> None:
        mujoco.mj_step2(self.model, self.data)
        mujoco.mj_step1(self.model, self.data)


def calibrate_lean(azimuth_deg: float = 0.0) -> LeanCalibration:
    """One calibration run (module docstring)."""
    run = _Calibration(azimuth_direction(azimuth_deg))
    mujoco.mj_step1(run.model, run.data)
    run_episode(
        run,
        dt=float(run.model.opt.timestep),
        duration_s=CALIBRATION_SETTLE_S + CALIBRATION_TIMEOUT_S,
    )
    t, com, capture, zmp = (np.array(c) for c in zip(*run.rows, strict=True))
    reached = (np.abs(com - run.target) <= LEAN_REACHED_M) & (
        np.abs(capture - run.target) <= LEAN_REACHED_M
    )
    start = float(t[0])
    t_res = float(t[np.flatnonzero(reached)[0]] - start) if reached.any() else CALIBRATION_TIMEOUT_S
    return LeanCalibration(t_res, run.target - com[0], t - start, com, capture, zmp)


@functools.cache
def reaction_time_s(azimuth_deg: float = 0.0) -> float:
    """t_res for a ball from `azimuth_deg`: `calibrate_lean`'s, measured once per worker."""
    return calibrate_lean(azimuth_deg).t_res_s
