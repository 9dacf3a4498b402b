"""The event-based finite-state machine of paper 001 (section III, Table I), pure logic.

All spatial quantities are on the x-axis of the rotating frame O_w (section III-A): origin
at the centre of the supporting sole, x toward the ground projection of the swing foot
(in DS: toward the foot that has just landed), z up. Nothing here knows about MuJoCo or
Pinocchio; the controller computes `FsmInputs` in O_w for each choice of support foot.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from enum import StrEnum

from optobal.controllers.biped_efsm.params import EfsmParams
from optobal.robots.biped_efsm import SIDES, other_side

#: STAND keeps the CoP this fraction of the foot distance away from either sole centre
#: (ours): ~10 % of the weight stays on each foot.
STAND_CLIP_FRACTION = 0.1


class WalkState(StrEnum):
    """E-FSM states. STOP and STAND are ours: the end of the walk (see EventFsm)."""

    SSD = "SSD"  # single support, deceleration
    SSA = "SSA"  # single support, acceleration
    DS = "DS"  # double support, CoP moves to the next support foot
    STOP = "STOP"  # after the last DS: SSD's law on the landed foot, the other one resting
    STAND = "STAND"  # double support, the CoM regulated to the middle of the feet


# --- equations ------------------------------------------------------------------------
def capture_point(x_m: float, xd_m: float, z_m0: float, gravity_m_s2: float) -> float:
    """Capture point, eq. 2: x_CP = sqrt(z_m0 / g) x_m' + x_m [m].

    Args:
        x_m: CoM position on the O_w x-axis [m]; xd_m: its velocity [m/s];
        z_m0: LIPM height of the CoM above the sole [m] (> 0); gravity_m_s2 (> 0).
    """
    if not (z_m0 > 0.0 and gravity_m_s2 > 0.0):
        raise ValueError(f"z_m0 and gravity_m_s2 must be > 0, got {z_m0!r}, {gravity_m_s2!r}")
    return math.sqrt(z_m0 / gravity_m_s2) * xd_m + x_m


def desired_cop_single_support(x_m: float, zeta_m: float) -> float:
    """Desired CoP in SSD and SSA, eq. 3: 0 if x_m > zeta, else x_m - zeta [m].

    The CoP stays at the support sole centre unless the CoM is within zeta of it (or
    beyond), when it is placed zeta behind the CoM so the CoM still accelerates (law L1).
    """
    return 0.0 if x_m > zeta_m else x_m - zeta_m


def desired_cop_double_support(x_p_prev: float, x_s: float, delta_m: float) -> float:
    """Desired CoP in DS, eq. 4: step toward x_s by delta per period, then snap to x_s [m].

    Args:
        x_p_prev: x_p^des of the previous control period [m];
        x_s: centre of the next supporting foot [m]; delta_m: Delta x_p^des (> 0) [m].
    """
    if not delta_m > 0.0:
        raise ValueError(f"delta_m must be > 0, got {delta_m!r}")
    delta = x_s - x_p_prev
    if abs(delta) > delta_m:
        return x_p_prev + math.copysign(delta_m, delta)
    return x_s


def transition_distance(
    state: WalkState, x_s: float, x_p_des: float, x_cp: float, r_m: float
) -> float:
    """Similarity d of the present state to the termination criterion (section IV-B) [m].

    DS: d = x_s - x_p^des. SSA: d = (x_s - r) - x_CP. The printed SSA line reads
    (x_s - zeta) - x_CP; we take r, the margin of the SSA termination x_CP >= x_s - r
    (Table I), so that d <= 0 exactly when the state ends, as the text requires ("the
    walking state should be altered at the instant when d <= 0"); with zeta, d would
    still be ~0.05 m at the transition and epsilon 1. Other states: +inf (epsilon 1).
    """
    if state is WalkState.DS:
        return x_s - x_p_des
    if state is WalkState.SSA:
        return (x_s - r_m) - x_cp
    return math.inf


def transition_parameter(d_m: float, d_thr_m: float) -> float:
    """State-transition parameter epsilon (section IV-B), in [0, 1] and continuous in d.

    epsilon = 0 if d <= 0, d / d_thr if 0 < d < d_thr, 1 otherwise.
    """
    if not d_thr_m > 0.0:
        raise ValueError(f"d_thr_m must be > 0, got {d_thr_m!r}")
    if math.isnan(d_m):
        raise ValueError("d_m must not be NaN")
    return min(1.0, max(0.0, d_m / d_thr_m))


# --- Table I termination criteria ------------------------------------------------------
def ssd_terminated(xd_m: float, tolerance_m_s: float) -> bool:
    """SSD ends when x_m' ~ 0. Read with its sign: in SSD the CoM moves toward the support
    foot (x_m' < 0); once it no longer does (x_m' >= -tolerance) eq. 3 cannot decelerate
    it further. A CoM already at rest when SSD starts ends it at once (Fig. 8)."""
    return xd_m >= -tolerance_m_s


def ssa_terminated(x_cp: float, x_s: float, r_m: float) -> bool:
    """SSA ends when the capture point reaches the swing foot less r: x_CP >= x_s - r."""
    return x_cp >= x_s - r_m


def ds_terminated(x_p_des: float, x_p_target: float) -> bool:
    """DS ends when x_p^des ~ x_s (Table I): when eq. 4 has snapped x_p^des onto its target
    x_s in the previous period (|delta| <= Delta x_p^des), i.e. when d = 0 and epsilon = 0
    there. Ending one period earlier, at |x_s - x_p^des| <= Delta x_p^des before the snap,
    would switch the contact while epsilon is still up to Delta / d_thr = 0.14 at 1 kHz
    (the unloading foot's target wrench not yet zero). x_s is measured and moves by
    micrometres between periods, so the test is against the target of the snap."""
    return abs(x_p_target - x_p_des) <= 1e-12


# --- the machine -----------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class FsmInputs:
    """E-FSM inputs (Fig. 1) in the O_w of one choice of support foot.

    x_m, xd_m: CoM position [m] and velocity [m/s] on the O_w x-axis; x_s: distance from the
    support sole centre to the other foot's ground projection [m]; z_m0: LIPM height [m].
    """

    x_m: float
    xd_m: float
    x_s: float
    z_m0: float


@dataclasses.dataclass(frozen=True)
class FsmOutput:
    """E-FSM outputs (Fig. 1) for one control period."""

    state: WalkState
    support: str  # origin of O_w: the supporting foot (in DS, the one being unloaded)
    x_p_des: float  # desired CoP on the O_w x-axis [m]
    x_cp: float  # capture point, eq. 2 [m]
    epsilon: float  # state-transition parameter in [0, 1]
    swing_raise: bool  # SSD: raise the swing foot; SSA: land it (STOP: neither)
    transitioned: bool  # the state changed at the start of this period
    footstep_event: bool  # DS just ended: the new swing foot needs its next target
    # (in STOP: it stays where it is)
    steps_landed: int  # footsteps completed (SSA -> DS transitions)


class EventFsm:
    """SSD -> SSA -> DS -> SSD ... (Table I), starting with the DS of the first footstep.

    `step` takes the inputs for *both* choices of support foot (O_w differs), checks the
    termination criterion of the present state, transits if it holds, then computes the
    present state's desired CoP and epsilon.

    The end of the walk (ours; the paper does not describe how its robot stops): the DS
    after the `n_steps`-th landing is an ordinary DS (eq. 4: the CoP onto the landed
    foot, the rear foot unloaded, epsilon as usual); it ends in STOP, single support on
    the landed foot with SSD's law (eq. 3) and SSD's termination (the CoM no longer moves
    toward the support foot), the rear foot kept where it is, on the ground, by the
    swing-foot task; then STAND, double support with a capture-point regulator toward the
    middle of the feet, started from a CoM at rest. A STAND straight after the last SSA
    (the first version) starts with the capture point near x_s - r and still moving
    toward the landed foot: its CoP had to pass the landed foot's centre, the rear foot
    carried nothing, lifted and slid, and the robot fell ~1 s later (docs).
    """

    def __init__(
        self, params: EfsmParams, control_period_s: float, first_swing: str, n_steps: int
    ) -> None:
        if first_swing not in SIDES:
            raise ValueError(f"first_swing must be one of {SIDES}, got {first_swing!r}")
        if n_steps < 0:
            raise ValueError(f"n_steps must be >= 0, got {n_steps!r}")
        self.params = params
        self.delta_m = params.delta_per_period(control_period_s)
        self.n_steps = n_steps
        # The first footstep starts in DS (Table I): the CoP moves from where it is onto
        # the first support foot, so O_w's origin is the first swing foot.
        self.state = WalkState.DS if n_steps > 0 else WalkState.STAND
        self.support = first_swing
        self.steps_landed = 0
        self._last_ds = False  # the DS after the last landing (it ends in STOP)
        self.x_p_des: float | None = None  # set from the CoM at the first period
        self._x_p_target = math.nan  # eq. 4's target in the previous DS period

    def _target(self, inputs: FsmInputs, x_cp: float) -> float:
        """Where the DS moves the CoP: the next support foot (eq. 4). In STAND (ours) a
        capture-point regulator toward the midpoint of the feet, x_CP + (x_CP - x_s / 2),
        kept STAND_CLIP_FRACTION inside the segment between the sole centres so that
        neither foot is unloaded (an unloaded foot is not held down by the WBC)."""
        if self.state is not WalkState.STAND:
            return inputs.x_s
        lo, hi = STAND_CLIP_FRACTION * inputs.x_s, (1.0 - STAND_CLIP_FRACTION) * inputs.x_s
        return min(max(2.0 * x_cp - 0.5 * inputs.x_s, lo), hi)

    def step(self, inputs_by_support: Mapping[str, FsmInputs]) -> FsmOutput:
        p = self.params
        inp = inputs_by_support[self.support]
        if self.x_p_des is None:
            self.x_p_des = inp.x_m  # static CoP of the robot at rest
        x_cp = capture_point(inp.x_m, inp.xd_m, inp.z_m0, p.gravity_m_s2)
        transitioned = footstep = False
        if self.state is WalkState.SSD and ssd_terminated(inp.xd_m, p.ssd_velocity_tolerance_m_s):
            self.state, transitioned = WalkState.SSA, True
        elif self.state is WalkState.SSA and ssa_terminated(x_cp, inp.x_s, p.r_m):
            self.steps_landed += 1
            self.state, transitioned = WalkState.DS, True
            self._last_ds = self.steps_landed >= self.n_steps
        elif self.state is WalkState.DS and ds_terminated(self.x_p_des, self._x_p_target):
            self.support = other_side(self.support)
            self.state = WalkState.STOP if self._last_ds else WalkState.SSD
            transitioned, footstep = True, True
            inp = inputs_by_support[self.support]
            x_cp = capture_point(inp.x_m, inp.xd_m, inp.z_m0, p.gravity_m_s2)
        elif self.state is WalkState.STOP and ssd_terminated(
            inp.xd_m, p.ssd_velocity_tolerance_m_s
        ):
            self.state, transitioned = WalkState.STAND, True

        if self.state in (WalkState.SSD, WalkState.SSA, WalkState.STOP):
            self.x_p_des = desired_cop_single_support(inp.x_m, p.zeta_m)
        else:
            self._x_p_target = self._target(inp, x_cp)
            self.x_p_des = desired_cop_double_support(self.x_p_des, self._x_p_target, self.delta_m)
        if p.use_epsilon:
            d = transition_distance(self.state, inp.x_s, self.x_p_des, x_cp, p.r_m)
            epsilon = transition_parameter(d, p.d_thr_m)
        else:
            epsilon = 1.0
        if self.state in (WalkState.STOP, WalkState.STAND):
            epsilon = 1.0
        return FsmOutput(
            state=self.state,
            support=self.support,
            x_p_des=self.x_p_des,
            x_cp=x_cp,
            epsilon=epsilon,
            swing_raise=self.state is WalkState.SSD,
            transitioned=transitioned,
            footstep_event=footstep,
            steps_landed=self.steps_landed,
        )
