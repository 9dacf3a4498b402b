"""Paper 001 constants and validated parameter sets (robot facts: `optobal.robots.biped_efsm`).

Lee, Lee, Lee and Park, "Toward Reactive Walking: Control of Biped Robots Exploiting an
Event-Based FSM", IEEE T-RO 2021. Section and equation numbers refer to that paper.
"""

from __future__ import annotations

import dataclasses
import math

from optobal.errors import invalid
from optobal.robots.biped_efsm import ROBOT_MASS_KG
from optobal.runs.units import GRAVITY_M_S2

# --- paper constants (section V-B unless stated) -------------------------------------
ZETA_M = 0.03  # margin parameter zeta of law L1 / eq. 3 [m]
R_M = 0.08  # margin parameter r of law L2 / Table I (SSA termination) [m]
DELTA_XP_M = 0.0007  # desired-CoP interval per control period, eq. 4 [m]
PAPER_CONTROL_PERIOD_S = 0.0005  # the real robot's 2 kHz EtherCAT loop (section V-A) [s]
D_THR_M = 0.01  # threshold d^thr of the state-transition parameter epsilon [m]
TASK_KP = 100.0  # task stiffness gain k_p of eq. 6, all tasks [1/s^2]
TASK_KV = 20.0  # task damping gain k_v of eq. 6, all tasks [1/s]
SWING_RAISE_M = 0.05  # swing foot height above the support sole while raising (SSD) [m]
SWING_LAND_M = 0.005  # ... while landing (SSA): 5 mm to avoid an early contact [m]
STEP_LENGTH_M = 0.1  # Experiment #1 step length [m]
FORWARD_STEPS = 11  # Experiment #1 number of footsteps
PUSH_FORCE_N = 75.0  # Experiment #3: the push force in equilibrium with the CoM force [N]
PUSH_DURATION_S = 2.0  # Experiment #3: the push blocks the motion for about 2 s [s]
BLOCK_FORCE_PAPER_N = 75.0  # Experiment #3: the measured force of the blocking human [N]
WALK_SPEED_PAPER_M_S = 0.11  # Experiment #1: "approximately 0.11 m/s during the 11 steps"
OBSTACLE_FORCE_PAPER_N = 32.0  # Experiment #2: max force on the blocked swing foot [N]
NO_EPSILON_FALL_PAPER_S = 1.0  # sec. VI-D-1: without epsilon "the robot falls after ~1.0 s"
COP_ERROR_PAPER_M = 0.02  # sec. VI-D-2: CoP errors "mostly between 0 and 0.02 m"

# --- the blocking human (Experiment #3 as a constraint; ours, the paper gives no model) --
#: Horizontal stiffness of the hand [N/m]: 75 N deflects it 1.5 mm, 2 % of the ~0.08 m
#: the CoM travels in a single support, so the trunk is blocked ("the CoM's velocity
#: reduces to approximately zero", sec. VI-C) while the force stays a measured output.
BLOCK_STIFFNESS_N_M = 5.0e4
#: Its damping [N s/m]: critical for the whole robot's mass on that spring,
#: 2 sqrt(k m) (explicit at 1 kHz: d dt / m_upper_body = 0.07, stable).
BLOCK_DAMPING_N_S_M = 2.0 * math.sqrt(BLOCK_STIFFNESS_N_M * ROBOT_MASS_KG)

# --- the joint torque loop (ours: the paper's drives are Elmo current loops through a
# 100:1 harmonic gear at 2 kHz, sec. V-A; it gives no bandwidth) ---------------------
#: Damping ratio of the second-order torque loop: 0.3, an underdamped loop that rings
#: (~37 % overshoot to a step), as "the discontinuous reference torque ... generates
#: torque oscillation" (sec. VI-D-1) implies.
TORQUE_DAMPING_RATIO = 0.3
#: Pure delay before the loop [s]: one 1 kHz period, the EtherCAT command-to-drive
#: round trip of a 2 kHz bus (sec. V-A) at our control rate.
TORQUE_DELAY_S = 0.001

DS_DISTRIBUTIONS = ("paper", "friction")


def _finite_positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise invalid(name, value, "must be finite and > 0")


def _finite_nonnegative(name: str, value: float) -> None:
    if not (math.isfinite(value) and value >= 0.0):
        raise invalid(name, value, "must be finite and >= 0")


@dataclasses.dataclass(frozen=True)
class EfsmParams:
    """E-FSM parameters (section III, Table I, section IV-B); paper values by default.

    delta_xp_m is per *paper* control period (0.5 ms); at another control period the CoP
    keeps the paper's rate, delta_xp_m / PAPER_CONTROL_PERIOD_S = 1.4 m/s (see
    ``delta_per_period``).
    """

    zeta_m: float = ZETA_M
    r_m: float = R_M
    delta_xp_m: float = DELTA_XP_M
    d_thr_m: float = D_THR_M
    use_epsilon: bool = True
    # Ours: "x_m' ~ 0" of Table I read as "the CoM no longer moves toward the support
    # foot": x_m' >= -tolerance. 5 mm/s is ~1 % of the CoM speeds of a 0.1 m step.
    ssd_velocity_tolerance_m_s: float = 0.005
    gravity_m_s2: float = GRAVITY_M_S2

    def __post_init__(self) -> None:
        _finite_positive("zeta_m", self.zeta_m)
        _finite_positive("r_m", self.r_m)
        _finite_positive("delta_xp_m", self.delta_xp_m)
        _finite_positive("d_thr_m", self.d_thr_m)
        _finite_nonnegative("ssd_velocity_tolerance_m_s", self.ssd_velocity_tolerance_m_s)
        _finite_positive("gravity_m_s2", self.gravity_m_s2)

    def delta_per_period(self, control_period_s: float) -> float:
        """Eq. 4's Delta x_p^des for a control period [m], at the paper's CoP rate."""
        _finite_positive("control_period_s", control_period_s)
        return self.delta_xp_m * control_period_s / PAPER_CONTROL_PERIOD_S


@dataclasses.dataclass(frozen=True)
class WbcParams:
    """OS-WBC parameters (section IV, appendix D); paper values where it gives them."""

    kp: float = TASK_KP
    kv: float = TASK_KV
    swing_raise_m: float = SWING_RAISE_M
    swing_land_m: float = SWING_LAND_M
    # Ours (the paper bounds F_s but does not print the bound): per-component limits of
    # the swing-foot task wrench. 60 N is twice the 32 N the blocked foot of Experiment
    # #2 pressed on the obstacle; 15 N m tilts a 1.7 kg foot at ~40 rad/s^2.
    swing_force_limit_n: float = 60.0
    swing_moment_limit_n_m: float = 15.0
    # Ours (Fig. 16 shows a safety margin but not its size): the support polygon used by
    # the balancing condition (eq. 23) is this much smaller on every side [m].
    polygon_margin_m: float = 0.02
    # Ours: weight of the normal force in the DS redistribution objective (appendix C,
    # "minimise the tangential forces and moments" of [35]); moments are weighed per
    # CONTACT_LENGTH_M. Small: the normal forces take the load split freely.
    normal_force_weight: float = 1e-3
    contact_length_m: float = 0.1
    # Relative eigenvalue below which W (appendix C) counts as rank deficient.
    rank_tolerance: float = 1e-9
    balancing: bool = True
    # f_c^cor's target distribution in DS (appendix C): "paper" = [35]'s least tangential
    # force and moment, the same weights for both feet (epsilon then unloads the foot, but
    # a lightly loaded foot keeps half the friction: walking in place then falls, see the
    # docs); "friction" (ours, default) = per unit of each foot's normal force, which
    # unloads the foot by itself. STAND always uses "friction".
    ds_distribution: str = "friction"
    # Ours, off by default (the paper keeps the reference of a blocked swing foot ahead,
    # Fig. 10; the controller efsm-oswbc-hold-swing turns it on): once the swing foot
    # is blocked (controller.swing_foot_blocked) its horizontal reference
    # is held where it is for the rest of that single support. Pushing on toward an
    # unreachable reference tips the foot toe-down (the coupling moment of the commanded,
    # unrealised x acceleration, Lambda_rl x''*, is not clipped with the x force) and
    # cancels the landing descent (the same coupling in z): SSA then ends with the foot
    # 5 cm up and 0.47 rad toe-down, and DS loads a foot on its toe (docs).
    # blocked_error_m: 2 cm from the target (the landing errors of free steps are
    # ~1.4 cm); blocked_speed_m_s: 2 cm/s toward it (free swings move at 0.3-0.6 m/s);
    # blocked_after_s: 0.1 s into the single support (the foot starts at rest).
    hold_blocked_swing: bool = False
    blocked_error_m: float = 0.02
    blocked_speed_m_s: float = 0.02
    blocked_after_s: float = 0.1

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            if f.name in ("balancing", "ds_distribution", "hold_blocked_swing"):
                continue
            _finite_positive(f.name, getattr(self, f.name))
        if self.ds_distribution not in DS_DISTRIBUTIONS:
            raise invalid(
                "ds_distribution",
                self.ds_distribution,
                f"allowed values are {', '.join(DS_DISTRIBUTIONS)}",
            )
        if self.swing_land_m >= self.swing_raise_m:
            raise invalid(
                "swing_land_m", self.swing_land_m, f"must be < swing_raise_m={self.swing_raise_m}"
            )
