"""A paper-002 trot in MuJoCo: the plan played feed-forward (`controller.FeedForwardTrot`)
through the shared episode loop (`optobal.control.episode.run_episode`).

Per physics step i the episode calls, in this order: the disturbance (`act`), the
tick, the record, the verdict, the actuation, the physics step. This robot reads its
state *after* each physics step (the touch-downs, the momentum differenced over one
step for eq. 37, every ``record_every``-th step a sample and the fall check), so the
tick of step i reads what physics step i - 1 left: the same data as right after that
step, because the disturbance hook in between (mocap, the ball's hinge, the push force)
changes nothing those readings use. The ball's contact force is measured with the
record, and only while no fall has been seen (as before: the loop stopped at the fall).
The reading of the last physics step is made after the episode (`TrotRunner.finish`).
A verdict stops the world at once (``after_fall_s`` 0, no physics step after it).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from optobal.control.episode import run_episode
from optobal.robots.quadruped_zmp3d import BASE_BODY, ROOT_JOINT, foot_site_name
from optobal.runs.outcome import Outcome, Verdict, divergence_reason, fall_reason

from .controller import FeedForwardTrot, TrotState
from .disturbances import TrotDisturbance
from .scene import actuator_and_qpos_indices, load_model
from .stability import diagonal_axis
from .trot import TrotPlan

#: Simulated time after the plan's end [s] (the robot stands on its last stance).
EXTRA_TIME_S = 0.5
#: The loop stops at the fall (no `optobal.runs.outcome.AFTER_FALL_S`): as the robot's
#: runner always did, so that every trace and metric of a fallen run stays what it was.
AFTER_VERDICT_S = 0.0


@dataclass(frozen=True)
class TrotRun:
    """What a feed-forward run did, sampled every ``record_every`` physics steps.

    t_s: (N,); base_pos_m, planned_base_pos_m: (N, 3); tilt_rad: (N,) angle between
    actual and planned body z axes; moment_nm: (N,) tumbling moment of all bodies about
    the supporting diagonal (eq. 37 with the angular-momentum term, from the robot's
    total linear and angular momentum differenced over one physics step; 0 in
    four-support); moment_diagonal: (N,) 13 or 24 for the diagonal the moment is about
    (0 in four-support); terrain_under_base_m: (N,) terrain height below the base;
    touchdown_error_m: (n_landings, 3) landed minus planned foot centre at each planned
    touch-down; outcome / reason (`optobal.runs.outcome`); warnings: MuJoCo warning
    counts summed. Each sample's time is that of the physics step it follows.
    """

    t_s: np.ndarray
    base_pos_m: np.ndarray
    planned_base_pos_m: np.ndarray
    tilt_rad: np.ndarray
    moment_nm: np.ndarray
    outcome: Outcome
    reason: str
    warnings: int
    moment_diagonal: np.ndarray = field(default_factory=lambda: np.zeros(0))
    terrain_under_base_m: np.ndarray = field(default_factory=lambda: np.zeros(0))
    touchdown_error_m: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))

    @property
    def fell(self) -> bool:
        return self.outcome is Outcome.FELL


def warning_counts(data: mujoco.MjData) -> dict[str, int]:
    """MuJoCo warnings raised so far, by name (empty when none)."""
    return {
        mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number
    }


class TrotRunner:
    """The world of one trot and the episode's hooks (module docstring)."""

    def __init__(
        self,
        plan: TrotPlan,
        model: mujoco.MjModel,
        controller: FeedForwardTrot,
        disturbance: TrotDisturbance | None = None,
        record_every: int = 10,
    ) -> None:
        self.plan, self.model, self.controller = plan, model, controller
        self.external = disturbance
        self.record_every = record_every
        self.data = data = mujoco.MjData(model)
        self.act, qadr = actuator_and_qpos_indices(model)
        self.sites = np.array([model.site(foot_site_name(leg)).id for leg in range(4)])
        self.base = model.body(BASE_BODY).id
        root = model.joint(ROOT_JOINT).qposadr[0]
        start = controller.reset(None, model)
        data.qpos[root : root + 3] = start.base_position_m
        mujoco.mju_mat2Quat(data.qpos[root + 3 : root + 7], start.base_rotation.ravel())
        data.qpos[qadr] = start.joint_angles_rad
        data.ctrl[self.act] = start.joint_angles_rad
        mujoco.mj_forward(model, data)
        self.mass = float(model.body_subtreemass[self.base])
        self.g = -float(model.opt.gravity[2])
        self.dt = float(model.opt.timestep)
        tl = plan.timeline
        # Planned touch-downs: (physics step index, leg, step k).
        self.landings = {
            int(round((tl.step_start_s(k) + tl.step_time_s) / self.dt)): (k, pair)
            for k, pair in enumerate(plan.footsteps.swing_pairs, start=1)
        }
        self.rec: dict[str, list] = {k: [] for k in ("t", "p", "pp", "tilt", "m", "diag", "zt")}
        self.touchdown: list[np.ndarray] = []
        self.prev_v: np.ndarray | None = None
        self.prev_h: np.ndarray | None = None
        self.acc: np.ndarray | None = None
        self.h_dot: np.ndarray | None = None
        self.t_step = 0.0  # time at the start of the last physics step
        self.seen: Verdict | None = None

    # --- the episode's hooks ----------------------------------------------------------

    def disturbance(self, i: int) -> None:
        if self.external is not None:
            self.external.act(self.data)

    def tick(self, i: int) -> None:
        """The reading of physics step i - 1 (none before the first step)."""
        if i > 0:
            self.after_step(i)

    def record(self, i: int) -> None:
        if self.external is not None and self.seen is None:
            self.external.measure(self.model, self.data)

    def verdict(self, i: int) -> Verdict | None:
        return self.seen

    def actuate(self, i: int) -> None:
        if self.seen is not None:
            return
        self.t_step = t = float(self.data.time)
        state = TrotState(t, self.data.xpos[self.base])
        self.data.ctrl[self.act] = self.controller.step(state)

    def physics(self) -> None:
        """One physics step; none after the verdict (the episode still runs the step in
        which it was given: this robot's world stops where the fall was seen)."""
        if self.seen is None:
            mujoco.mj_step(self.model, self.data)

    # --- the readings -----------------------------------------------------------------

    def after_step(self, steps: int) -> None:
        """Read the state after physics step ``steps - 1`` (``steps`` steps done)."""
        m, d = self.model, self.data
        if steps in self.landings:
            tl = self.plan.timeline
            k, pair = self.landings[steps]
            planned = self.plan.foot_centres_m(tl.step_start_s(k) + tl.step_time_s - 1e-9)
            for leg in pair:
                self.touchdown.append(d.site_xpos[self.sites[leg]] - planned[leg])
        # Total momentum of the robot (subtree of the base) for eq. 37.
        mujoco.mj_subtreeVel(m, d)
        v = d.subtree_linvel[self.base].copy()
        h_c = d.subtree_angmom[self.base].copy()
        self.acc = None if self.prev_v is None else (v - self.prev_v) / self.dt
        self.h_dot = None if self.prev_h is None else (h_c - self.prev_h) / self.dt
        self.prev_v, self.prev_h = v, h_c
        if (steps - 1) % self.record_every == 0:
            self.sample()

    def sample(self) -> None:
        """One sample of the trace, and the verdict on it."""
        d, t = self.data, self.t_step
        t_plan = self.controller.plan_time_s(t)
        p_plan, rot_plan = self.plan.base_pose(t_plan)
        p = d.xpos[self.base].copy()
        z_axis = d.xmat[self.base].reshape(3, 3)[:, 2]
        tilt = float(np.arccos(np.clip(z_axis @ rot_plan[:, 2], -1.0, 1.0)))
        moment, diag = self.tumbling_moment(t_plan)
        for key, value in (("t", t), ("p", p), ("pp", p_plan), ("tilt", tilt), ("m", moment),
                           ("diag", diag), ("zt", float(self.plan.terrain.height(p[0], p[1])))):
            self.rec[key].append(value)  # fmt: skip
        finite = bool(np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all())
        reason = divergence_reason(warning_counts(d), finite)
        if reason is not None:
            self.seen = Verdict(Outcome.DIVERGED, f"{reason} at t = {t:.3f} s", t)
            return
        reason = fall_reason(p_plan[2] - p[2], tilt, drop_body="base", tilt_body="base")
        if reason is not None:
            self.seen = Verdict(Outcome.FELL, f"{reason} at t = {t:.3f} s", t)

    def tumbling_moment(self, t_plan: float) -> tuple[float, int]:
        """Eq. 37 about the supporting diagonal of the plan at t_plan, from the robot's
        momentum (0 and diagonal 0 in four-support or before two steps are done)."""
        feet, stance = self.plan.foot_contacts_m(t_plan)
        if stance.sum() != 2 or self.acc is None or self.h_dot is None:
            return 0.0, 0
        a_leg, b_leg = np.flatnonzero(stance)
        e = diagonal_axis(feet[a_leg], feet[b_leg])
        com = self.data.subtree_com[self.base]
        f = self.mass * (np.array([0.0, 0.0, -self.g]) - self.acc)
        moment = float(e @ (np.cross(com - feet[a_leg], f) - self.h_dot))
        return moment, 13 if (a_leg, b_leg) == (0, 2) else 24

    def finish(self, steps: int) -> TrotRun:
        """The run after `steps` physics steps: the reading of the last one when no
        verdict stopped the loop, then the verdict and the traces."""
        if self.seen is None:
            self.after_step(steps)
        if self.seen is None:
            finite = bool(np.isfinite(self.data.qpos).all() and np.isfinite(self.data.qvel).all())
            reason = divergence_reason(warning_counts(self.data), finite)
            if reason is not None:
                self.seen = Verdict(Outcome.DIVERGED, reason, float(self.data.time))
        if self.seen is None:
            outcome, reason = Outcome.SURVIVED, "trotting to the end of the plan"
        else:
            outcome, reason = self.seen.outcome, self.seen.reason
        rec = self.rec
        return TrotRun(
            np.array(rec["t"]),
            np.array(rec["p"]).reshape(-1, 3),
            np.array(rec["pp"]).reshape(-1, 3),
            np.array(rec["tilt"]),
            np.array(rec["m"]),
            outcome,
            reason,
            int(sum(w.number for w in self.data.warning)),
            np.array(rec["diag"], dtype=int),
            np.array(rec["zt"]),
            np.array(self.touchdown).reshape(-1, 3),
        )


def run_trot(
    plan: TrotPlan,
    model: mujoco.MjModel | None = None,
    controller: FeedForwardTrot | None = None,
    disturbance: TrotDisturbance | None = None,
    extra_time_s: float = EXTRA_TIME_S,
    record_every: int = 10,
    runner_type: type[TrotRunner] = TrotRunner,
) -> TrotRun:
    """Simulate the plan (default controller: `FeedForwardTrot(plan)`, the paper's
    feed-forward) on `model` (default: the plan terrain's scene) for the plan's duration
    plus `extra_time_s`; stop at a fall or a divergence. runner_type: the world's hooks
    (`vision.WatchedTrotRunner` adds the camera)."""
    model = model if model is not None else load_model(plan.terrain)
    controller = controller if controller is not None else FeedForwardTrot(plan)
    runner = runner_type(plan, model, controller, disturbance, record_every)
    end = run_episode(
        runner,
        dt=runner.dt,
        duration_s=plan.timeline.duration_s + extra_time_s,
        after_fall_s=AFTER_VERDICT_S,
    )
    return runner.finish(end.steps)
