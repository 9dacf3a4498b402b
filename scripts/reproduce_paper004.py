#!/usr/bin/env python
"""Reproduce paper 004 (biped posture control with optimal force distribution).

Runs quiet standing, the front and back disturbances of the paper's Fig. 7 (an impulse
and the pendulum ball scaled to body mass), a side push (Fig. 8b) and the controller
without its foot force layer, then finds the largest survivable ball drop height and
impulse from the front and the back by bisection (majority of seeds per step), and
writes docs/results_paper004.md with small figures like Fig. 5-7 in docs/figures/paper004/.

    python scripts/reproduce_paper004.py [--seeds 3] [--quick]

``--quick`` bounds the run (2 s runs, coarse bisection) for a smoke test; it writes to
a temporary folder unless ``--out`` is given.
"""

from __future__ import annotations

import argparse
import math
import platform
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import mujoco

from optobal.controllers.biped_force_distribution.figures import plot_stand
from optobal.controllers.biped_force_distribution.metrics import (
    PAPER_ANGLE_BOUND_RAD,
    PAPER_COM_BOUND_M,
    SETTLE_BAND_M,
)
from optobal.controllers.biped_force_distribution.scenario import StandConfig
from optobal.controllers.biped_force_distribution.stand import StandResult, run_stand
from optobal.robots import biped_force_distribution as facts
from optobal.runs.units import GRAVITY_M_S2

BALL_MASS_KG = facts.DEFAULT_BALL_MASS_KG

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "results_paper004.md"
FIG_DIR = REPO / "docs" / "figures" / "paper004"

#: Paper sec. 4, Fig. 7: the front disturbance came at 5.0 s, the back one at 4.0 s, 8 s shown.
PAPER_TIMES_S = {"front": 5.0, "back": 4.0, "side": 4.0}
#: Where the paper's disturbances came from, as azimuths [deg]: front +x, back -x, side +y.
AZIMUTH_DEG = {"front": 0.0, "back": 180.0, "side": 90.0}
#: The bisection's two kinds: the scenario's disturbance and the field it varies.
KIND_FIELDS = {"ball": ("ball", "drop_height_m"), "impulse": ("push", "push_impulse_n_s")}
RUN_S = 8.0
#: Bisection: onset and watch time of each trial [s]; a fall shows within ~1 s of the hit.
TRIAL_ONSET_S = 0.5
TRIAL_S = 3.0
BALL_BRACKET_M = (0.0, 1.0)  # drop height: 0 to the rod length
BALL_TOL_M = 0.005
IMPULSE_BRACKET_N_S = (0.0, 20.0)
IMPULSE_TOL_N_S = 0.05


def _progress(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def _fmt(value: float, digits: int = 4) -> str:
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def run_cases(duration_s: float) -> list[tuple[str, str, StandResult]]:
    """(name, figure file, result) of each headline run."""

    def at(d: str) -> float:
        return min(PAPER_TIMES_S[d], duration_s / 2)

    def case(kind: str, d: str, **more) -> StandConfig:
        return StandConfig(disturbance=kind, azimuth_deg=AZIMUTH_DEG[d], onset_s=at(d),
                           duration_s=duration_s, **more)  # fmt: skip

    cases = [
        ("quiet standing", "quiet.png", StandConfig(duration_s=duration_s)),
        ("front impulse", "front_impulse.png", case("push", "front")),
        ("back impulse", "back_impulse.png", case("push", "back")),
        ("front ball", "front_ball.png", case("ball", "front")),
        ("back ball", "back_ball.png", case("ball", "back")),
        ("side impulse", "side_impulse.png", case("push", "side")),
        ("front impulse, no foot force control", "",
         case("push", "front", controller="force-distribution-no-admittance")),
    ]  # fmt: skip
    out = []
    for name, fig, config in cases:
        t0 = time.perf_counter()
        result = run_stand(config)
        _progress(f"{name}: {result.outcome} ({time.perf_counter() - t0:.1f} s)")
        out.append((name, fig, result))
    return out


def _survived(result: StandResult) -> bool:
    return result.outcome == "survived"


def _within_bounds(result: StandResult) -> bool:
    return _survived(result) and result.metrics["within_paper_bounds"] == 1.0


#: Criteria of the bisection: standing at the end, or also within the paper's bounds.
CRITERIA: dict[str, Callable[[StandResult], bool]] = {
    "survived": _survived,
    "within the paper's bounds": _within_bounds,
}


def survives(
    make: Callable[[float, int], StandConfig],
    value: float,
    seeds: int,
    passes: Callable[[StandResult], bool] = _survived,
) -> bool:
    """Majority verdict over ``seeds`` seeds (stops once the majority is decided)."""
    ok = bad = 0
    need = seeds // 2 + 1
    for seed in range(seeds):
        if passes(run_stand(make(value, seed))):
            ok += 1
        else:
            bad += 1
        if ok >= need or bad >= need:
            break
    return ok >= need


def bisect(
    make: Callable[[float, int], StandConfig],
    bracket: tuple[float, float],
    tol: float,
    seeds: int,
    passes: Callable[[StandResult], bool] = _survived,
) -> tuple[float, float, int]:
    """Largest passing magnitude: (passed, failed) bounds after bisection, and steps."""
    lo, hi = bracket
    steps = 0
    if survives(make, hi, seeds, passes):
        return hi, math.inf, 1
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        steps += 1
        if survives(make, mid, seeds, passes):
            lo = mid
        else:
            hi = mid
    return lo, hi, steps


def run_limits(seeds: int, quick: bool) -> dict[tuple[str, str, str], tuple[float, float, int]]:
    limits = {}
    for criterion, passes in CRITERIA.items():
        for kind, bracket, tol in (
            ("ball", BALL_BRACKET_M, BALL_TOL_M * (8 if quick else 1)),
            ("impulse", IMPULSE_BRACKET_N_S, IMPULSE_TOL_N_S * (8 if quick else 1)),
        ):
            for direction in ("front", "back"):
                key = (criterion, direction, kind)
                limits[key] = _limit(direction, kind, bracket, tol, seeds, passes)
    return limits


def _limit(
    direction: str,
    kind: str,
    bracket: tuple[float, float],
    tol: float,
    seeds: int,
    passes: Callable[[StandResult], bool],
) -> tuple[float, float, int]:
    """One bisection: the largest ``kind`` magnitude from ``direction`` that passes."""

    disturbance, field = KIND_FIELDS[kind]

    def make(value: float, seed: int) -> StandConfig:
        return StandConfig(
            disturbance=disturbance, azimuth_deg=AZIMUTH_DEG[direction], seed=seed,
            onset_s=TRIAL_ONSET_S, duration_s=TRIAL_S, **{field: value},
        )  # fmt: skip

    t0 = time.perf_counter()
    lo, hi, steps = bisect(make, bracket, tol, seeds, passes)
    _progress(f"limit {direction} {kind}: {lo:.3f}..{hi:.3f} ({time.perf_counter() - t0:.0f} s)")
    return lo, hi, steps


ROW_METRICS = (
    ("com_error_max_x_m", 4), ("com_error_max_y_m", 4), ("com_error_max_z_m", 4),
    ("roll_error_max_rad", 4), ("pitch_error_max_rad", 4), ("yaw_error_max_rad", 4),
    ("zmp_inside_fraction", 3), ("zmp_peak_x_m", 3), ("zmp_peak_y_m", 3),
    ("zmp_command_saturated_fraction", 3), ("delivered_impulse_n_s", 2), ("settling_time_s", 2),
)  # fmt: skip


def write_doc(
    cases: list[tuple[str, str, StandResult]],
    limits: dict[tuple[str, str, str], tuple[float, float, int]],
    seeds: int,
    fig_dir: Path,
    doc: Path,
) -> str:
    by = {name: r for name, _, r in cases}
    quiet = by["quiet standing"].metrics
    front, back = by["front impulse"].metrics, by["back impulse"].metrics
    fball, bball = by["front ball"].metrics, by["back ball"].metrics
    bare = by["front impulse, no foot force control"].metrics
    rel = Path("figures") / fig_dir.name
    survived = [v[0] for k, v in limits.items() if k[0] == "survived" and k[2] == "impulse"]
    within = [v[0] for k, v in limits.items() if k[0] != "survived" and k[2] == "impulse"]
    imp_lim = max(min(survived, default=math.nan), 1e-9)
    bounds_lim = max(min(within, default=math.nan), 1e-9)
    outside = [name for name, _, r in cases if r.metrics["zmp_inside_fraction"] < 1.0]
    max_sat = max(r.metrics["zmp_command_saturated_fraction"] for _, _, r in cases)
    duration = by["quiet standing"].config.duration_s
    ball_v = by["front ball"].config.impact_speed_m_s
    lines = [
        "# Paper 004 reproduced: biped posture control with optimal force distribution",
        "",
        "Fujimoto and Kawamura, AMC 1998 (`shared/seeds/004_*.txt`). Robot "
        "`scenes/biped_force_distribution/`, controller "
        "`optobal/controllers/biped_force_distribution/controller.py` (notes: "
        "`docs/controllers/biped_force_distribution.md`), scenario "
        "`optobal/controllers/biped_force_distribution/scenario.py`. Written by "
        "`python scripts/reproduce_paper004.py` (MuJoCo "
        f"{mujoco.__version__}, Python {platform.python_version()}); each run also "
        "`run_experiment.py stand --disturbance push|ball --azimuth DEG ...`.",
        "",
        f"All runs: {duration:g} s from the `home` keyframe with seeded joint noise "
        "(seed 0, 2 mrad std on the leg joints), 1 kHz control. Impulses: "
        "2.5 N s (25 N for 0.1 s); the ball: the humanoid's 6 kg for 31.2 kg scaled to "
        f"body mass ({BALL_MASS_KG:.3f} kg), 0.1 m radius, 1.0 m rod, the humanoid's "
        f'"low" level (dh = 0.05 m, {ball_v:.2f} m/s). Both strike the trunk at the CoM '
        "height. Front and back onsets as in the paper's Fig. 7 (5.0 s and 4.0 s).",
        "",
        "## Ours against the paper",
        "",
        "The paper states one result for its experiments (sec. 4): the CoM stays within "
        f"+-{PAPER_COM_BOUND_M} m and the body angles within +-{PAPER_ANGLE_BOUND_RAD} rad "
        "of their references, and the measured ZMP stays inside the support domain "
        "(x +-0.09 m, y +-0.155 m in double support). Peak |error| over the whole run:",
        "",
        "| run | outcome | CoM x [m] | CoM y [m] | CoM z [m] | roll [rad] | pitch [rad] | "
        "yaw [rad] | ZMP inside | ZMP peak x [m] | ZMP peak y [m] | ZMP cmd at limit | "
        "impulse [N s] | settling [s] |",
        "|---|---|" + "---|" * len(ROW_METRICS),
        f"| paper (all runs) | stands | <= {PAPER_COM_BOUND_M} | <= {PAPER_COM_BOUND_M} | "
        f"<= {PAPER_COM_BOUND_M} | <= {PAPER_ANGLE_BOUND_RAD} | <= {PAPER_ANGLE_BOUND_RAD} | "
        f"<= {PAPER_ANGLE_BOUND_RAD} | always | < 0.09 | < 0.155 | n/a | not given | "
        "not given |",
    ]
    for name, _, r in cases:
        cells = [_fmt(r.metrics.get(k, math.nan), d) for k, d in ROW_METRICS]
        lines.append(f"| {name} | {r.outcome} | " + " | ".join(cells) + " |")
    lines += [
        "",
        f"Settling: the horizontal CoM error back within {SETTLE_BAND_M * 1000:g} mm (a tenth "
        "of the paper's bound) for good; n/a: not within the run. ZMP cmd at limit: the "
        "fraction of time eq. 44-45 clipped the commanded ZMP.",
        "",
        "## Figures (like the paper's Fig. 5-7)",
        "",
        "Top: CoM error (Fig. 5a) and body-angle error (Fig. 5b), the paper's bounds dashed. "
        "Bottom: measured ZMP (from the ankle F/T sensors), commanded ZMP and CoM in the "
        "sagittal (Fig. 6a, 7) and lateral plane (Fig. 6b), support domain in black; red: "
        "the disturbance's onset.",
        "",
    ]
    for name, fig, _ in cases:
        if fig:
            lines += [f"**{name}**", "", f"![{name}]({rel / fig})", ""]
    lines += [
        "## Largest survivable disturbance (cross-robot comparison)",
        "",
        f"Bisection on the magnitude, each step decided by the majority of {seeds} seeds "
        f"(joint noise), onset {TRIAL_ONSET_S:g} s, watched {TRIAL_S - TRIAL_ONSET_S:g} s "
        "after it; fall thresholds of `optobal.runs.outcome` (trunk drop 0.15 m, "
        "trunk tilt 0.5 rad, sole tilt 0.25 rad).",
        "",
        "| criterion | from | kind | passed | failed | bisection steps | as speed / impulse |",
        "|---|---|---|---|---|---|---|",
    ]
    for (criterion, direction, kind), (lo, hi, steps) in limits.items():
        if kind == "ball":
            speed = math.sqrt(2 * GRAVITY_M_S2 * lo)
            extra = f"{speed:.2f} m/s, ball momentum {BALL_MASS_KG * speed:.2f} N s"
            unit = "m drop"
        else:
            extra = f"{lo / facts.TOTAL_MASS_KG:.3f} m/s CoM speed change"
            unit = "N s"
        hi_txt = "none up to the bracket" if math.isinf(hi) else f"{hi:.3f} {unit}"
        lines.append(
            f"| {criterion} | {direction} | {kind} | {lo:.3f} {unit} | {hi_txt} | {steps} "
            f"| {extra} |"
        )
    lines += [
        "",
        "## Differences from the paper, explained",
        "",
        f"- **Quiet standing is far quieter than the paper's** (CoM "
        f"{_fmt(quiet['com_error_max_m'])} m, angles {_fmt(quiet['angle_error_max_rad'])} rad "
        "peak, from the seeded start error alone; the paper states only the +-0.03 m / "
        "+-0.04 rad bound for its Fig. 5, whose axes span +-0.05 m and +-0.1 rad). Simulation "
        "has no sensor noise, gyro drift, gear backlash or floor unevenness, and the F/T "
        "sensors read the exact contact wrench: nothing excites the loops.",
        f"- **The front and back impulses stay within the paper's bounds** (CoM "
        f"{_fmt(front['com_error_max_x_m'])} / {_fmt(back['com_error_max_x_m'])} m, pitch "
        f"{_fmt(front['pitch_error_max_rad'])} / {_fmt(back['pitch_error_max_rad'])} rad). "
        "The paper does not say how large its disturbances were (Fig. 8 suggests a hand "
        f"push), so the magnitude is ours: 2.5 N s, {100 * 2.5 / imp_lim:.0f} % of the "
        f"largest survivable impulse found below ({imp_lim:.2f} N s) and "
        f"{100 * 2.5 / bounds_lim:.0f} % of the largest one that stays within the paper's "
        f"bounds ({bounds_lim:.2f} N s). The CoM comes back slowly (Table 1's K11 = 1 1/s^2, "
        "K12 = 2 1/s make a critically damped 1 rad/s loop), as in the paper's Fig. 7 where "
        "the CoM returns over seconds.",
        f"- **The body angles move more than the CoM** (pitch / CoM x = "
        f"{_fmt(front['pitch_error_max_rad'] / max(front['com_error_max_x_m'], 1e-9), 1)} "
        "rad/m for the front impulse; the paper's bounds have 0.04 / 0.03 = 1.3): the push "
        "lands at the CoM height, low on the trunk, and the trunk turns about the hips "
        "against the joint servo before the attitude terms (eq. 41-42) act through the small "
        "df forces. Our trunk inertia and servo are reconstructions, so this ratio is ours.",
        f"- **The scaled ball is harder than the impulse**: at the humanoid's lowest level it "
        f"hands over {_fmt(fball['delivered_impulse_n_s'], 2)} N s (front) / "
        f"{_fmt(bball['delivered_impulse_n_s'], 2)} N s (back) within milliseconds, nearly "
        f"all of its momentum ({BALL_MASS_KG * ball_v:.2f} N s: the stiff contact is almost "
        f"inelastic); the CoM error reaches {_fmt(fball['com_error_max_x_m'])} / "
        f"{_fmt(bball['com_error_max_x_m'])} m and the measured ZMP "
        f"{_fmt(fball['zmp_peak_x_m'], 3)} / {_fmt(bball['zmp_peak_x_m'], 3)} m of the 0.09 m "
        "half-length. The paper has no pendulum; these rows are for the cross-robot "
        "comparison.",
        "- **The measured ZMP leaves the support domain for a moment** in "
        + (", ".join(outside) if outside else "none of the runs")
        + ": the ankle F/T reading is turned into the sole wrench quasi-statically (the "
        "foot's own acceleration is neglected), so in the first milliseconds of a hit the "
        "estimate overshoots the sole edge, which the true centre of pressure cannot. The "
        "paper's Fig. 6-7 (filtered real sensors, gentler pushes) stay inside.",
        f"- **The foot force layer trades CoM excursion for ZMP margin**: without it the "
        f"front impulse gives CoM {_fmt(bare['com_error_max_x_m'])} m and ZMP peak "
        f"{_fmt(bare['zmp_peak_x_m'], 3)} m, with it {_fmt(front['com_error_max_x_m'])} m "
        f"and {_fmt(front['zmp_peak_x_m'], 3)} m: the admittance lets the feet follow the "
        "distributed wrench, which keeps the measured ZMP near the commanded one (the "
        "paper's point) while the stiff bare servo resists the push harder. The paper's "
        "case for robust force control is unknown terrain, which these runs do not include.",
        f"- **The commanded ZMP {'reaches' if max_sat > 0 else 'never reaches'} the eq. 44-45 "
        f"limits** ({max_sat * 100:.1f} % of the time at most in these runs; limits 0.071 m "
        "and 0.148 m): Table 1's soft CoM gains ask "
        "for small ZMP shifts; the measured ZMP goes further than the command because in the "
        "first instants of a hit the joint servo, not the force distribution, decides the "
        "foot wrench.",
        "- **The robot is a reconstruction** (README of the scene): only the total mass "
        "(Table 1), the height, the foot length and the support bounds are from the paper; "
        "segment masses, inertias, torque limits and the servo stand in for the paper's "
        "H-infinity joint servo and Newton-method workspace controller.",
        "",
    ]
    text = "\n".join(lines)
    doc.write_text(text)
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3, help="seeds per bisection step (3-5)")
    parser.add_argument("--quick", action="store_true", help="2 s runs, coarse bisection")
    parser.add_argument("--out", type=Path, default=None, help="markdown file to write")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        parser.error(f"--seeds must be >= 1, got {args.seeds}")
    if args.out is None:
        doc = Path(tempfile.mkdtemp()) / "results_paper004.md" if args.quick else DOC
    else:
        doc = args.out
    fig_dir = doc.parent / "figures" / "paper004"
    fig_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    cases = run_cases(2.0 if args.quick else RUN_S)
    for _, fig, result in cases:
        if fig:
            plot_stand(result, fig_dir / fig)
    limits = run_limits(1 if args.quick else args.seeds, args.quick)
    write_doc(cases, limits, args.seeds, fig_dir, doc)
    _progress(f"wrote {doc} and {fig_dir} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
