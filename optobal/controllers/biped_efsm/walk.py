"""Paper 001 runs (section VI) on the DYROS-RED-like biped: one walk from a scenario.

`run_walk(WalkScenario(...)) -> WalkResult`; `WalkResult.summary()` is the summary every
robot's run returns (`optobal.runs.row.run_summary`). The loop is
`optobal.control.episode.run_episode` at 1 kHz (physics and control), with these hooks
per step i:

1. ``disturbance``: the ball held at its release angle until the onset; the push and the
   blocking hand (Experiment #3) begin at the first right-foot SSA from the onset on (the
   hand anchored where the upper body's CoM is then);
2. ``tick``: the robot's state is read (`WalkWorld.state`);
3. ``record`` and ``verdict`` of the *previous* period i - 1, whose physics step has just
   completed: its telemetry, the ankle F/T CoP, contact forces, soles, then the outcome
   (`optobal.runs.outcome`) and the end of the walk;
4. ``actuate``: the controller's step on the state (never after the verdict);
5. ``physics``: ``mj_step1`` + ``mj_step2``.

Why the record lags one hook behind: a period's trace entry holds what its physics step
produced (the F/T sensors and contact forces are computed in ``mj_step2``, the fall check
reads the integrated state), while the hooks record before the physics step; the last
period is recorded after the loop. The controller reads only the state (positions,
velocities, time), which ``mj_step1`` does not change, so it runs before ``mj_step1``
here (after it in the first version) with the same result. A run ends at its verdict
(`STOP_AFTER_VERDICT_S`): a fall, a divergence, or the walk done (`SETTLE_AFTER_STAND_S`).
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import mujoco
import numpy as np

from optobal.control.episode import run_episode
from optobal.controllers.biped_efsm.controller import EfsmWalkingController, FootstepPlan
from optobal.controllers.biped_efsm.metrics import walk_metrics
from optobal.controllers.biped_efsm.params import EfsmParams, WbcParams
from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.controllers.biped_efsm.state import BipedState
from optobal.controllers.biped_efsm.vision import reaction_for
from optobal.controllers.biped_efsm.world import WalkWorld
from optobal.robots.biped_efsm import SIDES
from optobal.runs.disturbance import azimuth_direction
from optobal.runs.outcome import Outcome, Verdict, divergence_reason, fall_reason
from optobal.runs.row import summary_of

#: A run ends this long after the robot stands [s] (STOP then STAND, ours: measured to
#: hold 10 s after 5 steps and 3 s after 2, 5, 11 steps forward, walking in place, the
#: obstacle and the push, docs).
SETTLE_AFTER_STAND_S = 3.0
#: How long a ball run is watched after the release [s].
BALL_WATCH_S = 3.0
#: Simulated time after the verdict [s]: none, as paper 001's results were generated
#: (the shared `optobal.runs.outcome.AFTER_FALL_S` would add 0.2 s of fall to the trace
#: and its metrics, e.g. the peak torque).
STOP_AFTER_VERDICT_S = 0.0
#: The trace's series, one entry per control period.
SERIES = (
    "t", "state", "support", "x_p_des", "x_cp", "x_m", "xd_m", "x_s", "epsilon", "com",
    "cop_expected", "cop_measured", "cop_desired", "torque", "torque_swing",
    "unloading_force_n", "sole_r", "sole_l", "tilt_r", "tilt_l",
    "swing_target", "swing_blocked", "balancing", "wbc_s", "push_n", "obstacle_force_n",
    "ball_force_n", "hold", "hand_force", "hand_force_x_w", "torque_applied",
)  # fmt: skip


@dataclasses.dataclass
class WalkResult:
    """Outcome, metrics and the time series of one run."""

    scenario: WalkScenario
    outcome: Outcome
    reason: str
    metrics: dict[str, float]
    series: dict[str, np.ndarray]
    landings: list[dict[str, Any]]
    wall_time_s: float
    sim_time_s: float

    def summary(self) -> dict[str, Any]:
        return summary_of(self, self.scenario)


class _Walk:
    """The hooks of one walk (module docstring) and what they share."""

    def __init__(self, scenario: WalkScenario, world: WalkWorld, ctrl: EfsmWalkingController):
        self.s, self.world, self.ctrl = scenario, world, ctrl
        self.reaction = reaction_for(scenario, world, ctrl)  # a vision variant's (vision.py)
        self.z_ref = world.upper_body_height_m()
        self.push_direction = azimuth_direction(scenario.azimuth_deg)
        self.rec: dict[str, list] = {k: [] for k in SERIES}
        self.landings: list[dict[str, Any]] = []
        self.verdict_of: Verdict | None = None
        self.stand_since: float | None = None
        self.prev_state: str | None = None
        self.push_onset: float | None = None
        self.anchor_xy: np.ndarray | None = None  # the blocking hand's anchor (world xy)
        self.hold = 0.0  # the push's or the hand's profile, 0..1, of the step being set up
        self.hand_force = np.zeros(3)  # the push's or the hand's force on the upper body
        self.state: BipedState | None = None
        # (t, hold, hand force) of the last actuated step
        self.period: tuple[float, float, np.ndarray] | None = None
        self.physics_s = 0.0
        self.sim_time_s = float(world.data.time)

    # --- hooks ---------------------------------------------------------------------
    def sense(self, i: int) -> None:
        """A vision variant's camera, trigger and lean (`vision.py`); else nothing."""
        self.reaction.sense(i)

    def disturbance(self, i: int) -> None:
        s, world = self.s, self.world
        t = float(world.data.time)
        if s.disturbance == "ball":
            world.pendulum(t)
        # Experiment #3: the push or the hand starts at the first SSA on the right foot
        # from onset_s on, against the CoM's motion toward the left swing foot (the push
        # by default from the robot's left, i.e. along -x of O_w, world -y); the hand is
        # anchored where the upper body's CoM is then and blocks every horizontal motion.
        tl = self.ctrl.period
        if (
            s.held and self.push_onset is None and t >= s.onset_s
            and tl is not None and tl.state == "SSA" and tl.support == "right"
        ):  # fmt: skip
            self.push_onset = t
            self.anchor_xy = world.upper_body_com()[0][:2]
        self.hold = s.hold_fraction(t, self.push_onset) if s.held else 0.0
        if s.disturbance == "push":
            self.hand_force = -s.peak_push_force_n * self.hold * self.push_direction
        elif s.disturbance == "block" and self.anchor_xy is not None:
            self.hand_force = world.blocking_force(self.anchor_xy, self.hold)
        world.push_upper_body(self.hand_force)

    def tick(self, i: int) -> None:
        self.state = self.world.state()

    def record(self, i: int) -> None:
        if self.period is not None and self.verdict_of is None:
            self._record_period()

    def verdict(self, i: int) -> Verdict | None:
        if self.period is None or self.verdict_of is not None:
            return None
        self.verdict_of = self._judge_period()
        return self.verdict_of

    def actuate(self, i: int) -> None:
        if self.verdict_of is not None:
            return
        self.world.actuate(self.ctrl.step(self.state))
        self.period = (self.state.time_s, self.hold, self.hand_force.copy())

    def physics(self) -> None:
        if self.verdict_of is not None:
            return
        model, data = self.world.model, self.world.data
        p0 = time.perf_counter()
        mujoco.mj_step1(model, data)
        mujoco.mj_step2(model, data)
        self.physics_s += time.perf_counter() - p0

    def finish(self) -> None:
        """Record and judge the last period (the loop reached duration_s)."""
        if self.verdict_of is None and self.period is not None:
            self._record_period()
            self.verdict_of = self._judge_period()

    # --- one period, after its physics step ------------------------------------------
    def _record_period(self) -> None:
        world, rec, tl = self.world, self.rec, self.ctrl.period
        t, hold, hand = self.period
        cop_meas = world.measured_cop()
        # O_w's x axis (sec. III-A): from the support sole toward the other foot
        other = world.sole_position(SIDES[1 - SIDES.index(tl.support)])[:2]
        ex = other - world.sole_position(tl.support)[:2]
        ex /= max(float(np.hypot(*ex)), 1e-9)
        obstacle_f, ball_f = world.contact_forces_n()
        if self.prev_state == "SSA" and tl.state in ("DS", "STAND"):
            foot = [s for s in SIDES if s != tl.support][0]
            self.landings.append({
                "t": t, "foot": foot, "position": world.sole_position(foot),
                "target": rec["swing_target"][-1].copy() if rec["swing_target"] else None,
                "tilt_rad": world.sole_tilt_rad(foot),
            })  # fmt: skip
        self.prev_state = tl.state
        for key, val in (
            ("t", t), ("state", tl.state), ("support", tl.support), ("x_p_des", tl.x_p_des),
            ("x_cp", tl.x_cp), ("x_m", tl.x_m), ("xd_m", tl.xd_m), ("x_s", tl.x_s),
            ("epsilon", tl.epsilon), ("com", tl.com), ("cop_expected", tl.cop_expected),
            ("cop_measured", cop_meas), ("cop_desired", tl.cop_desired), ("torque", tl.torque),
            ("torque_swing", tl.torque_swing), ("unloading_force_n", tl.unloading_force_n),
            ("sole_r", world.sole_position("right")), ("sole_l", world.sole_position("left")),
            ("tilt_r", world.sole_tilt_rad("right")), ("tilt_l", world.sole_tilt_rad("left")),
            ("swing_target", tl.swing_target), ("swing_blocked", tl.swing_blocked),
            ("balancing", tl.balancing),
            ("wbc_s", tl.wbc_time_s), ("push_n", float(np.linalg.norm(hand)) if hold else 0.0),
            ("obstacle_force_n", obstacle_f), ("ball_force_n", ball_f), ("hold", hold),
            ("hand_force", hand), ("hand_force_x_w", float(ex @ hand[:2])),
            ("torque_applied", world.applied_torque.copy()),
        ):  # fmt: skip
            rec[key].append(val)
        self.sim_time_s = float(world.data.time)

    def _judge_period(self) -> Verdict | None:
        """The outcome after the last period (thresholds: `optobal.runs.outcome`), or the
        walk done: standing `SETTLE_AFTER_STAND_S` after the last step and the disturbance."""
        s, world = self.s, self.world
        t = self.period[0]
        reason = divergence_reason(world.warnings(), world.finite())
        if reason is not None:
            return Verdict(Outcome.DIVERGED, reason, t)
        drop = self.z_ref - world.upper_body_height_m()
        reason = fall_reason(
            drop, world.upper_body_tilt_rad(), drop_body="upper body", tilt_body="upper body"
        )
        if reason is not None:
            return Verdict(Outcome.FELL, reason, t)
        if s.held:
            done_at = np.inf if self.push_onset is None else self.push_onset + s.push_duration_s
        elif s.disturbance == "ball":
            done_at = s.onset_s + BALL_WATCH_S
        else:
            done_at = 0.0
        if self.ctrl.period.state == "STAND" and s.steps > 0:
            self.stand_since = t if self.stand_since is None else self.stand_since
            if t - self.stand_since >= SETTLE_AFTER_STAND_S and t >= done_at:
                return Verdict(Outcome.SURVIVED, "standing at the end", t)
        return None


def run_walk(
    scenario: WalkScenario,
    wbc_params: WbcParams | None = None,
    efsm_params: EfsmParams | None = None,
) -> WalkResult:
    """Simulate one scenario at 1 kHz (physics and control) and score it.

    wbc_params / efsm_params override the paper defaults (for studies; the scenario's
    controller and `r_m` still decide epsilon, the blocked-swing rule and r)."""
    wall0 = time.perf_counter()
    world = WalkWorld(scenario)
    plan = FootstepPlan(n_steps=scenario.steps, step_length_m=scenario.step_length_m)
    efsm = dataclasses.replace(
        efsm_params or EfsmParams(), use_epsilon=scenario.use_epsilon, r_m=scenario.r_m
    )
    wbc = dataclasses.replace(
        wbc_params or WbcParams(), hold_blocked_swing=scenario.holds_blocked_swing
    )
    ctrl = EfsmWalkingController(efsm, wbc, plan, scenario.controller)
    ctrl.reset(world.state(), world.setup())
    walk = _Walk(scenario, world, ctrl)
    try:
        run_episode(
            walk,
            dt=float(world.model.opt.timestep),
            duration_s=scenario.duration_s,
            after_fall_s=STOP_AFTER_VERDICT_S,
        )
    finally:
        walk.reaction.close()
    walk.finish()
    series = {k: np.array(v) for k, v in walk.rec.items()}
    verdict = walk.verdict_of
    outcome, reason = (
        (verdict.outcome, verdict.reason) if verdict else (Outcome.SURVIVED, "standing at the end")
    )
    return WalkResult(
        scenario=scenario,
        outcome=outcome,
        reason=reason,
        metrics={
            **walk_metrics(scenario, series, walk.landings, walk.physics_s),
            **walk.reaction.metrics(),
        },
        series=series,
        landings=walk.landings,
        wall_time_s=time.perf_counter() - wall0,
        sim_time_s=walk.sim_time_s,
    )
