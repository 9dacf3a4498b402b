"""The paper-002 trot as one run: scenario -> plan -> feed-forward simulation -> outcome
and metrics.

``run_experiment(TrotConfig(...))`` plans a trot over the chosen terrain with the chosen
controller (CoG method), simulates it in MuJoCo and returns a ``TrotResult`` whose
``summary()`` is `optobal.runs.row.run_summary`'s (robot, controller, scenario,
scenario_hash, outcome, reason, metrics, wall_time_s, sim_time_s).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from optobal.runs.row import summary_of

from .disturbances import load_model
from .moments import multibody_moments, point_mass_moments
from .scenario import TrotConfig, make_plan
from .simulate import TrotRun, run_trot
from .trot import TrotPlan
from .vision import close_world, event_metrics, make_world


@dataclass
class TrotResult:
    config: TrotConfig
    plan: TrotPlan
    run: TrotRun
    outcome: str
    reason: str
    metrics: dict[str, float]
    wall_time_s: float

    @property
    def sim_time_s(self) -> float:
        return float(self.run.t_s[-1]) if self.run.t_s.size else 0.0

    def summary(self) -> dict[str, Any]:
        return summary_of(self)


def run_experiment(
    config: TrotConfig, plan: TrotPlan | None = None, wall0: float | None = None
) -> TrotResult:
    """Plan (unless `plan`, ``make_plan(config)``, is given) and simulate ``config``;
    deterministic. wall0: the `time.perf_counter` the wall time counts from (default
    now)."""
    wall0 = time.perf_counter() if wall0 is None else wall0
    plan = make_plan(config) if plan is None else plan
    model = load_model(config, plan.terrain)
    disturbance, controller, runner = make_world(config, plan, model)
    try:
        run = run_trot(plan, model, controller, disturbance, runner_type=runner)
    finally:
        close_world(controller)
    metrics = trot_metrics(plan, run)
    if disturbance is not None:
        metrics.update(disturbance.metrics())
    metrics.update(event_metrics(disturbance, controller))
    return TrotResult(
        config, plan, run, str(run.outcome), run.reason, metrics, time.perf_counter() - wall0
    )


def trot_metrics(plan: TrotPlan, run: TrotRun) -> dict[str, float]:
    """The issue's metrics: point-mass ZMP tracking error, planned point-mass and
    multibody |M13|, |M24| (peak, RMS), simulated moments and their peak over both
    diagonals (`peak_tumbling_moment_nm`, the job's headline), body height over terrain,
    distance travelled against planned."""
    cog = plan.cog
    err = np.linalg.norm(cog.zmp_m - cog.zmp_reference_m, axis=1)
    out: dict[str, float] = {
        "zmp_tracking_error_rms_m": float(np.sqrt(np.mean(err**2))),
        "zmp_tracking_error_max_m": float(err.max()),
    }
    for prefix, mom in (("pm", point_mass_moments(plan)), ("mb", multibody_moments(plan))):
        st = mom.stats()
        for key in ("m13_max_abs_nm", "m24_max_abs_nm", "m13_rms_nm", "m24_rms_nm",
                    "m13_std_nm", "m24_std_nm", "m13_mean_nm", "m24_mean_nm"):  # fmt: skip
            out[f"{prefix}_{key}"] = st[key]
    for d in (13, 24):
        m = run.moment_nm[run.moment_diagonal == d] if run.moment_diagonal.size else np.zeros(0)
        m = m if m.size else np.zeros(1)
        out[f"sim_m{d}_max_abs_nm"] = float(np.max(np.abs(m)))
        out[f"sim_m{d}_rms_nm"] = float(np.sqrt(np.mean(m * m)))
    out["peak_tumbling_moment_nm"] = max(out["sim_m13_max_abs_nm"], out["sim_m24_max_abs_nm"])
    if run.t_s.size:
        h = run.base_pos_m[:, 2] - run.terrain_under_base_m
        out["body_height_over_terrain_min_m"] = float(h.min())
        out["body_height_over_terrain_max_m"] = float(h.max())
        out["travelled_x_m"] = float(run.base_pos_m[-1, 0] - run.base_pos_m[0, 0])
        out["planned_x_m"] = float(plan.cog.position_m[-1, 0] - plan.cog.position_m[0, 0])
        out["climbed_z_m"] = float(run.base_pos_m[-1, 2] - run.base_pos_m[0, 2])
        out["max_tilt_rad"] = float(run.tilt_rad.max())
        out["lateral_offset_max_m"] = float(
            np.abs(run.base_pos_m[:, 1] - run.planned_base_pos_m[:, 1]).max()
        )
    if run.touchdown_error_m.size:
        out["touchdown_error_rms_m"] = float(
            np.sqrt(np.mean(np.sum(run.touchdown_error_m**2, axis=1)))
        )
    return out
