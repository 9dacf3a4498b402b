#!/usr/bin/env python
"""Reproduce paper 004 (biped posture control with optimal force distribution).

Runs quiet standing, the front and back pushes of the paper's Fig. 7 and the side push of
Fig. 8b at the paper's push as we read it (`scenario.PAPER_PUSH_IMPULSE_N_S`: the largest
push within the paper's +-0.03 m / +-0.04 rad bound), the same pushes 10 % harder, the
pendulum ball scaled to body mass, and the controller without its foot force layer; then
bisects the largest push within the bound (and within the bound with the ZMP inside the
support domain) and the largest survivable ball and push (majority of seeds per step),
and writes docs/results_paper004.md, with its side-by-side table against the paper
(`optobal.controllers.biped_force_distribution.paper`) and small figures like Fig. 5-7 in
docs/figures/paper004/.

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

from optobal.controllers.biped_force_distribution import paper
from optobal.controllers.biped_force_distribution.figures import plot_stand
from optobal.controllers.biped_force_distribution.metrics import (
    PAPER_ANGLE_BOUND_RAD,
    PAPER_COM_BOUND_M,
    SETTLE_BAND_M,
)
from optobal.controllers.biped_force_distribution.params import ForceDistributionParams
from optobal.controllers.biped_force_distribution.scenario import (
    PAPER_PUSH_IMPULSE_N_S,
    PAPER_PUSH_RESOLUTION_N_S,
    StandConfig,
)
from optobal.controllers.biped_force_distribution.stand import StandResult, run_stand
from optobal.robots import biped_force_distribution as facts
from optobal.runs import outcome
from optobal.runs.units import GRAVITY_M_S2

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "results_paper004.md"
FIG_DIR = REPO / "docs" / "figures" / "paper004"

#: Paper sec. 4, Fig. 7: the front disturbance came at 5.0 s, the back one at 4.0 s, 8 s shown.
PAPER_TIMES_S = {"front": 5.0, "back": 4.0, "side": 4.0}
#: Where the paper's disturbances came from, as azimuths [deg]: front +x, back -x, side +y.
AZIMUTH_DEG = {"front": 0.0, "back": 180.0, "side": 90.0}
#: Which figure of the paper shows each direction.
PAPER_FIGURE = {"front": "Fig. 7a", "back": "Fig. 7b", "side": "Fig. 8b"}
#: The bisection's two kinds: the scenario's disturbance and the field it varies.
KIND_FIELDS = {"ball": ("ball", "drop_height_m"), "push": ("push", "push_impulse_n_s")}
#: "Above the limit": the stated push this much harder must break the bound (the peak
#: errors grow at least in proportion to the push; faster once the soles start to roll).
ABOVE_FACTOR = 1.1
#: Bisection: onset and watch time of each trial [s]; the peak errors come ~0.3 s after a
#: push, and a fall shows within ~1 s of the hit.
TRIAL_ONSET_S = 0.5
TRIAL_S = 3.0
BALL_BRACKET_M = (0.0, 1.0)  # drop height: 0 to the rod length
BALL_TOL_M = 0.005
IMPULSE_BRACKET_N_S = (0.0, 20.0)
IMPULSE_TOL_N_S = 0.05
Limits = dict[tuple[str, str, str], tuple[float, float, int]]


def _progress(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def _fmt(value: float | None, digits: int = 4) -> str:
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def _onset(direction: str, duration_s: float) -> float:
    """The paper's onset of ``direction``; half the run when the run is shorter (--quick)."""
    return PAPER_TIMES_S[direction] if PAPER_TIMES_S[direction] < duration_s else duration_s / 2


def _push(direction: str, duration_s: float, impulse_n_s: float, **more) -> StandConfig:
    onset = _onset(direction, duration_s)
    return StandConfig(disturbance="push", azimuth_deg=AZIMUTH_DEG[direction], onset_s=onset,
                       duration_s=duration_s, push_impulse_n_s=impulse_n_s, **more)  # fmt: skip


def run_cases(duration_s: float) -> list[tuple[str, str, StandResult]]:
    """(name, figure file, result) of each headline run, on the paper's timing."""
    p, harder = PAPER_PUSH_IMPULSE_N_S, ABOVE_FACTOR * PAPER_PUSH_IMPULSE_N_S
    front, back = _onset("front", duration_s), _onset("back", duration_s)
    ball = {"disturbance": "ball", "duration_s": duration_s}
    cases = [
        ("quiet standing", "quiet.png", StandConfig(duration_s=duration_s)),
        ("front push", "front_push.png", _push("front", duration_s, p)),
        ("back push", "back_push.png", _push("back", duration_s, p)),
        ("side push", "side_push.png", _push("side", duration_s, p)),
        ("front push, 10 % harder", "", _push("front", duration_s, harder)),
        ("back push, 10 % harder", "", _push("back", duration_s, harder)),
        ("front ball", "front_ball.png", StandConfig(**ball, azimuth_deg=0.0, onset_s=front)),
        ("back ball", "back_ball.png",
         StandConfig(**ball, azimuth_deg=180.0, onset_s=back)),
        ("front push, no foot force control", "",
         _push("front", duration_s, p, controller="force-distribution-no-admittance")),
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


def _within_bounds_zmp_inside(result: StandResult) -> bool:
    return _within_bounds(result) and result.metrics["zmp_inside_fraction"] == 1.0


#: Criteria of the bisection, and the (kind, direction) pairs each is bisected for.
CRITERIA: dict[str, tuple[Callable[[StandResult], bool], tuple[tuple[str, str], ...]]] = {
    "within the bound": (_within_bounds, (("push", "front"), ("push", "back"),
                                          ("push", "side"), ("ball", "front"), ("ball", "back"))),
    "within the bound, ZMP inside": (_within_bounds_zmp_inside,
                                     (("push", "front"), ("push", "back"))),
    "survived": (_survived, (("push", "front"), ("push", "back"), ("ball", "front"),
                             ("ball", "back"))),
}  # fmt: skip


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


def run_limits(seeds: int, quick: bool) -> Limits:
    """(criterion, direction, kind) -> (passed, failed, steps) of every bisection."""
    coarse = 8 if quick else 1
    brackets = {"ball": (BALL_BRACKET_M, BALL_TOL_M * coarse),
                "push": (IMPULSE_BRACKET_N_S, IMPULSE_TOL_N_S * coarse)}  # fmt: skip
    limits = {}
    for criterion, (passes, pairs) in CRITERIA.items():
        for kind, direction in pairs:
            bracket, tol = brackets[kind]
            limits[criterion, direction, kind] = _limit(direction, kind, bracket, tol, seeds,
                                                        passes)  # fmt: skip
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


def paper_rows(by: dict[str, StandResult]) -> list[paper.PaperRow]:
    """The side-by-side rows: quiet standing, then each direction at the stated push."""
    quiet = by["quiet standing"].metrics
    rows = [*paper.bound_rows("quiet standing (Fig. 5)", quiet),
            paper.zmp_row("quiet standing (Fig. 5)", quiet)]  # fmt: skip
    for direction in ("front", "back", "side"):
        r = by[f"{direction} push"]
        run = f"{direction} push ({PAPER_FIGURE[direction]})"
        rows += [*paper.bound_rows(run, r.metrics), paper.zmp_row(run, r.metrics)]
        if direction != "side":  # Fig. 8b is a snapshot: no trace to recover in
            rows.append(paper.recovery_row(run, r.metrics, r.config.duration_s - r.config.onset_s))
    return rows


def _limit_of(limits: Limits, criterion: str, kind: str, directions=("front", "back")):
    """(passed, failed) of the weakest of ``directions`` for one criterion and kind."""
    found = [limits[criterion, d, kind] for d in directions if (criterion, d, kind) in limits]
    if not found:
        return math.nan, math.nan
    return min(v[0] for v in found), min(v[1] for v in found)


def header_lines(by: dict[str, StandResult]) -> list[str]:
    ball = by["front ball"].config
    push = by["front push"].config
    onsets = ", ".join(f"{d} {by[f'{d} push'].config.onset_s:g} s" for d in PAPER_TIMES_S)
    return [
        "# Paper 004 reproduced: biped posture control with optimal force distribution",
        "",
        "Fujimoto and Kawamura, AMC 1998 (`shared/seeds/004_*.txt`). Robot "
        "`scenes/biped_force_distribution/`, controller "
        "`optobal/controllers/biped_force_distribution/controller.py` (notes: "
        "`docs/controllers/biped_force_distribution.md`), scenario "
        "`optobal/controllers/biped_force_distribution/scenario.py`, the paper's statements "
        "and their tolerances `optobal/controllers/biped_force_distribution/paper.py`. "
        "Written by `python scripts/reproduce_paper004.py` (MuJoCo "
        f"{mujoco.__version__}, Python {platform.python_version()}); each run also "
        "`run_experiment stand --disturbance push|ball --azimuth DEG ...`.",
        "",
        f"All runs: {push.duration_s:g} s from the `home` keyframe with seeded joint noise "
        f"(seed {push.seed}, {push.joint_noise_rad * 1000:g} mrad std on the leg joints), "
        f"1 kHz control. Pushes: {push.push_impulse_n_s:g} N s "
        f"({push.push_force_profile_n:g} N for {push.push_duration_s:g} s) at the onsets of "
        f"the paper's Fig. 7 ({onsets}); the ball: the humanoid's 6 kg for 31.2 kg scaled "
        f"to body mass ({ball.ball_mass_kg:.3f} kg), {ball.ball_radius_m:g} m radius, "
        f'{ball.rod_length_m:g} m rod, the humanoid\'s "low" level (dh = '
        f"{ball.drop_height_m:g} m, {ball.impact_speed_m_s:.2f} m/s). Both strike the "
        "trunk at the CoM height.",
        "",
    ]


def push_lines(by: dict[str, StandResult], limits: Limits) -> list[str]:
    """The disturbance, sized from the paper, and whether the stated push is the limit."""
    p = PAPER_PUSH_IMPULSE_N_S
    lo, hi = _limit_of(limits, "within the bound", "push")
    ok = paper.at_limit(p, lo, hi, PAPER_PUSH_RESOLUTION_N_S)
    harder = [by[f"{d} push, 10 % harder"] for d in ("front", "back")]
    broken = [not paper.bound_rows("", r.metrics)[0].reproduced
              or not paper.bound_rows("", r.metrics)[1].reproduced for r in harder]  # fmt: skip
    cells = "; ".join(
        f"{d}: CoM {_fmt(r.metrics['com_error_max_m'])} m, angles "
        f"{_fmt(r.metrics['angle_error_max_rad'])} rad, {r.outcome}"
        for d, r in zip(("front", "back"), harder, strict=True)
    )
    return [
        "## The disturbance, sized from the paper",
        "",
        'The paper gives no size for its disturbances (sec. 4: "imposed on the front of the '
        'robot at t = 5.0 [sec] in Fig. 7 (a) and on the back at t = 4.0 [sec]"; Fig. 8 '
        "snapshots, also from the side); it states what they did: the CoM stayed within "
        f"+-{PAPER_COM_BOUND_M:g} m and the body angles within +-{PAPER_ANGLE_BOUND_RAD:g} "
        "rad. We read the disturbance as the largest push those bounds allow, a "
        f"{by['front push'].config.push_duration_s:g} s shove at the CoM height from the "
        "front and from the back, so that the bound is tested at its limit "
        f"(`PAPER_PUSH_IMPULSE_N_S`, rounded down to {PAPER_PUSH_RESOLUTION_N_S:g} N s).",
        "",
        f"- Stated push: **{p:g} N s** ({p / facts.TOTAL_MASS_KG:.3f} m/s of CoM speed). "
        f"Bisected here, the largest push within the bound from the front and the back is "
        f"{lo:.3f} N s (the first one beyond it {hi:.3f} N s): the stated push "
        + (
            "**is that limit**."
            if ok
            else "**is no longer that limit**: update `PAPER_PUSH_IMPULSE_N_S`."
        ),
        f"- {ABOVE_FACTOR:g} x the stated push ({ABOVE_FACTOR * p:.2f} N s) "
        + (
            "breaks the bound from both directions"
            if all(broken)
            else "does not break the bound from every direction"
        )
        + f" ({cells}).",
        "",
    ]


def table_lines(rows: list[paper.PaperRow]) -> list[str]:
    lines = [
        "## Ours against the paper",
        "",
        "Each of the paper's statements (sec. 4) on each run; the verdict is computed "
        "against the stated tolerance. Peak |error| over the whole run.",
        "",
        "| run | quantity | paper | ours | tolerance | reproduced |",
        "|---|---|---|---|---|---|",
    ]
    for row in rows:
        verdict = "yes" if row.reproduced else "**no**"
        lines.append(f"| {row.run} | {row.quantity} | {row.paper} | {_fmt(row.ours)} {row.unit} "
                     f"| {row.tolerance} | {verdict} |")  # fmt: skip
    done = sum(r.reproduced for r in rows)
    lines += ["", f"{done} of {len(rows)} statements reproduced.", ""]
    return lines


ROW_METRICS = (
    ("com_error_max_x_m", 4), ("com_error_max_y_m", 4), ("com_error_max_z_m", 4),
    ("roll_error_max_rad", 4), ("pitch_error_max_rad", 4), ("yaw_error_max_rad", 4),
    ("zmp_inside_fraction", 3), ("zmp_peak_x_m", 3), ("zmp_peak_y_m", 3),
    ("zmp_command_saturated_fraction", 3), ("peak_foot_tilt_rad", 4),
    ("delivered_impulse_n_s", 2), ("settling_time_s", 2),
)  # fmt: skip


def runs_lines(cases: list[tuple[str, str, StandResult]], fig_dir: Path) -> list[str]:
    lines = [
        "## Every run",
        "",
        "| run | outcome | CoM x [m] | CoM y [m] | CoM z [m] | roll [rad] | pitch [rad] | "
        "yaw [rad] | ZMP inside | ZMP peak x [m] | ZMP peak y [m] | ZMP cmd at limit | "
        "sole tilt [rad] | impulse [N s] | settling [s] |",
        "|---|---|" + "---|" * len(ROW_METRICS),
    ]
    for name, _, r in cases:
        cells = [_fmt(r.metrics.get(k, math.nan), d) for k, d in ROW_METRICS]
        lines.append(f"| {name} | {r.outcome} | " + " | ".join(cells) + " |")
    lines += [
        "",
        f"Settling: the horizontal CoM error back within {SETTLE_BAND_M * 1000:g} mm (a tenth "
        "of the paper's bound) for good; n/a: not within the run. ZMP cmd at limit: the "
        "fraction of time eq. 44-45 clipped the commanded ZMP. Sole tilt: the larger sole's "
        "peak tilt from horizontal.",
        "",
        "## Figures (like the paper's Fig. 5-7)",
        "",
        "Top: CoM error (Fig. 5a) and body-angle error (Fig. 5b), the paper's bounds dashed. "
        "Bottom: measured ZMP (from the ankle F/T sensors), commanded ZMP and CoM in the "
        "sagittal (Fig. 6a, 7) and lateral plane (Fig. 6b), support domain in black; red: "
        "the disturbance's onset.",
        "",
    ]
    rel = Path("figures") / fig_dir.name
    for name, fig, _ in cases:
        if fig:
            lines += [f"**{name}**", "", f"![{name}]({rel / fig})", ""]
    return lines


def limit_lines(limits: Limits, seeds: int) -> list[str]:
    lines = [
        "## Largest disturbances (bisected)",
        "",
        f"Bisection on the magnitude, each step decided by the majority of {seeds} seeds "
        f"(joint noise), onset {TRIAL_ONSET_S:g} s, watched {TRIAL_S - TRIAL_ONSET_S:g} s "
        "after it; fall thresholds of `optobal.runs.outcome` (trunk drop "
        f"{outcome.FALL_PELVIS_DROP_M:g} m, trunk tilt {outcome.FALL_TORSO_TILT_RAD:g} rad, "
        f'sole tilt {outcome.FALL_FOOT_TILT_RAD:g} rad). "ZMP inside": also the measured '
        "ZMP inside the support domain at every sample (the paper's Fig. 6-7).",
        "",
        "| criterion | from | kind | passed | failed | bisection steps | as speed / impulse |",
        "|---|---|---|---|---|---|---|",
    ]
    ball_kg = StandConfig().ball_mass_kg
    for (criterion, direction, kind), (lo, hi, steps) in limits.items():
        if kind == "ball":
            speed = math.sqrt(2 * GRAVITY_M_S2 * lo)
            extra = f"{speed:.2f} m/s, ball momentum {ball_kg * speed:.2f} N s"
            unit = "m drop"
        else:
            extra = f"{lo / facts.TOTAL_MASS_KG:.3f} m/s CoM speed change"
            unit = "N s"
        hi_txt = "none up to the bracket" if math.isinf(hi) else f"{hi:.3f} {unit}"
        lines.append(f"| {criterion} | {direction} | {kind} | {lo:.3f} {unit} | {hi_txt} "
                     f"| {steps} | {extra} |")  # fmt: skip
    return [*lines, ""]


def _than(a: float, b: float, more: str, less: str) -> str:
    return more if a > b else less


def difference_lines(by: dict[str, StandResult], limits: Limits) -> list[str]:
    quiet = by["quiet standing"].metrics
    front, back, side = (by[f"{d} push"].metrics for d in ("front", "back", "side"))
    fball, bball, bare = (by[n].metrics for n in ("front ball", "back ball",
                                                  "front push, no foot force control"))  # fmt: skip
    bound_lo, _ = _limit_of(limits, "within the bound", "push")
    zmp_lo, _ = _limit_of(limits, "within the bound, ZMP inside", "push")
    side_lo, _ = _limit_of(limits, "within the bound", "push", ("side",))
    half_length = 0.5 * facts.SOLE_LENGTH_M
    worst = max((front, back), key=lambda m: m["angle_error_max_rad"] / PAPER_ANGLE_BOUND_RAD)
    angle_binds = (worst["angle_error_max_rad"] / PAPER_ANGLE_BOUND_RAD
                   > worst["com_error_max_m"] / PAPER_COM_BOUND_M)  # fmt: skip
    outside = [name for name, r in by.items() if r.metrics["zmp_inside_fraction"] < 1.0]
    sat = max(r.metrics["zmp_command_saturated_fraction"] for r in by.values())
    p = ForceDistributionParams()
    recoveries = [(d, by[f"{d} push"]) for d in ("front", "back")]
    settle = "; ".join(
        f"{d}: {1000 * r.metrics['final_com_error_m']:.1f} mm "
        f"{r.config.duration_s - r.config.onset_s:g} s after the push, "
        + (f"back within {SETTLE_BAND_M * 1000:g} mm after "
           f"{r.metrics['settling_time_s']:.2f} s" if math.isfinite(r.metrics["settling_time_s"])
           else f"not yet back within {SETTLE_BAND_M * 1000:g} mm")
        for d, r in recoveries
    )  # fmt: skip
    return [
        "## Differences from the paper, explained",
        "",
        f"- **Quiet standing is far quieter than the paper's bound** (CoM "
        f"{_fmt(quiet['com_error_max_m'])} m, angles {_fmt(quiet['angle_error_max_rad'])} rad "
        f"peak, {100 * quiet['com_error_max_m'] / PAPER_COM_BOUND_M:.0f} % and "
        f"{100 * quiet['angle_error_max_rad'] / PAPER_ANGLE_BOUND_RAD:.0f} % of it, from the "
        "seeded start error alone). Simulation has no sensor noise, gyro drift, gear backlash "
        "or floor unevenness, and the F/T sensors read the exact contact wrench.",
        f"- **What ends the bound is the "
        f"{'body angle' if angle_binds else 'CoM'}**: at the stated push the pitch error is "
        f"{100 * worst['angle_error_max_rad'] / PAPER_ANGLE_BOUND_RAD:.0f} % of its bound, "
        f"the CoM error {100 * worst['com_error_max_m'] / PAPER_COM_BOUND_M:.0f} % of its "
        f"(pitch / CoM x = {_fmt(front['pitch_error_max_rad'] / front['com_error_max_x_m'], 2)}"
        f" rad/m from the front; the bounds' ratio is "
        f"{PAPER_ANGLE_BOUND_RAD / PAPER_COM_BOUND_M:.2f}). The measured ZMP then reaches "
        f"{_fmt(front['zmp_peak_x_m'], 3)} / {_fmt(back['zmp_peak_x_m'], 3)} m (front / "
        f"back) of the sole's {half_length:g} m half-length, and the ZMP stays inside the "
        f"support domain only up to {zmp_lo:.3f} N s, "
        f"{100 * zmp_lo / bound_lo:.0f} % of the bound's limit: "
        + (
            "in this model the paper's two statements (bound, ZMP inside) do not both hold at "
            "the largest push within the bound."
            if zmp_lo < bound_lo
            else "both statements hold up to the bound's limit."
        ),
        f"- **From the side the bound {'holds' if side['within_paper_bounds'] else 'breaks'} "
        f"at the stated push** (CoM {_fmt(side['com_error_max_m'])} m, angles "
        f"{_fmt(side['angle_error_max_rad'])} rad; the side's own limit is {side_lo:.3f} N s). "
        f"The soles tilt up to {_fmt(side['peak_foot_tilt_rad'])} rad (front push "
        f"{_fmt(front['peak_foot_tilt_rad'])} rad) although the lateral ZMP peaks at "
        f"{_fmt(side['zmp_peak_y_m'], 3)} m of the domain's "
        f"{by['side push'].support_domain_m[1, 1]:.3f} m half-width: the soles roll long before "
        "the two feet's ZMP nears the domain's edge. Each sole is "
        f"{facts.SOLE_WIDTH_M:g} m wide; we have not measured each foot's own CoP, which the "
        "closed-form eq. 51 does not bound (the QP of the paper's ref. [1] does). The paper "
        "shows the side push in a snapshot only (Fig. 8b).",
        f"- **The CoM recovers slowly** ({settle}): Table 1's K11 = {p.k11:g} 1/s^2, "
        f"K12 = {p.k12:g} 1/s "
        "make a critically damped loop of its square root; the table above judges the "
        "recovery against that designed loop over the time the paper's window leaves.",
        "- **The scaled ball is "
        f"{_than(fball['com_error_max_m'], front['com_error_max_m'], 'harder', 'gentler')} "
        "than the stated push**: at the humanoid's lowest level it hands over "
        f"{_fmt(fball['delivered_impulse_n_s'], 2)} N s (front) / "
        f"{_fmt(bball['delivered_impulse_n_s'], 2)} N s (back) within milliseconds; the CoM "
        f"error reaches {_fmt(fball['com_error_max_m'])} / {_fmt(bball['com_error_max_m'])} "
        f"m against {_fmt(front['com_error_max_m'])} / {_fmt(back['com_error_max_m'])} m. "
        "The paper has no pendulum; these rows are for the cross-robot comparison.",
        "- **Runs with the measured ZMP outside the support domain at some sample**: "
        + ("; ".join(outside) if outside else "none")
        + ". The ankle F/T reading is turned into the sole wrench quasi-statically (the "
        "foot's own acceleration is neglected), so while a sole starts to roll about its edge "
        "the estimate passes that edge, which the true centre of pressure cannot.",
        f"- **The foot force layer**: without it the front push gives CoM "
        f"{_fmt(bare['com_error_max_m'])} m, angles {_fmt(bare['angle_error_max_rad'])} rad, "
        f"the ZMP inside {_fmt(bare['zmp_inside_fraction'], 3)} of the time and the soles "
        f"tilted up to {_fmt(bare['peak_foot_tilt_rad'])} rad; with it "
        f"{_fmt(front['com_error_max_m'])} m, {_fmt(front['angle_error_max_rad'])} rad, "
        f"{_fmt(front['zmp_inside_fraction'], 3)} and {_fmt(front['peak_foot_tilt_rad'])} rad: "
        f"a {_than(front['com_error_max_m'], bare['com_error_max_m'], 'larger', 'smaller')} "
        "CoM excursion, "
        f"{_than(front['angle_error_max_rad'], bare['angle_error_max_rad'], 'larger', 'smaller')}"
        " body angles, and the bound "
        + (
            "kept by both"
            if bare["within_paper_bounds"] and front["within_paper_bounds"]
            else "kept with it only"
            if front["within_paper_bounds"]
            else "kept without it only"
            if bare["within_paper_bounds"]
            else "kept by neither"
        )
        + ". The paper's case for robust force control is unknown terrain, which these runs "
        "do not include.",
        f"- **The commanded ZMP {'reaches' if sat > 0 else 'never reaches'} the eq. 44-45 "
        f"limits** ({sat * 100:.1f} % of the time at most in these runs; limits "
        f"{p.zmp_x_limits_m[1]:g} m and {p.zmp_y_limits_m[1]:g} m).",
        "- **The robot is a reconstruction** (README of the scene): only the total mass "
        "(Table 1), the height, the foot length and the support bounds are from the paper; "
        "segment masses, inertias, torque limits and the servo stand in for the paper's "
        "H-infinity joint servo and Newton-method workspace controller.",
        "",
    ]


def write_doc(
    cases: list[tuple[str, str, StandResult]],
    limits: Limits,
    seeds: int,
    fig_dir: Path,
    doc: Path,
) -> str:
    by = {name: r for name, _, r in cases}
    text = "\n".join([
        *header_lines(by), *push_lines(by, limits), *table_lines(paper_rows(by)),
        *runs_lines(cases, fig_dir), *limit_lines(limits, seeds),
        *difference_lines(by, limits),
    ])  # fmt: skip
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
    cases = run_cases(2.0 if args.quick else paper.PAPER_WINDOW_S)
    for _, fig, result in cases:
        if fig:
            plot_stand(result, fig_dir / fig)
    seeds = 1 if args.quick else args.seeds
    limits = run_limits(seeds, args.quick)
    write_doc(cases, limits, seeds, fig_dir, doc)
    _progress(f"wrote {doc} and {fig_dir} in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
