"""Optical impedance balancing (paper 003) as a `BalanceController`: vision, oracle, blind.

The supervisor (`supervisor.py`, sections III-IV) decides the mode; this module composes
the parts that turn modes into SEA references (eq. 5):
- the lean planner (`lean_planner.py`): the lean target from the elastic-collision
  velocity of eq. 12-14 in capture-point form, approached along a LIPM-shaped reference;
- the stiffness schedule (`stiffness_schedule.py`): the band [k_P,min, k_P,max]
  (eq. 7, 20-27) distributed by W_K (eq. 23), the stiffness-rise gate (eq. 19) and the
  eq. 10 rate limit, damping from the gains (eq. 20, 28-29);
- the energy monitor (`energy_monitor.py`): V_T (eq. 8) and its sign E_SGN (eq. 18),
  re-referenced whenever the reference or the gains move.
The runner feeds ball estimates through `observe` (a `BallAwareController`); each `step`
runs the supervisor tick when one is due and returns the present reference.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from optobal.balance.config import SchemeConfig
from optobal.balance.energy_monitor import EnergyMonitor
from optobal.balance.lean_planner import LeanPlanner, lean_error
from optobal.balance.stiffness_schedule import StiffnessSchedule
from optobal.balance.supervisor import Mode, Posture, Supervisor, SupervisorConfig, Threat
from optobal.control.base import BalanceController, ImpactGeometry, ObjectModel
from optobal.control.sea import JointReference, spring_equilibrium_theta
from optobal.errors import ConfigError
from optobal.model import RobotModel
from optobal.model.reduction import DoubleSupport
from optobal.robots import coman
from optobal.sim.state import RobotState
from perception.prediction import threat as path_threat
from perception.prediction import time_to_plane_model
from perception.tracker import BallEstimate

__all__ = [
    "ImpactGeometry",
    "ObjectModel",
    "OpticalImpedanceController",
    "SchemeConfig",
    "Telemetry",
    "TresLookup",
    "lean_error",
]

TresLookup = Callable[[NDArray[np.float64]], float]


class _Setpoint(NamedTuple):
    """The reference's SEA side (12,) each: q_d, the hold torques, and the rotor positions
    theta_d = q_d + K^-1 tau_hold at which the springs hold q_d."""

    q_d: NDArray[np.float64]
    tau_hold: NDArray[np.float64]
    theta_d: NDArray[np.float64]


@dataclass
class Telemetry:
    mode: str = "idle"
    k_p_sagittal_mean: float = 0.0
    v_t_j: float = 0.0
    e_sgn: int = 0
    lean_target_x: float = math.nan
    eq14_target_x: float = math.nan
    t_b_s: float = math.nan


class OpticalImpedanceController(BalanceController):
    """Paper 003's scheme. vision/oracle differ only in where estimates come from (the
    runner feeds `observe`); blind gets none. `reset` builds the stiffness schedule and the
    lean planner of the standing robot."""

    def __init__(
        self,
        name: str,
        vision: bool,
        t_res: TresLookup | None = None,
        config: SchemeConfig | None = None,
        supervisor_config: SupervisorConfig | None = None,
    ) -> None:
        self.name = name
        self.vision = vision
        self.config = config or SchemeConfig()
        self.supervisor = Supervisor(supervisor_config or SupervisorConfig(), vision=vision)
        if vision and t_res is None:
            raise ConfigError(f"controller {name!r} needs a t_res calibration (see `calibrate`)")
        self._t_res = t_res
        self.geometry: ImpactGeometry | None = None
        self.object: ObjectModel | None = None
        self.telemetry_now = Telemetry()
        self.gain_log: list[tuple[float, str, float]] = []  # (time, mode, mean sagittal K_P)
        self.energy = EnergyMonitor(
            self.config.energy_period_s, self.supervisor.config.energy_deadband_j
        )
        self.schedule: StiffnessSchedule | None = None  # by `reset`
        self.planner: LeanPlanner | None = None  # by `reset`
        self._k_spring = np.array([coman.spring_stiffness(j) for j in coman.SEA_JOINTS])
        self._setpoint: _Setpoint | None = None
        self._joint_ref: JointReference | None = None  # of the setpoint and gains; None: due
        self._next_tick_s = -math.inf

    # --- what the run report reads --------------------------------------------------------
    @property
    def uses_ball_estimates(self) -> bool:
        """`BallAwareController`: vision and oracle take estimates, blind does not."""
        return self.vision

    @property
    def ds(self) -> DoubleSupport:
        return self.planner.ds

    @property
    def lean_target_xy(self) -> NDArray[np.float64] | None:
        return self.planner.target_xy if self.planner is not None else None

    @property
    def alpha(self) -> float:
        return self.schedule.alpha

    @property
    def k_scalar_min(self) -> float:
        return self.schedule.k_scalar_min

    @property
    def k_scalar_nominal(self) -> float:
        return self.schedule.k_scalar_nominal

    @property
    def k_min_reached_s(self) -> float:
        return self.schedule.k_min_reached_s

    # --- setup ----------------------------------------------------------------------------
    def configure(self, geometry: ImpactGeometry, obj: ObjectModel) -> None:
        self.geometry, self.object = geometry, obj

    def reset(self, state: RobotState, model: RobotModel) -> NDArray[np.float64]:
        ds = DoubleSupport(model, state.q, state.base_position, state.base_quat_wxyz)
        deadband = self.supervisor.config.energy_deadband_j
        self.schedule = StiffnessSchedule(self.config, ds, self._k_spring, deadband)
        self.planner = LeanPlanner(self.config, ds)
        self.energy.reset()
        self._setpoint = None
        self._apply_reference(self.planner.stop(), state)
        self._next_tick_s = -math.inf
        return self._setpoint.tau_hold.copy()  # the preload: the caller may keep it

    def force_lean(self, target_xy: NDArray[np.float64], state: RobotState) -> None:
        """Calibration: lean now toward `target_xy` with the nominal gains."""
        self.planner.force(target_xy)
        self._apply_reference(self.planner.start(state.time_s), state)

    # --- inputs ---------------------------------------------------------------------------
    def observe(self, time_s: float, estimate: BallEstimate | None, state: RobotState) -> None:
        """A ball estimate delivered at `time_s` (after the perception latency), with the
        robot's state at that moment."""
        if not self.vision or self.geometry is None:
            return
        sup = self.supervisor
        if estimate is None:
            sup.on_threat(time_s, None)
            return
        if not sup.predicts:  # after the impact: no prediction needed
            self.telemetry_now.t_b_s = math.inf
            sup.on_threat(time_s, Threat(math.inf, math.inf, False))
            return
        threat = self._threat(time_s, estimate, state)
        before = sup.mode
        sup.on_threat(time_s, threat)
        if before is not Mode.LEANING and sup.mode is Mode.LEANING:
            self._apply_reference(self.planner.start(time_s), state)

    def _threat(self, time_s: float, estimate: BallEstimate, state: RobotState) -> Threat:
        """t_B (eq. 15), t_res of the planned lean and the threat test for one estimate."""
        c, g = self.config, self.geometry
        reaches = path_threat(estimate, state.com, c.threat_radius_m, c.threat_horizon_s)
        # eq. 15 with the estimator's own motion model (constant acceleration, or the
        # tracked pendulum for the 'pendulum' estimator)
        crossing = time_to_plane_model(estimate, g.contact_plane_point, g.direction)
        t_b = math.inf
        if crossing is not None:
            # from now, not from the stamp; a crossing predicted inside the latency (the
            # ball reaches the plane before its estimate arrives) is an impact now: 0
            t_b = max(0.0, crossing.time_s - (time_s - estimate.stamp_s))
        planner = self.planner
        if self.supervisor.mode in (Mode.IDLE, Mode.TRACKING):
            t = self.telemetry_now
            t.lean_target_x, t.eq14_target_x = planner.plan(
                estimate, crossing, g, self.object, state
            )
        t_res = (
            self._t_res(planner.target_xy - self.ds.home.com[:2])
            if (planner.target_xy is not None and self._t_res is not None)
            else math.inf
        )
        self.telemetry_now.t_b_s = t_b
        return Threat(t_b, t_res, bool(reaches and crossing is not None))

    # --- the control step -----------------------------------------------------------------
    def step(self, state: RobotState) -> JointReference:
        assert self.schedule is not None and self._setpoint is not None, "reset() first"
        t = state.time_s
        if t >= self._next_tick_s:
            self._next_tick_s = t + self.config.tick_s - 1e-9
            self._tick(state)
        if self._joint_ref is None:  # the SEA law computes its feed-forward once per object
            gains, sp = self.schedule.gains, self._setpoint
            self._joint_ref = JointReference(sp.q_d, gains.k_p, gains.k_d, sp.tau_hold)
        return self._joint_ref

    def _tick(self, state: RobotState) -> None:
        """The supervisor tick: energy sample, supervisor, reference, gains, telemetry."""
        sup, planner, schedule = self.supervisor, self.planner, self.schedule
        t = state.time_s
        sp = self._setpoint
        e_sgn = self.energy.sample(state, sp.theta_d, schedule.gains.k_p, sp.tau_hold)
        if e_sgn is None:
            e_sgn = 0
        else:
            self.telemetry_now.v_t_j, self.telemetry_now.e_sgn = self.energy.v_t_j, e_sgn
        lean_err = planner.error(state)
        posture_before = sup.posture
        if not planner.forced:
            v_xy = state.com_velocity[:2]
            # |v_xy| as np.linalg.norm computes it (sqrt of the dot), without its dispatch
            sup.on_tick(t, e_sgn, lean_err, math.sqrt(v_xy.dot(v_xy)), schedule.restored)
        if sup.posture is not posture_before:
            leaning = sup.posture is Posture.LEAN
            self._apply_reference(planner.start(t) if leaning else planner.stop(), state)
        elif planner.leaning:
            self._apply_reference(planner.follow(t), state)
        k_before = schedule.gains.k_p
        sp = self._setpoint
        settled = sup.mode is Mode.SETTLED
        if schedule.update(
            sup.stiffness, settled, state, sp.theta_d, sp.tau_hold, self.energy.last_e_sgn
        ):
            self._joint_ref = None
            self.energy.rebook_gains(state.theta, sp.theta_d, k_before, schedule.gains.k_p)
        mode = str(sup.mode)
        self.telemetry_now.mode = mode
        self.telemetry_now.k_p_sagittal_mean = schedule.gains.drive_k_p_mean
        if not self.gain_log or self.gain_log[-1][1] != mode:
            self.gain_log.append((t, mode, self.telemetry_now.k_p_sagittal_mean))

    def _apply_reference(
        self, reference: tuple[NDArray[np.float64], NDArray[np.float64]], state: RobotState
    ) -> None:
        """Set the reference (q_d, tau_hold); V_T is re-referenced (not restarted): its jump
        from the new reference, at the present state, is booked so E_SGN sees only the
        dynamics."""
        q_d, tau_hold = (np.asarray(a, dtype=np.float64) for a in reference)
        old = self._setpoint
        self._setpoint = _Setpoint(
            q_d, tau_hold, spring_equilibrium_theta(q_d, tau_hold, self._k_spring)
        )
        self._joint_ref = None
        if old is not None and self.energy.sampling:
            new, k_p, h = self._setpoint, self.schedule.gains.k_p, self.energy.energy
            before = h(state, old.theta_d, k_p, old.tau_hold)
            self.energy.rebook(h(state, new.theta_d, k_p, new.tau_hold) - before)

    def telemetry(self) -> dict[str, float]:
        t = self.telemetry_now
        return {"k_p_mean": t.k_p_sagittal_mean, "v_t_j": t.v_t_j, "e_sgn": float(t.e_sgn)}
