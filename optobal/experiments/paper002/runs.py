"""The runs of the paper-002 reproduction -> plain numbers (the summary's measurements).

`measure` plans eq. 35 (the paper's evaluation: the plan's kinematics, Table 2, Fig. 8a,
9, 12 via `paper_eval`) and runs the MuJoCo contact trots beyond the paper (terrains,
the two methods on the step, the disturbances), drawing their figures into `fig_dir`.
What it returns holds only numbers, names and outcomes: `summary.summarise` takes it.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from optobal.controllers.quadruped_zmp3d.climb import WORKSPACE_MARGIN_M
from optobal.controllers.quadruped_zmp3d.command import plot_run
from optobal.controllers.quadruped_zmp3d.experiment import TrotResult, run_experiment
from optobal.controllers.quadruped_zmp3d.moments import leg_gravity_moments, multibody_moments
from optobal.controllers.quadruped_zmp3d.paper_eval import table2, write_figures
from optobal.controllers.quadruped_zmp3d.scenario import TrotConfig, make_plan
from optobal.controllers.quadruped_zmp3d.terrain import eq35_height
from optobal.experiments.paper002.figure import (
    fig_body,
    fig_disturbance,
    fig_methods,
    fig_moments,
    fig_zmp,
    quantise_figures,
)
from optobal.robots.quadruped_zmp3d import BALL_MASS_KG, PROFILE_SCALE

#: Steps of the step / rough / flat trots (16 x 0.4 s + two 1 s dwells = 8.4 s); the
#: profiles take `TrotConfig`'s default (the whole climb). --quick: QUICK_STEPS for all.
N_STEPS = 16
QUICK_STEPS = 8
#: Body-height feedback gain of the beyond-the-paper runs (the step needs it).
FEEDBACK_GAIN = 0.5
#: Mid-trot disturbance time [s]: step 6 of 16 starts at 1 + 5 x 0.4 = 3.0 s; 3.2 s is
#: mid-swing of that step (a diagonal stance).
DISTURBANCE_TIME_S = 3.2
IMPULSES_N_S = (0.25, 0.5, 1.0, 3.0)
DROP_HEIGHTS_M = (0.002, 0.01, 0.05, 0.13)
#: The document's disturbance names -> the scenario's: a push toward +y (its size the
#: impulse), the ball from the left or head-on (its size the drop height).
DISTURBANCES = {
    "lateral": {"disturbance": "push", "azimuth_deg": -90.0},
    "ball_lateral": {"disturbance": "ball", "azimuth_deg": 90.0},
    "ball_frontal": {"disturbance": "ball", "azimuth_deg": 0.0},
}
#: The contact runs beyond the paper: name -> scenario fields.
CONTACT_RUNS = {
    "profile-scaled": {"terrain": "profile-scaled"},
    "profile": {"terrain": "profile"},
    "rough": {"terrain": "rough"},
    "step": {"terrain": "step"},
    "step+fb": {"terrain": "step", "body_feedback_gain": FEEDBACK_GAIN},
    "flat": {"terrain": "flat"},
}
#: Sample time of the plan's kinematic checks [s] (the moments' replay step).
PLAN_SAMPLE_S = 0.005


def progress(msg: str) -> None:
    """A line of progress on stderr (the document goes to a file)."""
    print(msg, file=sys.stderr, flush=True)


def _run(label: str, **kw) -> TrotResult:
    t0 = time.perf_counter()
    r = run_experiment(TrotConfig(**kw))
    progress(f"  {label}: {r.outcome} ({time.perf_counter() - t0:.1f} s)")
    return r


# ---------------------------------------------------------------------------------------
# Measurements (plain numbers: the summary the document is rendered from)


def _range(m: np.ndarray) -> dict[str, float]:
    v = m[np.isfinite(m)]
    return {"min": float(v.min()), "max": float(v.max()), "mean": float(v.mean())}


def measure_plan(plan) -> dict:
    """The eq. 35 plan: size, climb, workspace, IK branch, ZMP tracking, Fig. 12's range."""
    geo, cog = plan.geometry, plan.cog
    t = np.arange(0.0, plan.timeline.duration_s, PLAN_SAMPLE_S)
    dist = np.array([np.linalg.norm(plan.feet_in_hips_m(float(ti)), axis=1) for ti in t])
    margin = np.array([plan.workspace_margin_m(float(ti)) for ti in t])
    q = np.array([plan.joint_targets(float(ti)) for ti in t]).reshape(t.size, 4, 3)
    err = np.abs(cog.zmp_m - cog.zmp_reference_m)
    total, legs = multibody_moments(plan), leg_gravity_moments(plan)
    last = plan.footsteps.footholds[-1]
    return {
        "n_steps": int(plan.footsteps.n_steps),
        "step_time_s": float(plan.gait.step_time_s),
        "duration_s": float(plan.timeline.duration_s),
        "cog_x_m": [float(cog.position_m[0, 0]), float(cog.position_m[-1, 0])],
        "cog_z_m": [float(cog.position_m[0, 2]), float(cog.position_m[-1, 2])],
        "cog_climb_m": float(cog.position_m[-1, 2] - cog.position_m[0, 2]),
        "front_feet_end_z_m": float(last[[0, 3], 2].min()),
        "hind_feet_end_z_m": float(last[[1, 2], 2].max()),
        "hip_foot_m": [float(dist.min()), float(dist.max())],
        "reach_m": [float(geo.reach_min_m), float(geo.reach_max_m)],
        "margin_min_mm": 1e3 * float(margin.min()),
        "margin_required_mm": 1e3 * WORKSPACE_MARGIN_M,
        "knee_rad": [float(q[..., 2].min()), float(q[..., 2].max())],
        "roll_max_abs_rad": float(np.abs(q[..., 1]).max()),
        "joint_jump_max_rad": float(np.abs(np.diff(q, axis=0)).max()),
        "sample_ms": 1e3 * PLAN_SAMPLE_S,
        "zmp_error_rms_mm": 1e3 * float(np.sqrt(np.mean(np.sum(err**2, axis=1)))),
        "zmp_error_max_mm": [1e3 * float(v) for v in err.max(axis=0)],
        "moments": {
            "total": {d: _range(getattr(total, f"{d}_nm")) for d in ("m13", "m24")},
            "no_leg_gravity": {
                d: _range(getattr(total, f"{d}_nm") - getattr(legs, f"{d}_nm"))
                for d in ("m13", "m24")
            },
            "leg_gravity": {d: _range(getattr(legs, f"{d}_nm")) for d in ("m13", "m24")},
        },
    }


def _trot_metrics(r: TrotResult) -> dict:
    m = r.metrics
    keys = ("travelled_x_m", "planned_x_m", "climbed_z_m", "body_height_over_terrain_min_m",
            "body_height_over_terrain_max_m", "max_tilt_rad", "touchdown_error_rms_m",
            "zmp_tracking_error_rms_m", "zmp_tracking_error_max_m", "pm_m13_max_abs_nm",
            "pm_m24_max_abs_nm", "pm_m13_rms_nm", "pm_m24_rms_nm", "mb_m13_max_abs_nm",
            "mb_m24_max_abs_nm", "mb_m13_rms_nm", "mb_m24_rms_nm", "sim_m13_max_abs_nm",
            "sim_m24_max_abs_nm", "lateral_offset_max_m", "ball_impulse_n_s",
            "ball_peak_force_n")  # fmt: skip
    out = {k: float(m[k]) for k in keys if k in m and np.isfinite(m[k])}
    cog = r.plan.cog.position_m
    out["planned_climb_m"] = float(cog[-1, 2] - cog[0, 2])
    landed = r.run.touchdown_error_m  # (n_landings, 3): landed minus planned foot centre
    if landed.size:
        out["touchdown_error_mean_x_m"] = float(landed[:, 0].mean())
        out["touchdown_error_mean_z_m"] = float(landed[:, 2].mean())
    out["sim_time_s"] = r.sim_time_s
    return {"terrain": r.config.terrain, "n_steps": int(r.config.n_steps),
            "feedback": float(r.config.body_feedback_gain), "outcome": r.outcome,
            "reason": r.reason, "metrics": out}  # fmt: skip


def _eq35_mean_slope_deg(scale: float) -> float:
    """Mean slope of eq. 35 (2.17 m over x = 0.4 ... 3 m) with its heights x scale."""
    rise = float(eq35_height(3.0) - eq35_height(0.4))
    return math.degrees(math.atan(scale * rise / (3.0 - 0.4)))


# ---------------------------------------------------------------------------------------
# Runs


def run_paper(quick: bool, fig_dir: Path) -> dict:
    config = TrotConfig(terrain="profile", n_steps=QUICK_STEPS if quick else None)
    t0 = time.perf_counter()
    plan = make_plan(config)
    progress(f"eq. 35 plan ({time.perf_counter() - t0:.1f} s)")
    out = {"plan": measure_plan(plan)}
    progress(f"  measured ({time.perf_counter() - t0:.1f} s)")
    out["table2"] = table2(config, plan)
    progress(f"  Table 2 ({time.perf_counter() - t0:.1f} s)")
    out["figures"] = write_figures(plan, fig_dir)
    return out


def run_contact(quick: bool, fig_dir: Path) -> dict:
    out, results = {}, {}
    for key, fields in CONTACT_RUNS.items():
        n = QUICK_STEPS if quick else (None if fields["terrain"].startswith("profile")
                                       else N_STEPS)  # fmt: skip
        results[key] = _run(key, n_steps=n, **fields)
        out[key] = _trot_metrics(results[key])
    plot_run(results["profile-scaled"], fig_dir / "contact_profile_scaled.png")
    plot_run(results["profile"], fig_dir / "contact_profile.png")
    fig_body(results, fig_dir / "contact_body.png")
    fig_moments(results["rough"], fig_dir / "fig12_moments_rough.png", "rough")
    fig_moments(results["step+fb"], fig_dir / "fig12_moments_step.png", "step+fb")
    fig_zmp(results["rough"], fig_dir / "fig8b_rough.png")
    return out


def run_methods(quick: bool, fig_dir: Path) -> dict:
    out, results = {}, {}
    for method in ("zmp3d", "zmp-ground"):
        for gain in (0.0, FEEDBACK_GAIN):
            key = method + ("+fb" if gain else "")
            results[key] = _run(key, terrain="step", n_steps=QUICK_STEPS if quick else N_STEPS,
                                controller=method, body_feedback_gain=gain)  # fmt: skip
            out[key] = _trot_metrics(results[key])
    fig_methods(results, fig_dir / "fig10_methods.png")
    return out


def run_disturbances(quick: bool, fig_dir: Path) -> list[dict]:
    impulses = IMPULSES_N_S[1:3] if quick else IMPULSES_N_S
    drops = DROP_HEIGHTS_M[1:3] if quick else DROP_HEIGHTS_M
    cases = [("lateral", m) for m in impulses]
    cases += [(k, h) for k in ("ball_lateral", "ball_frontal") for h in drops]
    rows, shown = [], []
    for kind, mag in cases:
        size = {"push_impulse_n_s": mag} if kind == "lateral" else {"drop_height_m": mag}
        for gain in (0.0, FEEDBACK_GAIN):
            r = _run(f"{kind} {mag:g} fb {gain:g}", terrain="flat",
                     n_steps=QUICK_STEPS if quick else N_STEPS, **DISTURBANCES[kind], **size,
                     onset_s=DISTURBANCE_TIME_S, body_feedback_gain=gain)  # fmt: skip
            rows.append({"kind": kind, "size": mag, **_trot_metrics(r)})
            if mag in (impulses[0], drops[0]):
                shown.append((f"{kind} {mag:g}, feedback {gain:g}", r))
    fig_disturbance(shown, DISTURBANCE_TIME_S, fig_dir / "fig_disturbance.png")
    return rows


def measure(quick: bool, fig_dir: Path) -> dict:
    progress("the paper's evaluation on eq. 35")
    paper = run_paper(quick, fig_dir)
    progress("contact runs (beyond the paper)")
    contact = run_contact(quick, fig_dir)
    progress("methods on the step")
    methods = run_methods(quick, fig_dir)
    progress("disturbances")
    disturbances = run_disturbances(quick, fig_dir)
    quantise_figures(fig_dir)
    return {**paper, "contact": contact, "methods": methods, "disturbances": disturbances,
            "profile_scale": {"scale": PROFILE_SCALE, "slope_deg": _eq35_mean_slope_deg(
                PROFILE_SCALE), "paper_slope_deg": _eq35_mean_slope_deg(1.0)},
            "feedback_gain": FEEDBACK_GAIN, "disturbance_time_s": DISTURBANCE_TIME_S,
            "ball_mass_kg": BALL_MASS_KG}  # fmt: skip
