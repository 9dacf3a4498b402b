#!/usr/bin/env python
"""Reproduce paper 002 (3D-ZMP stable trot of a quadruped over uneven terrain).

Plans and simulates (MuJoCo, feed-forward position servos) the trot over the flat,
rough, step and eq. 35 profile terrains; compares the 3D ZMP with the zero-height ZMP
method on the step (eq. 37 tumbling moments, point mass and multibody, and in the
simulation); the three tumbling-moment reductions of Table 2; the point-mass ZMP
tracking error; and the cross-robot disturbances (lateral impulse, pendulum ball).
Writes docs/results_paper002.md and small figures like Fig. 8-13 in
docs/figures/paper002/.

    python scripts/reproduce_paper002.py [--quick] [--out FILE]

``--quick`` (8-step trots, fewer disturbance levels) is a smoke test; it writes to a
temporary folder unless ``--out`` is given.
"""

from __future__ import annotations

import argparse
import math
import platform
import sys
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from optobal.controllers.quadruped_zmp3d.experiment import (  # noqa: E402
    TrotResult,
    run_experiment,
)
from optobal.controllers.quadruped_zmp3d.moments import (  # noqa: E402
    multibody_moments,
    point_mass_moments,
)
from optobal.controllers.quadruped_zmp3d.params import RobotGeometry  # noqa: E402
from optobal.controllers.quadruped_zmp3d.scenario import (  # noqa: E402
    FOOTHOLD_RULES,
    TrotConfig,
    make_plan,
    scenario_footholds,
)
from optobal.controllers.quadruped_zmp3d.terrain import make_terrain  # noqa: E402
from optobal.robots.quadruped_zmp3d import BALL_MASS_KG  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "results_paper002.md"
FIG_SUBDIR = Path("figures") / "paper002"
#: Steps of the terrain and comparison trots (16 x 0.4 s + two 1 s dwells = 8.4 s).
N_STEPS = 16
#: Body-position feedback gain of the beyond-the-paper runs (the step needs it).
FEEDBACK_GAIN = 0.5
#: Mid-trot disturbance time [s]: step 6 of 16 starts at 1 + 5 x 0.4 = 3.0 s; 3.2 s is
#: mid-swing of that step (a diagonal stance).
DISTURBANCE_TIME_S = 3.2
IMPULSES_N_S = (0.25, 0.5, 1.0, 3.0)
DROP_HEIGHTS_M = (0.002, 0.01, 0.05, 0.13)
#: The document's disturbance names -> the scenario's (`TrotConfig`): a push from the
#: right (toward +y; its size the impulse), the ball from the left or from ahead (its
#: size the drop height).
DISTURBANCES = {
    "lateral": {"disturbance": "push", "azimuth_deg": -90.0},
    "ball_lateral": {"disturbance": "ball", "azimuth_deg": 90.0},
    "ball_frontal": {"disturbance": "ball", "azimuth_deg": 0.0},
}
#: Paper Table 2 (terrain 6-a, planned multibody moments) [N m].
PAPER_TABLE2 = {
    "none": (0.2897, 0.2801, 0.0809, 0.0197, 3.1206, 1.6440),
    "double_step_time": (0.1097, 0.0925, 0.0647, 0.0065, 0.9361, 0.5978),
    "constant_velocity_swing": (0.3461, 0.3500, 0.0693, 0.0094, 3.4657, 2.5948),
    "roll_adjustment": (0.2809, 0.3005, 0.0044, 0.0254, 1.8399, 2.2211),
}
REDUCTION_NAMES = {
    "none": "main method",
    "double_step_time": "doubled step time",
    "constant_velocity_swing": "constant-velocity swing",
    "roll_adjustment": "roll adjustment",
}
#: Knee limit of robot.xml (-2.3 rad) -> nearest foot-to-hip distance [m]; the planner's
#: farthest (REACH_FRACTION 0.95 of the 1 m leg) [m]; the swing clearance (2 cm) [m].
KNEE_LIMIT_RAD = 2.3
REACH_M = 0.95
CLEARANCE_M = 0.02


def _progress(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def _run(label: str, **kw) -> TrotResult:
    t0 = time.perf_counter()
    r = run_experiment(TrotConfig(**kw))
    _progress(f"  {label}: {r.outcome} ({time.perf_counter() - t0:.1f} s)")
    return r


# ---------------------------------------------------------------------------------------
# Runs


def run_terrains(n: int) -> dict[str, TrotResult]:
    out = {}
    for terrain in ("flat", "rough", "step"):
        out[terrain] = _run(terrain, terrain=terrain, n_steps=n)
    out["flat+fb"] = _run("flat+fb", terrain="flat", n_steps=n, body_feedback_gain=FEEDBACK_GAIN)
    out["step+fb"] = _run("step+fb", terrain="step", n_steps=n, body_feedback_gain=FEEDBACK_GAIN)
    return out


def profile_status(n: int) -> dict:
    """The eq. 35 profile: the foothold rule's plan and where it becomes infeasible."""
    config = TrotConfig(terrain="profile", n_steps=n)
    footholds = scenario_footholds(config, config.gait())
    try:
        make_plan(config)
        error = ""
    except ValueError as exc:
        error = str(exc)
    return {"config": config, "footholds": footholds, "error": error}


def run_methods(n: int) -> dict[str, TrotResult]:
    out = {}
    for method in ("zmp3d", "zmp-ground"):
        for gain in (0.0, FEEDBACK_GAIN):
            key = f"{method}{'+fb' if gain else ''}"
            out[key] = _run(
                key, terrain="step", n_steps=n, controller=method, body_feedback_gain=gain
            )
    return out


def plan_reductions(n: int) -> dict[str, dict]:
    """Table 2 on the planned multibody motion (no simulation needed)."""
    out = {}
    for red in PAPER_TABLE2:
        t0 = time.perf_counter()
        plan = make_plan(TrotConfig(terrain="step", n_steps=n, reduction=red))
        mb = multibody_moments(plan)
        out[red] = {"plan": plan, "mb": mb, "stats": mb.stats()}
        _progress(f"  reduction {red} ({time.perf_counter() - t0:.1f} s)")
    return out


def run_disturbances(quick: bool) -> list[tuple[str, float, float, TrotResult]]:
    rows = []
    impulses = IMPULSES_N_S[1:3] if quick else IMPULSES_N_S
    drops = DROP_HEIGHTS_M[1:3] if quick else DROP_HEIGHTS_M
    cases = [("lateral", m) for m in impulses]
    cases += [(k, h) for k in ("ball_lateral", "ball_frontal") for h in drops]
    for kind, mag in cases:
        size = {"push_impulse_n_s": mag} if kind == "lateral" else {"drop_height_m": mag}
        for gain in (0.0, FEEDBACK_GAIN):
            r = _run(
                f"{kind} {mag:g} fb {gain:g}",
                terrain="flat",
                n_steps=N_STEPS,
                **DISTURBANCES[kind],
                **size,
                onset_s=DISTURBANCE_TIME_S,
                body_feedback_gain=gain,
            )
            rows.append((kind, mag, gain, r))
    return rows


# ---------------------------------------------------------------------------------------
# Figures


def _save(fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=72)
    plt.close(fig)


def fig_zmp(result: TrotResult, path: Path) -> None:
    """Fig. 8: CoG, reference and resultant (point-mass) ZMP along x, y, z."""
    cog = result.plan.cog
    fig, ax = plt.subplots(1, 3, figsize=(10, 3))
    for i, name in enumerate("XYZ"):
        ax[i].plot(cog.t_s, cog.position_m[:, i], "b-", label="CoG")
        ax[i].plot(cog.t_s, cog.zmp_reference_m[:, i], "r-", label="reference ZMP")
        ax[i].plot(cog.t_s, cog.zmp_m[:, i], "k--", label="resultant ZMP")
        ax[i].set(xlabel="time [s]", ylabel=f"{name} [m]")
    ax[0].legend(fontsize=7)
    fig.suptitle(f"{result.config.terrain}: point-mass ZMP tracking (cf. Fig. 8)", fontsize=9)
    _save(fig, path)


def fig_swing(result: TrotResult, path: Path) -> None:
    """Fig. 9: the legs' planned x-z paths over the terrain."""
    plan = result.plan
    ts = np.arange(0.0, plan.timeline.duration_s, 0.005)
    feet = np.array([plan.foot_contacts_m(float(t))[0] for t in ts])
    fig, ax = plt.subplots(2, 2, figsize=(8, 5), sharex=True)
    for leg in range(4):
        a = ax.flat[leg]
        y = float(feet[0, leg, 1])
        xs = np.linspace(feet[:, leg, 0].min() - 0.2, feet[:, leg, 0].max() + 0.2, 300)
        a.plot(xs, plan.terrain.height(xs, np.full_like(xs, y)), "k-", lw=1, label="terrain")
        a.plot(feet[:, leg, 0], feet[:, leg, 2], "r-", lw=1, label=f"leg {leg + 1}")
        a.set(xlabel="x [m]", ylabel="z [m]")
        a.legend(fontsize=7)
    fig.suptitle(f"{result.config.terrain}: planned foot paths (cf. Fig. 9)", fontsize=9)
    _save(fig, path)


def fig_body(results: dict[str, TrotResult], path: Path) -> None:
    """Body height over the terrain and tilt, simulated (Fig. 11's body motion)."""
    fig, ax = plt.subplots(1, 2, figsize=(9, 3))
    for key, r in results.items():
        run = r.run
        ax[0].plot(run.t_s, run.base_pos_m[:, 2] - run.terrain_under_base_m, label=key)
        ax[1].plot(run.t_s, run.tilt_rad, label=key)
    ax[0].set(xlabel="time [s]", ylabel="base height over terrain [m]")
    ax[1].set(xlabel="time [s]", ylabel="tilt from plan [rad]")
    ax[0].legend(fontsize=7)
    _save(fig, path)


def fig_profile(status: dict, path: Path) -> None:
    """Eq. 35 with its gentle patches, the rule's footholds and where the plan fails."""
    terrain = make_terrain("eq35")
    xs = np.linspace(-0.2, 3.4, 2000)
    z = terrain.height(xs, 0 * xs)
    slope = np.degrees(np.arctan(np.abs(terrain.gradient(xs, 0 * xs)[:, 0])))
    fig, ax = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    ax[0].plot(xs, z, "k-", lw=1, label="eq. 35")
    for lim, c in ((25, "g"), (50, "orange")):
        zz = np.where(slope <= lim, z, np.nan)
        ax[0].plot(xs, zz, "-", color=c, lw=3, alpha=0.6, label=f"slope <= {lim} deg")
    f = status["footholds"].footholds
    ax[0].plot(f[..., 0].ravel(), f[..., 2].ravel(), "bo", ms=3, label="rule's footholds")
    ax[0].set(ylabel="z [m]", title="profile (eq. 35): gentle patches and the foothold rule")
    ax[0].legend(fontsize=7)
    ax[1].plot(xs, slope, "k-", lw=1)
    ax[1].axhline(math.degrees(math.atan(1.2)), color="r", ls="--", label="friction cone (1.2)")
    ax[1].set(xlabel="x [m]", ylabel="|slope| [deg]")
    ax[1].legend(fontsize=7)
    _save(fig, path)


def fig_methods(methods: dict[str, TrotResult], path: Path) -> None:
    """Fig. 10: CoG z of both methods on the step and their point-mass moments."""
    fig, ax = plt.subplots(1, 2, figsize=(9, 3))
    for key in ("zmp3d", "zmp-ground"):
        r = methods[key]
        cog = r.plan.cog
        ax[0].plot(cog.t_s, cog.position_m[:, 2], label=key)
        pm = point_mass_moments(r.plan)
        ax[1].plot(pm.t_s, np.nan_to_num(pm.m13_nm) + np.nan_to_num(pm.m24_nm), label=key)
    ax[0].set(xlabel="time [s]", ylabel="CoG z [m]", title="step: CoG height (cf. Fig. 10c)")
    ax[1].set(xlabel="time [s]", ylabel="M [N m]", title="point-mass moment (cf. Fig. 10d)")
    ax[0].legend(fontsize=7)
    _save(fig, path)


def fig_moments(result: TrotResult, path: Path, title: str) -> None:
    """Fig. 12: planned multibody M13, M24 and the simulated (MuJoCo) moments."""
    mb = multibody_moments(result.plan)
    run = result.run
    fig, ax = plt.subplots(1, 2, figsize=(9, 3))
    for a, key, d in ((ax[0], "m13_nm", 13), (ax[1], "m24_nm", 24)):
        sim = np.where(run.moment_diagonal == d, run.moment_nm, np.nan)
        a.plot(run.t_s, sim, color="0.7", lw=0.8, label="simulated (MuJoCo)")
        a.plot(mb.t_s, getattr(mb, key), "b-", label="multibody, planned")
        a.set(xlabel="time [s]", ylabel=f"M{d} [N m]", ylim=(-8, 8))
    ax[0].legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    _save(fig, path)


def fig_reductions(reductions: dict[str, dict], path: Path) -> None:
    """Fig. 13: planned multibody M13 + M24 for the reductions."""
    fig, ax = plt.subplots(1, 1, figsize=(8, 3))
    for red, d in reductions.items():
        mb = d["mb"]
        ax.plot(mb.t_s, np.nan_to_num(mb.m13_nm) + np.nan_to_num(mb.m24_nm),
                lw=0.8, label=REDUCTION_NAMES[red])  # fmt: skip
    ax.set(xlabel="time [s]", ylabel="M about the support [N m]",
           title="step: planned multibody moment per reduction (cf. Fig. 13)")  # fmt: skip
    ax.legend(fontsize=7)
    _save(fig, path)


def fig_disturbance(rows, path: Path) -> None:
    fig, ax = plt.subplots(1, 2, figsize=(9, 3))
    for kind, mag, gain, r in rows:
        if mag not in (0.5, 0.01):
            continue
        run = r.run
        lab = f"{kind} {mag:g} fb {gain:g}"
        ax[0].plot(run.t_s, run.base_pos_m[:, 1] - run.planned_base_pos_m[:, 1], label=lab)
        ax[1].plot(run.t_s, run.tilt_rad, label=lab)
    for a in ax:
        a.axvline(DISTURBANCE_TIME_S, color="k", ls=":", lw=0.8)
    ax[0].set(xlabel="time [s]", ylabel="base y - plan [m]")
    ax[1].set(xlabel="time [s]", ylabel="tilt from plan [rad]")
    ax[0].legend(fontsize=6)
    _save(fig, path)


# ---------------------------------------------------------------------------------------
# The document


def _f(x: float, nd: int = 3) -> str:
    return "-" if x is None or not np.isfinite(x) else f"{x:.{nd}f}"


def _outcome(r: TrotResult) -> str:
    return r.outcome if r.outcome == "survived" else f"{r.outcome} ({r.reason})"


def staircase() -> list[tuple[float, float, float, float]]:
    """The profile's friction-admissible patches (|slope| <= atan 1.2 = 50 deg): start,
    end [m], mean height [m], riser up to the next patch [m]."""
    terrain = make_terrain("eq35")
    xs = np.arange(0.0, 3.4, 0.005)
    z = terrain.height(xs, 0 * xs)
    ok = np.degrees(np.arctan(np.abs(terrain.gradient(xs, 0 * xs)[:, 0]))) <= math.degrees(
        math.atan(1.2)
    )
    patches, start = [], None
    for i, o in enumerate(ok):
        if o and start is None:
            start = i
        if (not o or i == len(ok) - 1) and start is not None:
            end = i if not o else i + 1
            if xs[end - 1] - xs[start] >= 0.02:  # wide enough for the 2 cm foot
                patches.append((xs[start], xs[end - 1], float(z[start:end].mean())))
            start = None
    out = []
    for k, (a, b, h) in enumerate(patches):
        riser = patches[k + 1][2] - h if k + 1 < len(patches) else 0.0
        out.append((float(a), float(b), h, riser))
    return out


def write_doc(
    terrains, profile, methods, reductions, disturbances, quick, wall_s, fig_dir, doc
) -> None:
    rel = fig_dir.relative_to(doc.parent)
    geo = RobotGeometry()
    l1, l2 = geo.thigh_length_m, geo.shank_length_m
    d_min = math.sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * math.cos(KNEE_LIMIT_RAD))
    lines: list[str] = []
    w = lines.append
    w("# Paper 002 reproduced: 3D-ZMP trot over uneven terrain")
    w("")
    w("Khorram & Moosavian 2015 (`../shared/seeds/002_*.txt`); controller notes in")
    w("[controllers/quadruped_zmp3d.md](controllers/quadruped_zmp3d.md). Generated by")
    w(f"`python scripts/reproduce_paper002.py{' --quick' if quick else ''}` in {wall_s:.0f} s")
    w(f"(Python {platform.python_version()}, MuJoCo {mujoco.__version__}, {platform.machine()}).")
    w("All runs are deterministic (no noise: the plan is feed-forward).")
    w("")
    w("The paper simulates its own 18-DoF dynamic model following the plan; we follow it")
    w("in MuJoCo with position servos (kp 3000 N m/rad), point feet (2 cm spheres),")
    w("friction 1.2 and a height field, so the simulated robot can slip, sag, touch down")
    w('early and tip over a diagonal: "planned" numbers below are the paper\'s kind,')
    w('"simulated" ones are beyond it.')
    w("")
    w("## Trotting over the terrains (feed-forward, 16 steps, 0.4 s)")
    w("")
    w("| terrain | outcome | travelled / planned x [m] | climbed [m] | base over terrain "
      "min-max [m] | max tilt [rad] | touch-down error RMS [m] | ZMP tracking RMS / max "
      "[mm] |")  # fmt: skip
    w("|---|---|---|---|---|---|---|---|")
    for key, r in terrains.items():
        m = r.metrics
        w(
            f"| {key} | {_outcome(r)} | {_f(m.get('travelled_x_m'))} / "
            f"{_f(m.get('planned_x_m'))} | {_f(m.get('climbed_z_m'))} | "
            f"{_f(m.get('body_height_over_terrain_min_m'))}-"
            f"{_f(m.get('body_height_over_terrain_max_m'))} | {_f(m.get('max_tilt_rad'))} | "
            f"{_f(m.get('touchdown_error_rms_m'))} | "
            f"{1e3 * m['zmp_tracking_error_rms_m']:.2f} / "
            f"{1e3 * m['zmp_tracking_error_max_m']:.1f} |"
        )
    w("")
    w(f"`+fb`: with the body-height feedback (gain {FEEDBACK_GAIN}, beyond the paper's")
    w("feed-forward scheme; height only, see the disturbances below). Point-mass ZMP")
    w("tracking error: |resultant - reference| of the cart-table model along the plan")
    w('(the paper\'s Fig. 8 "very small"); its max is the')
    w("z jump at a skew switching point (eq. 19), which a continuous CoG cannot follow.")
    w("")
    w(f"![rough ZMP]({rel}/fig08_zmp_rough.png)")
    w(f"![step ZMP]({rel}/fig08_zmp_step.png)")
    w(f"![rough feet]({rel}/fig09_feet_rough.png)")
    w(f"![body]({rel}/fig11_body.png)")
    w("")
    w("## The eq. 35 profile (paper Fig. 6a, 8a, 9, 12): not traversed")
    w("")
    rule = FOOTHOLD_RULES["profile"]
    w("Foothold rule (ours; the paper's footholds were chosen by hand): the regular trot")
    w(f"pattern, each landing moved along x (up to {rule[2]} m, never backwards) to the")
    w(f"nearest point whose ground within {rule[0]} m is planar (the step's edge rule) and")
    w(f"no steeper than {rule[1]:g} degrees; the front feet start at x = {0.4 + rule[3]:g} m,")
    w("off the sqrt cusp at 0.4 m. Result of planning 16 steps with it:")
    w("")
    w(f"> {profile['error'] or 'feasible'}")
    w("")
    w("Why (physics first): eq. 35 as printed is a staircase, not a slope. Its cosine")
    w("ripple (amplitude 0.15 sqrt(s), slope term 1.5 sin(20 sqrt(s))) beats the rising")
    w("trend, so the ground is gentle only on short patches and 40-86 degrees steep")
    w("between them. Where the friction cone of mu 1.2 (50 degrees) admits a loaded")
    w("point foot:")
    w("")
    w("| patch x [m] | height [m] | riser to the next patch [m] |")
    w("|---|---|---|")
    for a, b, h, riser in staircase():
        w(f"| {a:.3f}-{b:.3f} | {h:.2f} | {riser:.2f} |")
    w("")
    w(f"A foot stepping up a riser r must pass above its top (clearance {CLEARANCE_M} m) while")
    w(f"its hip stays at least {d_min:.3f} m away (the knee's -2.3 rad limit) and, at")
    w(f"lift-off, at most {REACH_M} m from the foot on the lower patch: r <= "
      f"{REACH_M - d_min - CLEARANCE_M:.2f} m + the hip's rise during that swing.")  # fmt: skip
    w("The 3D-ZMP plan holds the CoG omega g = 0.7 m above the supporting diagonal, so the")
    w("hip rises only as the feet do; the plan fails already at the first riser (the")
    w("message above: a front foot climbing onto the 0.26 m patch comes within 0.44 m of")
    w("its hip), and the 0.50 and 0.66 m risers exceed the bound outright. Putting feet on")
    w("the risers instead would need mu > 1.2: between the patches the ground is steeper")
    w("than 50 degrees throughout (64-86 at the steepest). The paper's Fig. 9 shows a")
    w("traverse, but its simulation is its own dynamic model following the plan (no")
    w("contact or friction limit is mentioned) and its footholds are not given. No")
    w("feedback can help: the limit is the plan's kinematics, before any simulation. So")
    w("Fig. 8a, 9, 12 and Table 2 are reproduced on the rough and step terrains instead.")
    w("")
    w(f"![profile]({rel}/fig06_profile.png)")
    w("")
    w("## Step: 3D ZMP against the zero-height ZMP (Kalakrishnan et al.)")
    w("")
    w("Step 0.1 m high at x = 0.5 m (the paper does not give its size). Eq. 37 moments")
    w("about the supporting diagonal [N m]: point mass and multibody on the plan (the")
    w("paper's kind), and in the MuJoCo run (contact impacts included).")
    w("")
    w("| method | outcome | point mass peak M13 / M24 | point mass RMS | multibody peak "
      "M13 / M24 | multibody RMS | simulated peak M13 / M24 |")  # fmt: skip
    w("|---|---|---|---|---|---|---|")
    for key, r in methods.items():
        m = r.metrics
        w(
            f"| {key} | {_outcome(r)} | {_f(m['pm_m13_max_abs_nm'])} / "
            f"{_f(m['pm_m24_max_abs_nm'])} | {_f(m['pm_m13_rms_nm'])} / {_f(m['pm_m24_rms_nm'])}"
            f" | {_f(m['mb_m13_max_abs_nm'], 2)} / {_f(m['mb_m24_max_abs_nm'], 2)} | "
            f"{_f(m['mb_m13_rms_nm'], 2)} / {_f(m['mb_m24_rms_nm'], 2)} | "
            f"{_f(m['sim_m13_max_abs_nm'], 1)} / {_f(m['sim_m24_max_abs_nm'], 1)} |"
        )
    w("")
    w("Paper Fig. 10(d): the ground method's point-mass moment reaches about 0.5 N m when")
    w("the ZMP must leave the ground (its step is higher than ours and unstated); ours is")
    w("smaller because our step is 0.1 m. The 3D ZMP keeps it at the solver's residual.")
    w("Multibody moments are the legs' (Table 1: 0.2 kg per leg): the same for both methods")
    w("to within 10 %; the simulated ones are dominated by touch-down impacts.")
    w("")
    w(f"![methods]({rel}/fig10_methods.png)")
    w(f"![moments step]({rel}/fig12_moments_step.png)")
    w(f"![moments rough]({rel}/fig12_moments_rough.png)")
    w("")
    w("## Table 2: tumbling-moment reductions (planned multibody, step, 16 steps)")
    w("")
    w("Ours on the step scenario; the paper's (in brackets) on terrain 6-a, which we cannot")
    w("plan (see the profile above).")
    w("")
    w("| method | std M13 / M24 | mean M13 / M24 | max abs M13 / M24 |")
    w("|---|---|---|---|")
    for red, d in reductions.items():
        s = d["stats"]
        p = PAPER_TABLE2[red]
        w(
            f"| {REDUCTION_NAMES[red]} | {s['m13_std_nm']:.3f} / {s['m24_std_nm']:.3f} "
            f"({p[0]:.2f} / {p[1]:.2f}) | {s['m13_mean_nm']:.3f} / {s['m24_mean_nm']:.3f} "
            f"({p[2]:.2f} / {p[3]:.2f}) | {s['m13_max_abs_nm']:.2f} / "
            f"{s['m24_max_abs_nm']:.2f} ({p[4]:.2f} / {p[5]:.2f}) |"
        )
    w("")
    w("Agreement: the ordering (doubling the step time best, about -60 % in std, the")
    w("constant-velocity swing worse, the roll adjustment a small peak reduction) and the")
    w("std magnitudes (0.1-0.35 N m). Disagreement: our means are about 0.49 N m against")
    w("the paper's 0.01-0.08 N m: the static offset of our legs' CoMs (knees bent backwards,")
    w("so every shank's CoM lies behind its hip) from the planned point mass; the paper's")
    w("leg posture is not given. Our peaks are lower because our step is a smaller")
    w("obstacle than terrain 6-a.")
    w("")
    w(f"![reductions]({rel}/fig13_reductions.png)")
    w("")
    w("## Disturbances mid-trot (flat, 16 steps, at 3.2 s = mid-swing of step 6)")
    w("")
    w("Lateral impulse: a constant force toward +y on the base for 0.1 s. Ball: the")
    w(f"humanoid's pendulum scaled to this robot ({BALL_MASS_KG:.2f} kg on the 1 m rod),")
    w("hanging at the bottom of its swing 2 mm from the base's side (lateral, from +y) or")
    w("front (frontal, head-on), moving at sqrt(2 g dh); withdrawn after 0.5 s.")
    w("")
    w("| disturbance | magnitude | feedback | outcome | lateral offset max [m] | max tilt "
      "[rad] | ball impulse on the robot [N s] | ball peak force [N] |")  # fmt: skip
    w("|---|---|---|---|---|---|---|---|")
    for kind, mag, gain, r in disturbances:
        m = r.metrics
        unit = "N s" if kind == "lateral" else "m drop"
        w(
            f"| {kind} | {mag:g} {unit} | {gain:g} | {_outcome(r)} | "
            f"{_f(m.get('lateral_offset_max_m'))} | {_f(m.get('max_tilt_rad'))} | "
            f"{_f(m.get('ball_impulse_n_s', float('nan')), 2)} | "
            f"{_f(m.get('ball_peak_force_n', float('nan')), 0)} |"
        )
    w("")
    w("The paper has no disturbance experiment; these runs are for the cross-robot")
    w("comparison. A feed-forward trot on point feet has no balance feedback: a diagonal")
    w("stance is an inverted pendulum about its support line, so lateral momentum that")
    w("the next touch-down does not cancel grows into a roll. Feed-forward, the trot keeps")
    w("going after a 0.5 N s lateral impulse (0.05 m/s) and falls after 1 N s; every")
    w("lateral ball tested falls it, the smallest (2 mm drop, 0.2 m/s) delivering about")
    w("0.7 N s (it bounces off the stiff base: up to twice its 0.41 N s momentum). Head-on")
    w("balls up to 1 cm drop are survived although they deliver more (1.4-1.9 N s: the")
    w("robot walks into the ball), because a push along the walking direction does not")
    w("roll the diagonal.")
    w("")
    w("Body feedback (ours, beyond the paper). It first shifted the whole base target by")
    w("gain x (planned - measured base position), x, y and z. With gain 0.5 that fell the")
    w("flat trot with no push at all (base tilted 0.506 rad at 5.72 s; 0.25 N s fell at")
    w("5.58 s, i.e. the push was incidental): from about 3 s the base's deviation normal")
    w("to the supporting diagonal alternated sign and grew step by step (10, 10, 33, 35,")
    w("81, 213 mm). Per axis, gain 0.5 on flat: x only, y only, z only survived, x+z fell")
    w("(6.28 s), x+y survived with 0.24 rad tilt; gain 0.25 survived, 1.0 fell (4.64 s).")
    w("Physics: in a diagonal stance the point feet's forces act on the support line, so")
    w("(eq. 37) only gravity has a moment about it; moving the body sideways or along x")
    w("(the diagonal is oblique, an x shift is 0.35 of it normal to the line) relative to")
    w("the stance feet cannot move the CoM relative to the line, it rolls the body")
    w("instead, and the measured horizontal deviation is mostly that roll: a loop from roll")
    w("to more roll, fed alternately by the two diagonals. On the step the z part alone")
    w("does the work (x only fell at 3.74 s, y only at 4.60 s, z only survived with tilt")
    w("0.020 rad against 0.089 with x, y, z): the servos' sag under load. So the feedback")
    w("now acts on the body height only; the rows above are with it. With it the lateral")
    w("impulse limit is close to the feed-forward one (survives 0.4 N s, falls at 0.5,")
    w("against 0.5 / 0.6 N s feed-forward; not in the table).")
    w("")
    w(f"![disturbance]({rel}/fig_disturbance.png)")
    w("")
    doc.write_text("\n".join(lines) + "\n")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="8-step trots, fewer levels")
    parser.add_argument("--out", type=Path, default=None, help="markdown file to write")
    args = parser.parse_args(argv)
    if args.out is None:
        doc = Path(tempfile.mkdtemp()) / "results_paper002.md" if args.quick else DOC
    else:
        doc = args.out
    fig_dir = doc.parent / FIG_SUBDIR
    fig_dir.mkdir(parents=True, exist_ok=True)
    n = 8 if args.quick else N_STEPS
    t0 = time.perf_counter()
    _progress("terrains")
    terrains = run_terrains(n)
    profile = profile_status(n)
    _progress("methods")
    methods = run_methods(n)
    _progress("reductions")
    reductions = plan_reductions(n)
    _progress("disturbances")
    disturbances = run_disturbances(args.quick)
    _progress("figures")
    fig_zmp(terrains["rough"], fig_dir / "fig08_zmp_rough.png")
    fig_zmp(terrains["step"], fig_dir / "fig08_zmp_step.png")
    fig_swing(terrains["rough"], fig_dir / "fig09_feet_rough.png")
    fig_body(terrains, fig_dir / "fig11_body.png")
    fig_profile(profile, fig_dir / "fig06_profile.png")
    fig_methods(methods, fig_dir / "fig10_methods.png")
    fig_moments(terrains["step+fb"], fig_dir / "fig12_moments_step.png", "step (feedback 0.5)")
    fig_moments(terrains["rough"], fig_dir / "fig12_moments_rough.png", "rough (feed-forward)")
    fig_reductions(reductions, fig_dir / "fig13_reductions.png")
    fig_disturbance(disturbances, fig_dir / "fig_disturbance.png")
    write_doc(
        terrains,
        profile,
        methods,
        reductions,
        disturbances,
        args.quick,
        time.perf_counter() - t0,
        fig_dir,
        doc,
    )
    _progress(f"wrote {doc} and {fig_dir} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
