"""The lean planner of paper 003: where to lean (eq. 12-14, capture-point form) and how.

Eq. 12-14 as printed (`impact.predict_impact`, kept in telemetry as the eq. 14 target)
saturate at the polygon edge for any realistic K_s: a ~20 ms contact gives a_CoM of tens of
m/s^2, so the lean would not depend on the impact, and a full lean that no impact stops
throws this robot over its toes (see `SchemeConfig.lean_margin_m`). The target is therefore
taken in the capture-point form of the same LIPM balance condition: after the impact the
CoM velocity changes by the elastic-collision value dv = 2 m_o v / (m_o + M) (as eq. 12-14
assume), which moves the capture point back by dv / omega; the lean puts the CoM far enough
toward the ball that this capture point stays `capture_margin_m` inside the back edge:
x_CoM >= back + margin + dv / omega, never behind the balanced posture and at most
`lean_margin_m` from the front edge.

The reference then moves from the balanced posture to the lean posture along the
time-optimal LIPM profile with a bounded CoP (`lipm_lean_fraction`), not as a step; the
hold torques (contact-consistent gravity, eq. 5's u_gc) move with it.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from optobal.balance.config import SchemeConfig
from optobal.control.base import ImpactGeometry, ObjectModel
from optobal.control.impact import predict_impact
from optobal.model.reduction import DoubleSupport, Posture
from optobal.robots import coman
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.state import RobotState
from perception.prediction import PlaneCrossing
from perception.tracker import BallEstimate

N_SEA = len(coman.SEA_JOINTS)

#: A new lean target closer than this to the present one keeps the present one [m].
RETARGET_M = 2e-3


def lipm_lean_fraction(t_s: float, distance_m: float, omega: float, push_m: float) -> float:
    """Share s in [0, 1] of a lean of `distance_m` that the CoM reference has covered `t_s`
    after the trigger: the time-optimal shape of the linear inverted pendulum with a bounded
    CoP (x'' = omega^2 (x - p)).

    Phase 1 puts the CoP `push_m` behind the start (x = push (cosh(omega t) - 1)), so the
    capture point x + x'/omega runs toward the target; when it gets there (t1 =
    ln(1 + D / push) / omega) phase 2 holds the CoP under the target and the CoM converges
    to it (x = D + (x1 - D) e^(-omega (t - t1))) without overshoot. Measured standing, a
    step of the reference instead throws the CoM over the toe for a 5 cm lean.
    """
    if t_s <= 0.0 or distance_m <= 0.0:
        return 0.0
    t1 = math.log(1.0 + distance_m / push_m) / omega
    if t_s <= t1:
        x = push_m * (math.cosh(omega * t_s) - 1.0)
    else:
        x1 = push_m * (math.cosh(omega * t1) - 1.0)
        x = distance_m + (x1 - distance_m) * math.exp(-omega * (t_s - t1))
    return min(max(x / distance_m, 0.0), 1.0)


def lean_error(state: RobotState, target_xy: NDArray[np.float64]) -> float:
    """max(|CoM - target|, |capture point - target|) on the ground [m]; the capture point
    x + v / omega, omega = sqrt(g / z_CoM) (LIPM), says where the CoM would come to rest."""
    omega = math.sqrt(GRAVITY_M_S2 / max(float(state.com[2]), 1e-3))
    com = state.com[:2]
    cp = com + state.com_velocity[:2] / omega
    return float(max(np.linalg.norm(com - target_xy), np.linalg.norm(cp - target_xy)))


class LeanPlanner:
    """The lean target and the SEA reference (q_d, tau_hold) of the robot standing in `ds`."""

    def __init__(self, config: SchemeConfig, ds: DoubleSupport) -> None:
        self.config = config
        self.ds = ds
        self._omega = math.sqrt(GRAVITY_M_S2 / float(ds.home.com[2]))  # LIPM of the balanced CoM
        self.home_hold = self.hold(ds.home)
        self.home_hold.flags.writeable = False  # shared by every balanced reference
        self.target_xy: NDArray[np.float64] | None = None  # CoM target on the ground [m]
        self.posture: Posture | None = None  # the lean posture of `target_xy`
        self.forced = False  # calibration: leaning toward a given target (`force`)
        self.start_s: float | None = None  # when the present lean started; None: balanced
        self._leaning: Posture | None = None  # the lean posture the reference approaches
        self._lean_hold: NDArray[np.float64] | None = None  # its hold torques
        self._distance_m = 0.0  # |target - balanced CoM| of the present lean

    @property
    def leaning(self) -> bool:
        return self.start_s is not None

    def hold(self, posture: Posture) -> NDArray[np.float64]:
        """Contact-consistent gravity torques (12,) that hold `posture` [N m] (eq. 5)."""
        return self.ds.model.contact_consistent_gravity(posture.q_pin)[:N_SEA]

    def error(self, state: RobotState) -> float:
        """`lean_error` from the target; inf without one."""
        return lean_error(state, self.target_xy) if self.target_xy is not None else math.inf

    def plan(
        self,
        estimate: BallEstimate,
        crossing: PlaneCrossing | None,
        geometry: ImpactGeometry,
        obj: ObjectModel,
        state: RobotState,
    ) -> tuple[float, float]:
        """The CoM target along the approach from the predicted impact (module docstring);
        returns (its x, the x of eq. 14 as printed) for telemetry [m]. A target within
        `RETARGET_M` of the present one keeps it (and its posture)."""
        c = self.config
        d = geometry.direction
        speed = float(max(0.0, -(crossing.velocity @ d))) if crossing is not None else 0.0
        accel = float(max(0.0, -(estimate.acceleration @ d)))
        home = self.ds.home.com
        cop = state.cop if np.isfinite(state.cop).all() else state.com
        support = state.support_polygon if len(state.support_polygon) else np.zeros((1, 2))
        polygon = support @ d[:2]
        back, front = float(polygon.min()), float(polygon.max())
        pred = predict_impact(
            obj.mass_kg,
            speed,
            accel,
            self.ds.model.total_mass,
            c.impact_stiffness_n_per_m,
            float(cop[:2] @ d[:2]),
            float(home[2]),
            (back, front),
            c.lean_margin_m,
        )
        along_home = float(home[:2] @ d[:2])
        needed = back + c.capture_margin_m + pred.com_velocity_mps / self._omega
        x_target = min(max(needed, along_home), front - c.lean_margin_m)
        target = home[:2] + (x_target - along_home) * d[:2]
        if self.target_xy is None or np.linalg.norm(target - self.target_xy) > RETARGET_M:
            self.target_xy = target
            self.posture = self.ds.lean_posture(target)
        return float(target[0]), float(home[0] + (pred.target.x_com - along_home) * d[0])

    def force(self, target_xy: NDArray[np.float64]) -> None:
        """Calibration: the target is `target_xy`, whatever the ball (`start` leans)."""
        self.target_xy = np.asarray(target_xy, dtype=np.float64)
        self.forced = True
        self.posture = self.ds.lean_posture(self.target_xy)

    def start(self, time_s: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Start the lean toward `posture` at `time_s`: the reference (q_d, tau_hold) is the
        balanced one until `follow` moves it."""
        assert self.posture is not None and self.target_xy is not None, "no lean target"
        self.start_s = time_s
        self._leaning = self.posture
        self._lean_hold = self.hold(self.posture)
        self._distance_m = float(np.linalg.norm(self.target_xy - self.ds.home.com[:2]))
        return self.ds.home.q_sea, self.home_hold

    def follow(self, time_s: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The reference (q_d, tau_hold) along the LIPM lean profile at `time_s`."""
        assert self.start_s is not None and self._leaning is not None, "not leaning"
        s = lipm_lean_fraction(
            time_s - self.start_s, self._distance_m, self._omega, self.config.lean_push_m
        )
        home, lean = self.ds.home, self._leaning
        return (
            home.q_sea + s * (lean.q_sea - home.q_sea),
            self.home_hold + s * (self._lean_hold - self.home_hold),
        )

    def stop(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Back to the balanced posture: its reference (q_d, tau_hold)."""
        self.start_s = None
        return self.ds.home.q_sea.copy(), self.home_hold
