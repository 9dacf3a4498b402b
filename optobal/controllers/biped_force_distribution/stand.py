"""The paper-004 biped standing under a disturbance: one run, on the shared episode loop.

`run_stand(StandConfig(...))` starts the 14-axis biped of ``scenes/biped_force_distribution``
in its ``home`` keyframe (with seeded joint noise), runs the posture controller with
optimal force distribution (`controller`) every 1 ms physics step, applies the
disturbance (`world.StandDisturbance`), and returns a `StandResult` whose ``summary()`` is
`optobal.runs.row.run_summary`. The verdict is `optobal.runs.outcome`'s, on the trunk and
both soles; a run goes on `AFTER_FALL_S` after a fall so the traces show it.

The hooks of `optobal.control.episode.run_episode`, per physics step i:
``disturbance(i)`` (the push or the ball), ``tick(i)`` (read the `BipedState`, the
controller's step), ``record(i)``, ``verdict(i)``, ``actuate(i)`` (``data.ctrl``) and
``physics()``. MuJoCo's step is split: the controller reads the positions and forces of
``mj_step1`` (its force/torque sensors one step old, like a sampled sensor), so
``physics()`` finishes the step with ``mj_step2`` and begins the next with ``mj_step1``
(once before the loop for step 0). The disturbance's force of step i joins record(i)'s
row in ``physics()``: the ball's contact force is only solved in ``mj_step2``. The state
is judged right after ``mj_step2`` (as this robot always did: trunk and sole poses of
the step's positions, warnings and finiteness after the integration), and
``verdict(i + 1)`` hands that judgment to the loop; after a divergence no hook acts any
more, so nothing runs on a diverged state.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from optobal.control.episode import run_episode
from optobal.robots import biped_force_distribution as facts
from optobal.runs.outcome import AFTER_FALL_S, Outcome, Verdict, divergence_reason, fall_reason
from optobal.runs.row import summary_of

from .calibration import reaction_time_s
from .metrics import stand_metrics, support_rectangle
from .scenario import StandConfig
from .state import StateReader
from .vision import (
    VisionForceDistributionController,
    VisionTrigger,
    impact_metrics,
    make_stand_controller,
)
from .world import StandDisturbance, load_model

#: The trace of a run: one (N, ...) array per key, one row per physics step.
TRACE_KEYS = ("time_s", "com_m", "com_error_m", "angle_error_rad", "com_support_m",
              "zmp_command_m", "zmp_measured_m", "torque_n_m", "disturbance_force_n",
              "trunk_drop_m", "foot_tilt_rad")  # fmt: skip


@dataclass
class StandResult:
    """What one standing run did. ``trace`` holds (N, ...) arrays keyed by name."""

    config: StandConfig
    outcome: str  # survived | fell | diverged
    reason: str
    outcome_time_s: float
    trace: dict[str, np.ndarray]
    metrics: dict[str, float]
    wall_time_s: float
    support_domain_m: np.ndarray  # [[x_lo, x_hi], [y_lo, y_hi]] support frame [m]
    sim_time_s: float  # simulated time at the end [s]

    def summary(self) -> dict[str, Any]:
        """`optobal.runs.row.run_summary` of the run (the outcome time is a metric)."""
        return summary_of(self)


def _warnings(data: mujoco.MjData) -> dict[str, int]:
    return {
        mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number
    }


def _tilt(xmat: np.ndarray) -> float:
    """Angle of a frame's z axis from vertical [rad]."""
    return float(np.arccos(np.clip(xmat[8], -1.0, 1.0)))


class _StandRun:
    """One run's world, controller and trace, and the episode hooks over them."""

    def __init__(self, config: StandConfig) -> None:
        self.config = config
        self.model = model = load_model(config)
        self.data = data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key(facts.HOME_KEY).id)
        rng = np.random.default_rng(config.seed)
        names = [facts.leg_joint(s, j) for s in facts.FEET for j in facts.LEG_JOINTS]
        legs = np.array([model.joint(name).qposadr[0] for name in names])
        data.qpos[legs] += config.joint_noise_rad * rng.standard_normal(legs.size)
        mujoco.mj_forward(model, data)
        self.reader = StateReader(model)
        self.controller = make_stand_controller(config.controller)
        self.controller.reset(self.reader.read(data), model)
        self.trunk = model.body(facts.TRUNK_BODY).id
        self.soles = [model.site(facts.sole_site(s)).id for s in facts.FEET]
        self.z0 = float(data.xpos[self.trunk, 2])
        self.disturb = StandDisturbance(model, data, config)
        self.watch = None  # the head camera's trigger: vision, with a swinging ball
        vision = isinstance(self.controller, VisionForceDistributionController)
        if vision and self.disturb.swing is not None:
            t_res = reaction_time_s(config.azimuth_deg)
            self.watch = VisionTrigger(model, data, config, self.disturb, self.controller, t_res)
        self.rows: dict[str, list] = {k: [] for k in TRACE_KEYS}
        self.command = np.zeros(model.nu)
        self.judged: Verdict | None = None

    def support_domain(self) -> np.ndarray:
        """The double-support rectangle of the feet where they stand now (support frame)."""
        sole_geom = self.model.geom(facts.sole_geom(facts.FEET[0]))
        sole_y = self.data.site_xpos[self.soles[1], 1] - self.data.site_xpos[self.soles[0], 1]
        return support_rectangle(
            float(sole_geom.size[0]), float(sole_geom.size[1]), 0.5 * float(sole_y)
        )

    @property
    def halted(self) -> bool:
        """True once the run has diverged: nothing acts on a diverged state."""
        return self.judged is not None and self.judged.outcome is Outcome.DIVERGED

    # ---- the episode hooks, in their order -----------------------------------------

    def sense(self, i: int) -> None:
        if self.watch is not None and not self.halted:
            self.watch.step(i)

    def disturbance(self, i: int) -> None:
        if not self.halted:
            self.disturb(i)

    def tick(self, i: int) -> None:
        if not self.halted:
            self.command = self.controller.step(self.reader.read(self.data))

    def record(self, i: int) -> None:
        if self.halted:
            return
        tl, data, rows = self.controller.latest, self.data, self.rows
        assert tl is not None
        rows["time_s"].append(tl.time_s)
        rows["com_m"].append(tl.com_m)
        rows["com_error_m"].append(tl.com_error_m)
        rows["angle_error_rad"].append(tl.body_angle_error_rad)
        rows["com_support_m"].append(tl.com_support_m)
        rows["zmp_command_m"].append(tl.zmp_command_m)
        rows["zmp_measured_m"].append(tl.zmp_measured_m)
        rows["torque_n_m"].append(self.command.copy())
        rows["trunk_drop_m"].append(self.z0 - float(data.xpos[self.trunk, 2]))
        rows["foot_tilt_rad"].append(max(_tilt(data.site_xmat[s]) for s in self.soles))

    def verdict(self, i: int) -> Verdict | None:
        return self.judged

    def actuate(self, i: int) -> None:
        if not self.halted:
            self.data.ctrl[:] = self.command

    def physics(self) -> None:
        if self.halted:
            return
        mujoco.mj_step2(self.model, self.data)
        self.disturb.measure()  # the disturbance's force during the step (record's row)
        self.rows["disturbance_force_n"].append(self.disturb.applied)
        if self.judged is None:
            self.judged = self.judge()
        if not self.halted:
            mujoco.mj_step1(self.model, self.data)

    def judge(self) -> Verdict | None:
        """Diverged (non-finite state or a MuJoCo warning), fell (trunk drop or tilt, or a
        sole tipped: `optobal.runs.outcome.fall_reason`), or None."""
        data = self.data
        finite = bool(np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel)))
        reason = divergence_reason(_warnings(data), finite)
        if reason is not None:
            return Verdict(Outcome.DIVERGED, reason, float(data.time))
        drop = self.z0 - float(data.xpos[self.trunk, 2])
        soles = {
            side: _tilt(data.site_xmat[s]) for side, s in zip(facts.FEET, self.soles, strict=True)
        }
        reason = fall_reason(
            drop, _tilt(data.xmat[self.trunk]), soles, drop_body="trunk", tilt_body="trunk"
        )
        return None if reason is None else Verdict(Outcome.FELL, reason, float(data.time))


def run_stand(config: StandConfig) -> StandResult:
    """Simulate ``config`` to its end (or `AFTER_FALL_S` after a fall). Deterministic per
    seed."""
    wall0 = time.perf_counter()
    run = _StandRun(config)
    domain = run.support_domain()
    torque_limit = run.model.actuator_ctrlrange[:, 1].copy()
    mujoco.mj_step1(run.model, run.data)  # step 0 begins (physics() begins the others)
    try:
        end = run_episode(
            run,
            dt=float(run.model.opt.timestep),
            duration_s=config.duration_s,
            after_fall_s=AFTER_FALL_S,
        )
    finally:
        if run.watch is not None:
            run.watch.close()
    verdict = end.verdict or run.judged  # judged at the very last step: no later verdict(i)
    if verdict is None:
        verdict = Verdict(Outcome.SURVIVED, "standing at the end", config.duration_s)
    trace = {k: np.asarray(v, dtype=float) for k, v in run.rows.items()}
    metrics = stand_metrics(trace, config, domain, torque_limit)
    metrics["outcome_time_s"] = float(verdict.time_s)
    metrics.update(impact_metrics(trace, run.disturb, run.watch))
    return StandResult(
        config=config,
        outcome=str(verdict.outcome),
        reason=verdict.reason,
        outcome_time_s=float(verdict.time_s),
        trace=trace,
        metrics=metrics,
        wall_time_s=time.perf_counter() - wall0,
        support_domain_m=domain,
        sim_time_s=float(run.data.time),
    )


def run_job(scenario: dict[str, Any]) -> dict[str, Any]:
    """The job's run: full flat scenario dict -> `StandResult.summary()`."""
    return run_stand(StandConfig.from_dict(scenario)).summary()
