"""One paper 001 run, described by a frozen, validated scenario (`WalkScenario`).

Tasks (the walking pattern and the scene, paper 001 sec. VI):
- ``forward``: Experiment #1, 0.1 m steps, 11 footsteps, flat floor;
- ``obstacle``: Experiment #2, 0.1 m steps toward a heavy obstacle in front of the right foot;
- ``block``: Experiment #3 as the paper ran it, walking in place while a human blocks the
  upper body for 2 s (a stiff horizontal spring anchored where the trunk was when the hand
  came; its force is measured, the paper's ~75 N is that force);
- ``push``: Experiment #3 read as an open-loop force, 75 N on the upper body for 2 s;
- ``in_place``: walking in place (step length 0); ``stand``: double support, no steps.

Disturbances (`optobal.runs.disturbance`): ``none``; ``push``, the open-loop push (its
profile: `push_profile_n`); ``block`` (this robot's kind, beside the shared ones), the
blocking hand, engaged for ``push_duration_s`` with the same ramps (`hold_fraction`);
``ball``, the cross-robot ball pendulum (DESIGN.md), its
ball by default the humanoid's scaled to this robot's body mass
(`optobal.robots.biped_efsm.DEFAULT_BALL_MASS_KG`). By default (`FROM_TASK`) the
disturbance comes from the task (the push for ``push``, the block for ``block``, else
none); left as None, its onset and azimuth come from the kind (`DEFAULT_ONSET_S`,
`DEFAULT_AZIMUTH_DEG`) and a push's force is Experiment #3's 75 N. `disturbance` is a
plain ``str`` field, not ``str | None``: the text "none" (``--param disturbance=none``)
is then the kind none, never "the default".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

from optobal.controllers.biped_efsm.params import (
    FORWARD_STEPS,
    PUSH_DURATION_S,
    PUSH_FORCE_N,
    STEP_LENGTH_M,
    TORQUE_DAMPING_RATIO,
    TORQUE_DELAY_S,
)
from optobal.errors import invalid
from optobal.robots.biped_efsm import (
    DEFAULT_BALL_MASS_KG,
    DEFAULT_BALL_RADIUS_M,
    DEFAULT_ROD_LENGTH_M,
    ROBOT,
)
from optobal.runs.disturbance import Disturbance
from optobal.runs.identity import ScenarioIdentity

#: The controllers (one scenario axis): paper 001's E-FSM + OS-WBC with the
#: state-transition parameter epsilon (sec. IV-B), and without it (sec. VI-D-1).
CONTROLLERS = {
    "efsm-oswbc": "paper 001: E-FSM + capture point + 3-priority OS-WBC, with epsilon",
    "efsm-oswbc-vision": "efsm-oswbc plus ours (issue 20): a seen ball moves the capture "
    "point toward it before the impact, by a CoM shift of the OS-WBC's CoM task",
    "efsm-oswbc-no-epsilon": "the same without the state-transition parameter epsilon",
    "efsm-oswbc-hold-swing": "paper 001 plus ours: a blocked swing foot's reference is held",
}
#: Whether each controller uses epsilon (`EfsmParams.use_epsilon`).
USES_EPSILON = {"efsm-oswbc": True, "efsm-oswbc-no-epsilon": False, "efsm-oswbc-hold-swing": True}
#: Whether each controller holds a blocked swing foot's reference (`WbcParams.
#: hold_blocked_swing`; the paper keeps it ahead, Fig. 10).
HOLDS_BLOCKED_SWING = {"efsm-oswbc": False, "efsm-oswbc-no-epsilon": False,
                       "efsm-oswbc-hold-swing": True}  # fmt: skip
TASKS = ("forward", "obstacle", "block", "push", "in_place", "stand")
#: The default `disturbance`: the task's own (push for the push task, else none).
FROM_TASK = "task"
#: Footsteps per task when `steps` is not given.
DEFAULT_STEPS = {"forward": FORWARD_STEPS, "obstacle": 14, "block": 14, "push": 14,
                 "in_place": 10, "stand": 0}  # fmt: skip
#: Step length per task [m].
STEP_LENGTH = {"forward": STEP_LENGTH_M, "obstacle": STEP_LENGTH_M, "block": 0.0,
               "push": 0.0, "in_place": 0.0, "stand": 0.0}  # fmt: skip
#: The task's own disturbance (`FROM_TASK`).
TASK_DISTURBANCE = {"push": "push", "block": "block"}
#: Table I's r for this model [m] (paper: 0.08 m for DYROS RED; docs).
R_MODEL_M = 0.06
#: When each disturbance starts by default [s]: the push and the hand look for their first
#: right-foot SSA from 2.5 s on (Experiment #3 disturbs a walking robot); the ball is
#: released after 1 s of standing or walking.
DEFAULT_ONSET_S = {"push": 2.5, "block": 2.5, "ball": 1.0, "none": 0.0}
#: Where each disturbance comes from by default [deg]: Experiment #3's hand on the
#: robot's left side (90: it pushes toward -y, against the CoM's motion toward the left
#: swing foot); the ball from ahead (0).
DEFAULT_AZIMUTH_DEG = {"push": 90.0, "block": 90.0, "ball": 0.0, "none": 0.0}
#: The push's and the hand's profile (ours; Experiment #3 gives the duration, and "the
#: person reduces the pushing force" at the release): a 0.2 s ramp up, a hold, a 0.4 s
#: ramp down (a hand easing off), each at most half the duration.
PUSH_RAMP_UP_S = 0.2
PUSH_RAMP_DOWN_S = 0.4
#: Largest push force accepted [N] (about 0.6 body weights; Experiment #3: 75 N).
MAX_PUSH_FORCE_N = 500.0
#: Our vision-triggered variants (issue 20, `vision.py`) -> the paper controller each
#: extends: everything but the reaction to a seen ball is that controller's.
VISION_BASE = {"efsm-oswbc-vision": "efsm-oswbc"}


@dataclass(frozen=True)
class WalkScenario(Disturbance, ScenarioIdentity):
    """One paper 001 run. Validated on construction; `hash()` is stable across runs.

    controller: one of `CONTROLLERS`; task: one of `TASKS`; seed: draws the initial joint
    perturbation; steps: footsteps (None: `DEFAULT_STEPS`); duration_s: simulated time
    cap [s] (a walk ends earlier, `SETTLE_AFTER_STAND_S` after it stands);
    initial_perturbation_rad: std of the seeded joint offsets at the start; r_m: Table
    I's margin r. The disturbance fields come from `Disturbance` (module docstring).
    """

    DISTURBANCES: ClassVar[tuple[str, ...]] = ("push", "block", "ball", "none")
    #: How its world puts the ball in (`optobal.runs.disturbance`).
    BALL_RELEASES: ClassVar[tuple[str, ...]] = ("swing",)
    ball_release: str = field(default="swing", kw_only=True)
    #: The cross-robot protocol's catch (`swing.py`): the pendulum parked
    #: `BALL_WITHDRAW_S` after its arrival; False: it swings on, as in paper 001's runs.
    catch_ball: bool = field(default=False, kw_only=True)

    controller: str = "efsm-oswbc"
    robot: str = ROBOT
    task: str = "forward"
    seed: int = 0
    steps: int | None = None
    duration_s: float = 30.0
    initial_perturbation_rad: float = 0.002
    # Margin r of Table I for this model (the paper's 0.08 m was found empirically for
    # DYROS RED; section III-B-2's rule "r too large: the CoM stops too early and the swing
    # foot motion cannot be completed" is what 0.08 m does here; see the docs).
    r_m: float = R_MODEL_M
    disturbance: str = field(default=FROM_TASK, kw_only=True)
    azimuth_deg: float | None = field(default=None, kw_only=True)
    onset_s: float | None = field(default=None, kw_only=True)
    ball_mass_kg: float = field(default=DEFAULT_BALL_MASS_KG, kw_only=True)
    ball_radius_m: float = field(default=DEFAULT_BALL_RADIUS_M, kw_only=True)
    rod_length_m: float = field(default=DEFAULT_ROD_LENGTH_M, kw_only=True)
    push_force_n: float | None = field(default=None, kw_only=True)
    push_duration_s: float = field(default=PUSH_DURATION_S, kw_only=True)
    # The joint torque loop between the controller and the joints (`actuator.TorqueLoop`):
    # None = ideal torques (every run before issue 19); else a second-order loop with
    # this natural frequency [Hz] and damping ratio, after a pure delay [s].
    torque_bandwidth_hz: float | None = None
    torque_damping_ratio: float = TORQUE_DAMPING_RATIO
    torque_delay_s: float = TORQUE_DELAY_S

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLERS:
            raise invalid(
                "controller", self.controller, f"allowed values are {', '.join(CONTROLLERS)}"
            )
        if self.robot != ROBOT:
            raise invalid("robot", self.robot, f"this scenario is robot {ROBOT!r}'s")
        if self.task not in TASKS:
            raise invalid("task", self.task, f"allowed values are {', '.join(TASKS)}")
        self._resolve_defaults()
        self.validate_disturbance()
        self._validate_walk()

    def _resolve_defaults(self) -> None:
        """Defaults from the task (disturbance, steps) and the kind (onset, azimuth,
        Experiment #3's 75 N when a push is given neither a force nor an impulse)."""
        if self.disturbance == FROM_TASK:
            object.__setattr__(self, "disturbance", TASK_DISTURBANCE.get(self.task, "none"))
        kind = self.disturbance
        if self.onset_s is None and kind in DEFAULT_ONSET_S:
            object.__setattr__(self, "onset_s", DEFAULT_ONSET_S[kind])
        if self.azimuth_deg is None and kind in DEFAULT_AZIMUTH_DEG:
            object.__setattr__(self, "azimuth_deg", DEFAULT_AZIMUTH_DEG[kind])
        if kind == "push" and self.push_force_n is None and self.push_impulse_n_s is None:
            object.__setattr__(self, "push_force_n", PUSH_FORCE_N)
        if self.steps is None:
            object.__setattr__(self, "steps", DEFAULT_STEPS[self.task])

    def _validate_walk(self) -> None:
        steps = self.steps
        if isinstance(steps, bool) or not (isinstance(steps, int) and 0 <= steps <= 200):
            raise invalid("steps", steps, "an integer in [0, 200]")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise invalid("seed", self.seed, "an integer >= 0")
        if not (math.isfinite(self.duration_s) and 0.0 < self.duration_s <= 600.0):
            raise invalid("duration_s", self.duration_s, "allowed range (0, 600] s")
        if not (math.isfinite(self.r_m) and 0.0 < self.r_m <= 0.2):
            raise invalid("r_m", self.r_m, "allowed range (0, 0.2] m")
        if not (0.0 <= self.initial_perturbation_rad <= 0.05):
            raise invalid(
                "initial_perturbation_rad", self.initial_perturbation_rad,
                "allowed range [0, 0.05] rad",
            )  # fmt: skip
        if not isinstance(self.catch_ball, bool):
            raise invalid("catch_ball", self.catch_ball, "true or false")
        if self.torque_bandwidth_hz is not None and not (
            math.isfinite(self.torque_bandwidth_hz) and 0.0 < self.torque_bandwidth_hz <= 500.0
        ):
            raise invalid("torque_bandwidth_hz", self.torque_bandwidth_hz,
                          "None (ideal torques) or in (0, 500] Hz")  # fmt: skip
        zeta = self.torque_damping_ratio
        if not (math.isfinite(zeta) and 0.0 < zeta <= 2.0):
            raise invalid("torque_damping_ratio", self.torque_damping_ratio, "in (0, 2]")
        if not (math.isfinite(self.torque_delay_s) and 0.0 <= self.torque_delay_s <= 0.05):
            raise invalid("torque_delay_s", self.torque_delay_s, "in [0, 0.05] s")
        if self.disturbance in ("ball", "block") and self.task == "obstacle":
            raise invalid("disturbance", self.disturbance, "the obstacle task takes a push or "
                          "none")  # fmt: skip
        if self.disturbance == "push" and self.peak_push_force_n > MAX_PUSH_FORCE_N:
            name = "push_force_n" if self.push_force_n is not None else "push_impulse_n_s"
            raise invalid(
                name, getattr(self, name),
                f"a peak force of at most {MAX_PUSH_FORCE_N:g} N "
                f"(this is {self.peak_push_force_n:.4g} N)",
            )  # fmt: skip

    @property
    def use_epsilon(self) -> bool:
        """Whether the controller uses the state-transition parameter epsilon."""
        return USES_EPSILON[self.paper_controller]

    @property
    def paper_controller(self) -> str:
        """The paper controller this one is or extends (`VISION_BASE`)."""
        return VISION_BASE.get(self.controller, self.controller)

    @property
    def holds_blocked_swing(self) -> bool:
        """Whether the controller holds a blocked swing foot's reference (ours)."""
        return HOLDS_BLOCKED_SWING[self.paper_controller]

    @property
    def step_length_m(self) -> float:
        return STEP_LENGTH[self.task]

    @property
    def held(self) -> bool:
        """Whether the disturbance is one that holds on for push_duration_s."""
        return self.disturbance in ("push", "block")

    @property
    def scene(self) -> str:
        """The scene this run needs (`optobal.robots.biped_efsm.SCENE_XML`)."""
        if self.disturbance == "ball":
            return "pendulum"
        return "obstacle" if self.task == "obstacle" else "flat"

    def _ramps_s(self) -> tuple[float, float]:
        dur = self.push_duration_s
        return min(PUSH_RAMP_UP_S, dur / 2), min(PUSH_RAMP_DOWN_S, dur / 2)

    @property
    def peak_push_force_n(self) -> float:
        """The push profile's peak force [N]: push_force_n, or for an impulse the peak
        whose profile integrates to it, impulse / (duration - up / 2 - down / 2)."""
        if self.push_force_n is not None:
            return float(self.push_force_n)
        up, down = self._ramps_s()
        return float(self.push_impulse_n_s or 0.0) / (self.push_duration_s - up / 2 - down / 2)

    def hold_fraction(self, t: float, onset_s: float | None) -> float:
        """The push's or the hand's profile at time t, in [0, 1], for one that began at
        onset_s (None: not begun): ramp up, hold at 1, ramp down (`PUSH_RAMP_UP_S`, ...)."""
        dur = self.push_duration_s
        if onset_s is None or not (onset_s <= t < onset_s + dur) or dur <= 0.0:
            return 0.0
        up, down = self._ramps_s()
        return min(1.0, (t - onset_s) / up, (onset_s + dur - t) / down)

    def push_profile_n(self, t: float, onset_s: float | None) -> float:
        """The push's magnitude at time t [N] for a push that began at onset_s:
        the peak times `hold_fraction`."""
        return self.peak_push_force_n * self.hold_fraction(t, onset_s)
