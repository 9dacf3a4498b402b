"""docs/results_paper004.md from the runs, the bisections and `summary`'s verdicts.

`render` writes the header, the sized disturbance, the side-by-side table against the
paper, every run, the bisected limits and (`differences`) the differences explained.
"""

from __future__ import annotations

import math
import platform
from pathlib import Path

import mujoco

from optobal.controllers.biped_force_distribution import paper
from optobal.controllers.biped_force_distribution.metrics import (
    PAPER_ANGLE_BOUND_RAD,
    PAPER_COM_BOUND_M,
    SETTLE_BAND_M,
)
from optobal.controllers.biped_force_distribution.scenario import (
    PAPER_PUSH_IMPULSE_N_S,
    PAPER_PUSH_RESOLUTION_N_S,
    StandConfig,
)
from optobal.controllers.biped_force_distribution.stand import StandResult
from optobal.experiments.paper004.differences import difference_lines, fmt
from optobal.experiments.paper004.runs import TRIAL_ONSET_S, TRIAL_S
from optobal.experiments.paper004.summary import (
    ABOVE_FACTOR,
    PAPER_TIMES_S,
    Limits,
    paper_rows,
    stated_push,
)
from optobal.robots import biped_force_distribution as facts
from optobal.robots import coman
from optobal.runs import outcome
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.scene import DEFAULT_BALL_MASS_KG


def control_hz() -> float:
    """The control rate [Hz]: one control step per physics step of the robot's scene."""
    return 1.0 / float(mujoco.MjModel.from_xml_path(str(facts.SCENE_XML)).opt.timestep)

def render(
    cases: list[tuple[str, str, StandResult]], limits: Limits, seeds: int, fig_dir: Path
) -> str:
    """The document of the headline runs ``cases`` and the bisections ``limits``."""
    by = {name: r for name, _, r in cases}
    return "\n".join([
        *header_lines(by), *push_lines(by, limits), *table_lines(paper_rows(by)),
        *runs_lines(cases, fig_dir), *limit_lines(limits, seeds),
        *difference_lines(by, limits),
    ])  # fmt: skip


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
        f"{control_hz() / 1000.0:g} kHz control. Pushes: {push.push_impulse_n_s:g} N s "
        f"({push.push_force_profile_n:g} N for {push.push_duration_s:g} s) at the onsets of "
        f"the paper's Fig. 7 ({onsets}); the ball: the humanoid's "
        f"{DEFAULT_BALL_MASS_KG:g} kg for {coman.TOTAL_MASS:g} kg scaled "
        f"to body mass ({ball.ball_mass_kg:.3f} kg), {ball.ball_radius_m:g} m radius, "
        f'{ball.rod_length_m:g} m rod, the humanoid\'s "low" level (dh = '
        f"{ball.drop_height_m:g} m, {ball.impact_speed_m_s:.2f} m/s). Both strike the "
        "trunk at the CoM height.",
        "",
    ]


def push_lines(by: dict[str, StandResult], limits: Limits) -> list[str]:
    """The disturbance, sized from the paper, and whether the stated push is the limit."""
    p = PAPER_PUSH_IMPULSE_N_S
    push = stated_push(by, limits)
    lo, hi, ok, broken = push["passed"], push["failed"], push["is_limit"], push["broken"]
    cells = "; ".join(
        f"{d}: CoM {fmt(r.metrics['com_error_max_m'])} m, angles "
        f"{fmt(r.metrics['angle_error_max_rad'])} rad, {r.outcome}"
        for d, r in zip(("front", "back"), push["harder"], strict=True)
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
        lines.append(f"| {row.run} | {row.quantity} | {row.paper} | {fmt(row.ours)} {row.unit} "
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
        cells = [fmt(r.metrics.get(k, math.nan), d) for k, d in ROW_METRICS]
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
