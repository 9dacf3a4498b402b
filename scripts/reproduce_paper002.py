#!/usr/bin/env python
"""Reproduce paper 002 (3D-ZMP stable trot of a quadruped over uneven terrain).

The paper's own evaluation on eq. 35 (Fig. 6a): the foothold search plans the whole
climb, eq. 37 is evaluated on the 18-DoF model along the plan (Fig. 8a, 9, 12, Table 2
for the four variants, with and without the static leg-gravity moment), and a
side-by-side table marks each of the paper's results reproduced or not by the
tolerances below. Beyond the paper (labelled so in the document): the MuJoCo contact
trot on eq. 35 scaled to a 10 degree mean slope (``profile-scaled``) and on the full
profile, rough, step and flat terrains; the 3D ZMP against the zero-height ZMP on the
step; and the disturbances of the cross-robot comparison.

Writes docs/results_paper002.md and its figures in docs/figures/paper002/; every number
in the document comes from this run (``measure`` -> ``summarise`` -> ``render``; the
literal text holds none, tests/experiments/test_paper002_document.py checks it).

    python scripts/reproduce_paper002.py [--quick] [--out FILE]

``--quick`` (short trots and plans, fewer disturbance levels) is a smoke test; it writes
to a temporary folder unless ``--out`` is given.
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
from PIL import Image

from optobal.controllers.quadruped_zmp3d.climb import WORKSPACE_MARGIN_M
from optobal.controllers.quadruped_zmp3d.command import plot_run
from optobal.controllers.quadruped_zmp3d.experiment import TrotResult, run_experiment
from optobal.controllers.quadruped_zmp3d.moments import (
    leg_gravity_moments,
    multibody_moments,
    point_mass_moments,
)
from optobal.controllers.quadruped_zmp3d.paper_eval import (
    PAPER_TABLE2,
    TABLE2_KEYS,
    table2,
    write_figures,
)
from optobal.controllers.quadruped_zmp3d.scenario import TrotConfig, make_plan
from optobal.controllers.quadruped_zmp3d.terrain import eq35_height
from optobal.robots.quadruped_zmp3d import BALL_MASS_KG, PROFILE_SCALE
from optobal.viz.style import multi_panel_size, plt, save

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "results_paper002.md"
FIG_SUBDIR = Path("figures") / "paper002"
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
#: Colours the committed line plots are quantised to (`optobal.viz.style.save`'s palette:
#: about a quarter of the size).
FIGURE_PALETTE = 64
#: Sample time of the plan's kinematic checks [s] (the moments' replay step).
PLAN_SAMPLE_S = 0.005
#: The paper's numbers the side-by-side table compares with. Fig. 8a, 9 and 12 run 0 to
#: 18 s; Fig. 8a's CoG climbs about 2.2 m (eq. 35 rises 2.17 m); Fig. 12's axes (the
#: moments stay inside them): M13 in [-4, 2], M24 in [-2, 2] N m.
PAPER_DURATION_S = 18.0
PAPER_CLIMB_M = 2.2
PAPER_FIG12_NM = {"m13": (-4.0, 2.0), "m24": (-2.0, 2.0)}
#: Tolerances of the verdicts. Duration and climb: a second and 0.2 m, what Fig. 8a's
#: axes can be read to. ZMP tracking ("very small", Fig. 8a): RMS within 1 cm, a tenth of
#: the foot-to-diagonal distances the trot works with. Table 2's std and peaks: within a
#: factor of 2 of the paper's (our robot is Table 1's, our footholds and body attitude
#: our own); its means within 0.1 N m of the paper's (the paper's largest is 0.08).
TOL_DURATION_S = 1.0
TOL_CLIMB_M = 0.2
TOL_ZMP_RMS_MM = 10.0
TOL_RATIO = 2.0
TOL_MEAN_NM = 0.1
REDUCTION_NAMES = {
    "none": "main method",
    "double_step_time": "doubled step time",
    "constant_velocity_swing": "constant-velocity swing",
    "roll_adjustment": "roll adjustment",
}


def _progress(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def _run(label: str, **kw) -> TrotResult:
    t0 = time.perf_counter()
    r = run_experiment(TrotConfig(**kw))
    _progress(f"  {label}: {r.outcome} ({time.perf_counter() - t0:.1f} s)")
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
    _progress(f"eq. 35 plan ({time.perf_counter() - t0:.1f} s)")
    out = {"plan": measure_plan(plan)}
    _progress(f"  measured ({time.perf_counter() - t0:.1f} s)")
    out["table2"] = table2(config, plan)
    _progress(f"  Table 2 ({time.perf_counter() - t0:.1f} s)")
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
    fig_disturbance(shown, fig_dir / "fig_disturbance.png")
    return rows


def measure(quick: bool, fig_dir: Path) -> dict:
    _progress("the paper's evaluation on eq. 35")
    paper = run_paper(quick, fig_dir)
    _progress("contact runs (beyond the paper)")
    contact = run_contact(quick, fig_dir)
    _progress("methods on the step")
    methods = run_methods(quick, fig_dir)
    _progress("disturbances")
    disturbances = run_disturbances(quick, fig_dir)
    quantise_figures(fig_dir)
    return {**paper, "contact": contact, "methods": methods, "disturbances": disturbances,
            "profile_scale": {"scale": PROFILE_SCALE, "slope_deg": _eq35_mean_slope_deg(
                PROFILE_SCALE), "paper_slope_deg": _eq35_mean_slope_deg(1.0)},
            "feedback_gain": FEEDBACK_GAIN, "disturbance_time_s": DISTURBANCE_TIME_S,
            "ball_mass_kg": BALL_MASS_KG}  # fmt: skip


# ---------------------------------------------------------------------------------------
# Figures (beyond the paper's Fig. 8a, 9, 12, which paper_eval.write_figures draws)


def quantise_figures(folder: Path) -> None:
    """Every PNG in folder quantised to FIGURE_PALETTE colours (as `save`'s palette)."""
    for path in sorted(folder.glob("*.png")):
        with Image.open(path) as img:
            if img.mode == "P":
                continue
            small = img.convert("RGB").convert("P", palette=Image.Palette.ADAPTIVE,
                                               colors=FIGURE_PALETTE)  # fmt: skip
        small.save(path, optimize=True)


def fig_zmp(result: TrotResult, path: Path) -> None:
    """Fig. 8b's kind: CoG, reference and resultant (point-mass) ZMP along x, y, z."""
    cog = result.plan.cog
    fig, ax = plt.subplots(1, 3, figsize=multi_panel_size(12.0, 3.5), layout="constrained")
    for i, name in enumerate("XYZ"):
        ax[i].plot(cog.t_s, cog.position_m[:, i], "b-", label="CoG")
        ax[i].plot(cog.t_s, cog.zmp_reference_m[:, i], "r-", label="reference ZMP")
        ax[i].plot(cog.t_s, cog.zmp_m[:, i], "k--", label="resultant ZMP")
        ax[i].set(xlabel="time [s]", ylabel=f"{name} [m]")
    ax[0].legend(fontsize="small")
    save(fig, path)


def fig_body(results: dict[str, TrotResult], path: Path) -> None:
    """Base height over the terrain and tilt from the plan, simulated."""
    fig, ax = plt.subplots(1, 2, figsize=multi_panel_size(11.0, 3.5), layout="constrained")
    for key, r in results.items():
        run = r.run
        ax[0].plot(run.t_s, run.base_pos_m[:, 2] - run.terrain_under_base_m, label=key)
        ax[1].plot(run.t_s, run.tilt_rad, label=key)
    ax[0].set(xlabel="time [s]", ylabel="base height over terrain [m]")
    ax[1].set(xlabel="time [s]", ylabel="tilt from plan [rad]")
    ax[0].legend(fontsize="small")
    save(fig, path)


def fig_methods(methods: dict[str, TrotResult], path: Path) -> None:
    """Fig. 10's kind: CoG z of both methods on the step and their point-mass moments."""
    fig, ax = plt.subplots(1, 2, figsize=multi_panel_size(11.0, 3.5), layout="constrained")
    for key in ("zmp3d", "zmp-ground"):
        r = methods[key]
        ax[0].plot(r.plan.cog.t_s, r.plan.cog.position_m[:, 2], label=key)
        pm = point_mass_moments(r.plan)
        ax[1].plot(pm.t_s, np.nan_to_num(pm.m13_nm) + np.nan_to_num(pm.m24_nm), label=key)
    ax[0].set(xlabel="time [s]", ylabel="CoG z [m]", title="step: CoG height (cf. Fig. 10c)")
    ax[1].set(xlabel="time [s]", ylabel="M [N m]", title="point-mass moment (cf. Fig. 10d)")
    ax[0].legend(fontsize="small")
    save(fig, path)


def fig_moments(result: TrotResult, path: Path, title: str) -> None:
    """Planned multibody M13, M24 (eq. 37) beside the simulated (MuJoCo) ones."""
    mb = multibody_moments(result.plan)
    run = result.run
    fig, ax = plt.subplots(1, 2, figsize=multi_panel_size(11.0, 3.5), layout="constrained")
    for a, key in ((ax[0], "m13"), (ax[1], "m24")):
        sim = np.where(run.moment_diagonal == int(key[1:]), run.moment_nm, np.nan)
        a.plot(run.t_s, sim, color="darkgrey", lw=0.8, label="simulated (MuJoCo)")
        a.plot(mb.t_s, getattr(mb, f"{key}_nm"), "b-", label="multibody, planned")
        a.set(xlabel="time [s]", ylabel=f"{key.upper()} [N m]", title=title)
    ax[0].legend(fontsize="small")
    save(fig, path)


def fig_disturbance(shown: list[tuple[str, TrotResult]], path: Path) -> None:
    fig, ax = plt.subplots(1, 2, figsize=multi_panel_size(11.0, 3.5), layout="constrained")
    for label, r in shown:
        run = r.run
        ax[0].plot(run.t_s, run.base_pos_m[:, 1] - run.planned_base_pos_m[:, 1], label=label)
        ax[1].plot(run.t_s, run.tilt_rad, label=label)
    for a in ax:
        a.axvline(DISTURBANCE_TIME_S, color="k", ls=":", lw=0.8)
    ax[0].set(xlabel="time [s]", ylabel="base y - plan [m]")
    ax[1].set(xlabel="time [s]", ylabel="tilt from plan [rad]")
    ax[0].legend(fontsize="x-small")
    save(fig, path)


# ---------------------------------------------------------------------------------------
# The side-by-side verdicts (the tolerances above)


def _t2(rows: dict, part: str | None) -> dict[str, tuple[float, ...]]:
    """Table 2 as reduction -> the paper's six columns: the paper's (part None) or ours."""
    if part is None:
        return {r: tuple(v) for r, v in PAPER_TABLE2.items()}
    return {r: tuple(rows[r][f"{part}.{k}"] for k in TABLE2_KEYS) for r in rows}


def _doubling_best(t: dict) -> bool:
    """Doubling the step time gives the lowest std and peak of the four, both diagonals."""
    return all(t["double_step_time"][i] == min(v[i] for v in t.values()) for i in (0, 1, 4, 5))


def _cv_swing_raises_std(t: dict) -> bool:
    return all(t["constant_velocity_swing"][i] > t["none"][i] for i in (0, 1))


def _roll_lowers_peak(t: dict) -> bool:
    return max(t["roll_adjustment"][4:]) < max(t["none"][4:])


def _worst_ratio(ours: dict, paper: dict, cols: tuple[int, ...]) -> float:
    """The largest factor between ours and the paper's over the columns and variants."""
    return max(max(ours[r][i] / paper[r][i], paper[r][i] / ours[r][i]) for r in paper
               for i in cols)  # fmt: skip


def _worst_difference(ours: dict, paper: dict, cols: tuple[int, ...]) -> float:
    return max(abs(ours[r][i] - paper[r][i]) for r in paper for i in cols)


def _yes(flag: bool) -> str:
    return "yes" if flag else "no"


def side_by_side(m: dict) -> list[dict]:
    """The rows of the paper-against-ours table, each with its verdict."""
    p = m["plan"]
    rows = [_plan_row(p)]
    rows.append(
        {
            "what": "duration of the climb (Fig. 8a, 9, 12)",
            "paper": f"{PAPER_DURATION_S:g} s",
            "ours": f"{p['duration_s']:g} s",
            "tolerance": f"within {TOL_DURATION_S:g} s",
            "reproduced": abs(p["duration_s"] - PAPER_DURATION_S) <= TOL_DURATION_S,
        }
    )
    rows.append(
        {
            "what": "CoG climb (Fig. 8a, z)",
            "paper": f"about {PAPER_CLIMB_M:g} m",
            "ours": f"{p['cog_climb_m']:.2f} m",
            "tolerance": f"within {TOL_CLIMB_M:g} m",
            "reproduced": abs(p["cog_climb_m"] - PAPER_CLIMB_M) <= TOL_CLIMB_M,
        }
    )
    rows.append(
        {
            "what": "resultant ZMP on the reference (Fig. 8a)",
            "paper": "very small",
            "ours": f"RMS {p['zmp_error_rms_mm']:.2f} mm",
            "tolerance": f"RMS within {TOL_ZMP_RMS_MM:g} mm",
            "reproduced": p["zmp_error_rms_mm"] <= TOL_ZMP_RMS_MM,
        }
    )
    for part, label in (
        ("total", "eq. 37 in full"),
        ("no_leg_gravity", "eq. 37 less the static leg-gravity moment"),
    ):
        rows.append(_fig12_row(p["moments"][part], label))
    rows += _table2_rows(m["table2"])
    return rows


def _plan_row(p: dict) -> dict:
    (lo, hi), (rmin, rmax) = p["hip_foot_m"], p["reach_m"]
    return {
        "what": "eq. 35 trotted end to end (Fig. 9): every hip-foot distance inside the "
        "leg's workspace",
        "paper": "traversed",
        "ours": f"{p['n_steps']} steps, hip-foot {lo:.3f}-{hi:.3f} m",
        "tolerance": f"inside {rmin:.3f}-{rmax:.3f} m",
        "reproduced": rmin <= lo and hi <= rmax,
    }


def _fig12_row(mom: dict, label: str) -> dict:
    inside = all(PAPER_FIG12_NM[d][0] <= mom[d]["min"] and mom[d]["max"] <= PAPER_FIG12_NM[d][1]
                 for d in ("m13", "m24"))  # fmt: skip
    paper = ", ".join(f"{d.upper()} in [{a:g}, {b:g}] N m" for d, (a, b) in PAPER_FIG12_NM.items())
    ours = ", ".join(f"{d.upper()} {mom[d]['min']:.2f} to {mom[d]['max']:.2f} N m"
                     for d in ("m13", "m24"))  # fmt: skip
    return {
        "what": f"Fig. 12 range, {label}",
        "paper": paper,
        "ours": ours,
        "tolerance": "inside Fig. 12's axes",
        "reproduced": inside,
    }


def _table2_rows(rows: dict) -> list[dict]:
    paper, total, rest = _t2(rows, None), _t2(rows, "total"), _t2(rows, "no_leg_gravity")
    out = []
    for what, test in (("Table 2: doubling the step time gives the lowest std and peaks",
                        _doubling_best),
                       ("Table 2: the constant-velocity swing raises the std",
                        _cv_swing_raises_std),
                       ("Table 2: the roll adjustment lowers the larger peak",
                        _roll_lowers_peak)):  # fmt: skip
        out.append(
            {
                "what": what,
                "paper": _yes(test(paper)),
                "ours": _yes(test(total)),
                "tolerance": "the same answer",
                "reproduced": test(paper) == test(total),
            }
        )
    for what, cols in (
        ("Table 2: std of every variant", (0, 1)),
        ("Table 2: peak of every variant", (4, 5)),
    ):
        worst = _worst_ratio(total, paper, cols)
        out.append(
            {
                "what": what,
                "paper": "Table 2",
                "ours": f"worst factor {worst:.2f}",
                "tolerance": f"within a factor {TOL_RATIO:g}",
                "reproduced": worst <= TOL_RATIO,
            }
        )
    for what, ours in (("Table 2: mean of every variant, eq. 37 in full", total),
                       ("Table 2: mean of every variant, less the static leg-gravity moment",
                        rest)):  # fmt: skip
        worst = _worst_difference(ours, paper, (2, 3))
        out.append(
            {
                "what": what,
                "paper": "Table 2",
                "ours": f"worst difference {worst:.3f} N m",
                "tolerance": f"within {TOL_MEAN_NM:g} N m",
                "reproduced": worst <= TOL_MEAN_NM,
            }
        )
    return out


def summarise(measurements: dict, meta: dict) -> dict:
    """The measurements, the run's facts and the side-by-side verdicts."""
    rows = side_by_side(measurements)
    return {**measurements, "meta": meta, "side_by_side": rows,
            "verdicts": {"reproduced": sum(r["reproduced"] for r in rows), "rows": len(rows)},
            "paper_table2": {r: list(v) for r, v in PAPER_TABLE2.items()},
            "paper_values": {"duration_s": PAPER_DURATION_S, "climb_m": PAPER_CLIMB_M,
                             "fig12_nm": {d: list(v) for d, v in PAPER_FIG12_NM.items()}},
            "tolerances": {"duration_s": TOL_DURATION_S, "climb_m": TOL_CLIMB_M,
                           "zmp_rms_mm": TOL_ZMP_RMS_MM, "ratio": TOL_RATIO,
                           "mean_nm": TOL_MEAN_NM}}  # fmt: skip


# ---------------------------------------------------------------------------------------
# The document


def _f(x, nd: int = 3) -> str:
    return "-" if x is None or not np.isfinite(x) else f"{x:.{nd}f}"


def _outcome(row: dict) -> str:
    return row["outcome"] if row["outcome"] == "survived" else f"{row['outcome']} ({row['reason']})"


def render(s: dict) -> str:
    """The results document of summary `s` (numbers only from `s`)."""
    parts = (_head, _verdict_table, _plan_section, _table2_section, _contact_section,
             _methods_section, _disturbance_section)  # fmt: skip
    return "\n".join(line for part in parts for line in part(s)) + "\n"


def _head(s: dict) -> list[str]:
    meta = s["meta"]
    return ["# Paper 002 reproduced: 3D-ZMP trot over uneven terrain", "",
            "Khorram & Moosavian 2015 (`../shared/seeds/002_*.txt`); controller notes in "
            "[controllers/quadruped_zmp3d.md](controllers/quadruped_zmp3d.md). Generated by",
            f"`{meta['command']}` on {meta['date']} in {meta['minutes']:.1f} min "
            f"({meta['machine']}, {meta['cores']} cores shared; Python {meta['python']}, "
            f"MuJoCo {meta['mujoco']}). Every number below comes from that run; the runs "
            "are deterministic (the plan is feed-forward and draws nothing at random).", "",
            "The paper evaluates its eq. 35 trot on its own multibody model following the "
            "plan: the footholds were \"specified by an expert user\", friction is assumed "
            "sufficient, and Fig. 12 and Table 2 are eq. 37 along the plan. The first "
            "sections do the same (the foothold search of `climb.py` in the expert's "
            "place, eq. 37 on the 18-DoF MuJoCo model replayed kinematically). What the "
            "MuJoCo contact simulation adds is in the sections marked **beyond the paper**.",
            ""]  # fmt: skip


def _verdict_table(s: dict) -> list[str]:
    t = s["tolerances"]
    out = [
        "## Paper against ours",
        "",
        "Each row's verdict is computed by the script from the tolerance it states "
        f"(`TOL_*` in `scripts/reproduce_paper002.py`; Table 2's std and peaks within a "
        f"factor {t['ratio']:g}, its means within {t['mean_nm']:g} N m).",
        "",
        "| result | paper | ours | tolerance | verdict |",
        "|---|---|---|---|---|",
    ]
    for r in s["side_by_side"]:
        verdict = "reproduced" if r["reproduced"] else "**not reproduced**"
        out.append(f"| {r['what']} | {r['paper']} | {r['ours']} | {r['tolerance']} | {verdict} |")
    v = s["verdicts"]
    out += ["", f"{v['reproduced']} of {v['rows']} rows reproduced.", ""]
    return out


def _straddle(p: dict) -> str:
    """Where the plan ends: on the top with all four feet, or straddling the crest."""
    if p["hind_feet_end_z_m"] < p["front_feet_end_z_m"]:
        return ("the body ends straddling the crest, its hind feet still on the slope, so "
                "the CoG (held above the supporting diagonal, eq. 19-24) has not climbed "
                "the whole rise of the profile.")  # fmt: skip
    return "all four feet end on the top."


def _plan_section(s: dict) -> list[str]:
    p, rel = s["plan"], s["meta"]["figures"]
    (x0, x1), (z0, z1) = p["cog_x_m"], p["cog_z_m"]
    return ["## The eq. 35 plan (Fig. 8a, 9)", "",
            f"{p['n_steps']} steps of {p['step_time_s']:g} s between two four-support dwells: "
            f"{p['duration_s']:g} s. The CoG goes from x = {x0:.2f} m to {x1:.2f} m and from "
            f"z = {z0:.2f} m to {z1:.2f} m, a climb of {p['cog_climb_m']:.3f} m; at the end both "
            f"front feet stand at z = {p['front_feet_end_z_m']:.3f} m or higher and both hind "
            f"feet at z = {p['hind_feet_end_z_m']:.3f} m or lower: {_straddle(p)}", "",
            f"Workspace (sampled every {p['sample_ms']:g} ms): the hip-foot distance "
            f"stays within {p['hip_foot_m'][0]:.3f}-{p['hip_foot_m'][1]:.3f} m of the leg's "
            f"{p['reach_m'][0]:.3f}-{p['reach_m'][1]:.3f} m (the knee's full fold to the "
            f"longest reach); the smallest margin is {p['margin_min_mm']:.1f} mm (the "
            f"search asks {p['margin_required_mm']:g} mm). IK branch: knee "
            f"{p['knee_rad'][0]:.2f} to {p['knee_rad'][1]:.2f} rad (knees back throughout), "
            f"hip roll within {p['roll_max_abs_rad']:.3f} rad, no joint moves more than "
            f"{p['joint_jump_max_rad']:.3f} rad between samples.", "",
            f"Point-mass ZMP: resultant against reference RMS {p['zmp_error_rms_mm']:.2f} mm; "
            f"largest in x, y, z {', '.join(f'{v:.1f}' for v in p['zmp_error_max_mm'])} "
            "mm (the z one at a skew switching point, eq. 19, where the reference jumps).", "",
            f"![Fig. 8a]({rel}/{s['figures']['fig8a']})",
            f"![Fig. 9]({rel}/{s['figures']['fig9']})", ""]  # fmt: skip


def _table2_section(s: dict) -> list[str]:
    p, rel = s["plan"], s["meta"]["figures"]
    lg = p["moments"]["leg_gravity"]
    out = ["## Eq. 37 along the plan: Fig. 12 and Table 2", "",
           "Eq. 37 on the 18-DoF model moving exactly as planned (clean central differences "
           "of the plan), about each supporting diagonal while it supports. The static "
           "leg-gravity moment (`leg_gravity_moments`: the weight at the whole-body CoM less "
           "the same weight at the planner's point-mass CoG) is the legs' mass lying behind "
           f"the hips (knees back): along the plan its mean is {lg['m13']['mean']:.3f} N m on "
           f"M13 and {lg['m24']['mean']:.3f} N m on M24 (range {lg['m13']['min']:.3f} to "
           f"{lg['m13']['max']:.3f} and {lg['m24']['min']:.3f} to {lg['m24']['max']:.3f} N m). "
           "The paper's robot does not state its leg posture; Table 2 below gives every "
           "variant with and without it. The variants keep the main plan's footholds.", "",
           f"![Fig. 12]({rel}/{s['figures']['fig12']})", "",
           "| method | | std M13 | std M24 | mean M13 | mean M24 | max abs M13 | max abs M24 |",
           "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for red, row in s["table2"].items():
        name = REDUCTION_NAMES[red]
        out.append(
            f"| {name} | paper | " + " | ".join(f"{v:.3f}" for v in s["paper_table2"][red]) + " |"
        )
        for part, label in (
            ("total", "ours, eq. 37"),
            ("no_leg_gravity", "ours, less leg gravity"),
        ):
            out.append(
                f"| {name} | {label} | "
                + " | ".join(f"{row[f'{part}.{k}']:.3f}" for k in TABLE2_KEYS)
                + " |"
            )
    return out + [""]


def _contact_section(s: dict) -> list[str]:
    ps, rel = s["profile_scale"], s["meta"]["figures"]
    out = ["## Beyond the paper: the MuJoCo contact trot", "",
           "The paper never trotted eq. 35 under contact; its only hardware trot was on a "
           "slope. These runs play the same kind of plan feed-forward through position "
           "servos in MuJoCo (point feet, a height field, friction as the scene sets it), "
           "where the robot can slip, sag, touch down early and tip over a diagonal; "
           "outcomes as they come.", "",
           f"`profile-scaled` is eq. 35 with its heights times {ps['scale']:.3f} "
           f"(`PROFILE_SCALE`): its mean slope of {ps['paper_slope_deg']:.1f} degrees "
           f"becomes {ps['slope_deg']:.1f} degrees, the slope of the paper's hardware trot, "
           "the one slope the paper shows the feed-forward servo scheme climbing. "
           "`profile` is eq. 35 itself under contact.", "",
           "| terrain | steps | body feedback | outcome | travelled / planned x [m] | "
           "climbed / planned climb [m] | base over terrain min-max [m] | max tilt [rad] | "
           "lateral offset max [m] | touch-down error RMS; mean x, z [m] | "
           "simulated peak M13 / M24 [N m] |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for key, row in s["contact"].items():
        m = row["metrics"]
        out.append(f"| {key} | {row['n_steps']} | {row['feedback']:g} | {_outcome(row)} | "
                   f"{_f(m.get('travelled_x_m'))} / {_f(m.get('planned_x_m'))} | "
                   f"{_f(m.get('climbed_z_m'))} / {_f(m.get('planned_climb_m'))} | "
                   f"{_f(m.get('body_height_over_terrain_min_m'))}-"
                   f"{_f(m.get('body_height_over_terrain_max_m'))} | {_f(m.get('max_tilt_rad'))} | "
                   f"{_f(m.get('lateral_offset_max_m'))} | {_f(m.get('touchdown_error_rms_m'))}; "
                   f"{_f(m.get('touchdown_error_mean_x_m'))}, "
                   f"{_f(m.get('touchdown_error_mean_z_m'))} | "
                   f"{_f(m.get('sim_m13_max_abs_nm'), 1)} / "
                   f"{_f(m.get('sim_m24_max_abs_nm'), 1)} |")  # fmt: skip
    out += ["", f"Body feedback (ours): the base target raised by gain x (planned - measured "
            f"base height), gain {s['feedback_gain']:g}; feed-forward otherwise, the paper's "
            "scheme. Lateral offset: the base's largest distance from its planned y. "
            "Touch-down error: landed minus planned foot centre at each planned touch-down "
            "(a negative mean x: the feet land short of their footholds; a positive mean z: "
            "they meet the ground above them, early). Simulated moments: eq. 37 from the "
            "robot's momentum in MuJoCo, contact impacts included.", "",
            "How a feed-forward trot on point feet falls: a diagonal stance is an inverted "
            "pendulum about its support line with no feedback against roll, so a lateral "
            "offset that the next touch-down does not cancel grows into a roll (the "
            "disturbances below show the same). Whether the slopes' early and short "
            "touch-downs feed it on the profiles can be read from the columns above.", "",
            f"![contact, profile-scaled]({rel}/contact_profile_scaled.png)",
            f"![contact, profile]({rel}/contact_profile.png)",
            f"![contact, base]({rel}/contact_body.png)",
            f"![rough, Fig. 8b's kind]({rel}/fig8b_rough.png)",
            f"![moments rough]({rel}/fig12_moments_rough.png)",
            f"![moments step]({rel}/fig12_moments_step.png)", ""]  # fmt: skip
    return out


def _methods_section(s: dict) -> list[str]:
    rel, ms = s["meta"]["figures"], s["methods"]
    out = ["## The step: 3D ZMP against the zero-height ZMP (Fig. 10)", "",
           "Eq. 37 about the supporting diagonal [N m]: point mass and multibody on the plan "
           "(the paper's kind), and in the MuJoCo run (beyond the paper). The step's height "
           "and edge are ours (`terrain.py`); the paper does not give them.", "",
           "| method | outcome | point mass peak M13 / M24 | point mass RMS M13 / M24 | "
           "multibody peak M13 / M24 | simulated peak M13 / M24 |",
           "|---|---|---|---|---|---|"]  # fmt: skip
    for key, row in ms.items():
        m = row["metrics"]
        out.append(f"| {key} | {_outcome(row)} | {_f(m['pm_m13_max_abs_nm'])} / "
                   f"{_f(m['pm_m24_max_abs_nm'])} | {_f(m['pm_m13_rms_nm'])} / "
                   f"{_f(m['pm_m24_rms_nm'])} | {_f(m['mb_m13_max_abs_nm'], 2)} / "
                   f"{_f(m['mb_m24_max_abs_nm'], 2)} | {_f(m.get('sim_m13_max_abs_nm'), 1)} / "
                   f"{_f(m.get('sim_m24_max_abs_nm'), 1)} |")  # fmt: skip
    peak = {k: max(ms[k]["metrics"]["pm_m13_max_abs_nm"], ms[k]["metrics"]["pm_m24_max_abs_nm"])
            for k in ("zmp3d", "zmp-ground")}  # fmt: skip
    lower = "lower" if peak["zmp3d"] < peak["zmp-ground"] else "not lower"
    out += ["", f"The 3D ZMP's planned point-mass peak ({peak['zmp3d']:.3f} N m) is {lower} "
            f"than the zero-height ZMP's ({peak['zmp-ground']:.3f} N m), as in Fig. 10(d).", "",
            f"![methods]({rel}/fig10_methods.png)", ""]  # fmt: skip
    return out


def _disturbance_section(s: dict) -> list[str]:
    rows, rel = s["disturbances"], s["meta"]["figures"]
    out = [
        f"## Beyond the paper: disturbances mid-trot (flat, at {s['disturbance_time_s']:g} s, "
        "mid-swing)",
        "",
        "The paper has no disturbance experiment; these runs feed the cross-robot "
        "comparison. Lateral: a constant force toward +y on the base for the push's "
        f"duration. Ball: the humanoid's pendulum scaled to this robot ({s['ball_mass_kg']:.2f} "
        "kg), at the bottom of its swing beside the base's side (lateral) or front "
        "(head-on), moving at the speed of its drop height.",
        "",
        "| disturbance | size | feedback | outcome | lateral offset max [m] | max tilt [rad] "
        "| ball impulse [N s] | ball peak force [N] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        m = row["metrics"]
        unit = "N s" if row["kind"] == "lateral" else "m drop"
        out.append(f"| {row['kind']} | {row['size']:g} {unit} | {row['feedback']:g} | "
                   f"{_outcome(row)} | {_f(m.get('lateral_offset_max_m'))} | "
                   f"{_f(m.get('max_tilt_rad'))} | {_f(m.get('ball_impulse_n_s'), 2)} | "
                   f"{_f(m.get('ball_peak_force_n'), 0)} |")  # fmt: skip
    out.append("")
    for kind, unit in (("lateral", "N s"), ("ball_lateral", "m drop"), ("ball_frontal", "m drop")):
        for gain in sorted({r["feedback"] for r in rows}):
            sizes = [r["size"] for r in rows if r["kind"] == kind and r["feedback"] == gain]
            ok = [r["size"] for r in rows if r["kind"] == kind and r["feedback"] == gain
                  and r["outcome"] == "survived"]  # fmt: skip
            said = f"up to {max(ok):g} {unit}" if ok else "none of them"
            out.append(
                f"- {kind}, feedback {gain:g}: of {', '.join(f'{v:g}' for v in sizes)} "
                f"{unit}, survived {said}."
            )
    return out + ["", f"![disturbance]({rel}/fig_disturbance.png)", ""]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short trots, fewer levels")
    parser.add_argument("--out", type=Path, default=None, help="markdown file to write")
    args = parser.parse_args(argv)
    if args.out is None:
        doc = Path(tempfile.mkdtemp()) / DOC.name if args.quick else DOC
    else:
        doc = args.out
    fig_dir = doc.parent / FIG_SUBDIR
    fig_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    measurements = measure(args.quick, fig_dir)
    meta = {"command": "python scripts/reproduce_paper002.py" + (" --quick" if args.quick else ""),
            "date": datetime.date.today().isoformat(), "machine": platform.machine(),
            "cores": os.cpu_count(), "python": platform.python_version(),
            "mujoco": mujoco.__version__, "minutes": (time.perf_counter() - t0) / 60.0,
            "figures": str(fig_dir.relative_to(doc.parent))}  # fmt: skip
    doc.write_text(render(summarise(measurements, meta)))
    _progress(f"wrote {doc} and {fig_dir} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
