"""The paper-004 document's "Differences from the paper, explained": the comparative
sentences, each decided by the runs' numbers (and `fmt`, the number format of the
document's cells)."""

from __future__ import annotations

import math

from optobal.controllers.biped_force_distribution.metrics import (
    PAPER_ANGLE_BOUND_RAD,
    PAPER_COM_BOUND_M,
    SETTLE_BAND_M,
)
from optobal.controllers.biped_force_distribution.params import ForceDistributionParams
from optobal.controllers.biped_force_distribution.stand import StandResult
from optobal.experiments.paper004.summary import Limits, limit_of
from optobal.robots import biped_force_distribution as facts


def fmt(value: float | None, digits: int = 4) -> str:
    """A number with ``digits`` decimals; n/a for none (not measured) or NaN."""
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def _than(a: float, b: float, more: str, less: str) -> str:
    return more if a > b else less


def difference_lines(by: dict[str, StandResult], limits: Limits) -> list[str]:
    """The section: the bound at the stated push, then how the robot responds."""
    return ["## Differences from the paper, explained", "",
            *_bound_bullets(by, limits), *_response_bullets(by), ""]  # fmt: skip


def _bound_bullets(by: dict[str, StandResult], limits: Limits) -> list[str]:
    """Quiet standing, what ends the bound at the stated push, and the side push."""
    quiet = by["quiet standing"].metrics
    front, back, side = (by[f"{d} push"].metrics for d in ("front", "back", "side"))
    bound_lo, _ = limit_of(limits, "within the bound", "push")
    zmp_lo, _ = limit_of(limits, "within the bound, ZMP inside", "push")
    side_lo, _ = limit_of(limits, "within the bound", "push", ("side",))
    half_length = 0.5 * facts.SOLE_LENGTH_M
    worst = max((front, back), key=lambda m: m["angle_error_max_rad"] / PAPER_ANGLE_BOUND_RAD)
    angle_binds = (worst["angle_error_max_rad"] / PAPER_ANGLE_BOUND_RAD
                   > worst["com_error_max_m"] / PAPER_COM_BOUND_M)  # fmt: skip
    return [
        f"- **Quiet standing is far quieter than the paper's bound** (CoM "
        f"{fmt(quiet['com_error_max_m'])} m, angles {fmt(quiet['angle_error_max_rad'])} rad "
        f"peak, {100 * quiet['com_error_max_m'] / PAPER_COM_BOUND_M:.0f} % and "
        f"{100 * quiet['angle_error_max_rad'] / PAPER_ANGLE_BOUND_RAD:.0f} % of it, from the "
        "seeded start error alone). Simulation has no sensor noise, gyro drift, gear backlash "
        "or floor unevenness, and the F/T sensors read the exact contact wrench.",
        f"- **What ends the bound is the "
        f"{'body angle' if angle_binds else 'CoM'}**: at the stated push the pitch error is "
        f"{100 * worst['angle_error_max_rad'] / PAPER_ANGLE_BOUND_RAD:.0f} % of its bound, "
        f"the CoM error {100 * worst['com_error_max_m'] / PAPER_COM_BOUND_M:.0f} % of its "
        f"(pitch / CoM x = {fmt(front['pitch_error_max_rad'] / front['com_error_max_x_m'], 2)}"
        f" rad/m from the front; the bounds' ratio is "
        f"{PAPER_ANGLE_BOUND_RAD / PAPER_COM_BOUND_M:.2f}). The measured ZMP then reaches "
        f"{fmt(front['zmp_peak_x_m'], 3)} / {fmt(back['zmp_peak_x_m'], 3)} m (front / "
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
        f"at the stated push** (CoM {fmt(side['com_error_max_m'])} m, angles "
        f"{fmt(side['angle_error_max_rad'])} rad; the side's own limit is {side_lo:.3f} N s). "
        f"The soles tilt up to {fmt(side['peak_foot_tilt_rad'])} rad (front push "
        f"{fmt(front['peak_foot_tilt_rad'])} rad) although the lateral ZMP peaks at "
        f"{fmt(side['zmp_peak_y_m'], 3)} m of the domain's "
        f"{by['side push'].support_domain_m[1, 1]:.3f} m half-width: the soles roll long before "
        "the two feet's ZMP nears the domain's edge. Each sole is "
        f"{facts.SOLE_WIDTH_M:g} m wide; we have not measured each foot's own CoP, which the "
        "closed-form eq. 51 does not bound (the QP of the paper's ref. [1] does). The paper "
        "shows the side push in a snapshot only (Fig. 8b).",
    ]


def _settle(by: dict[str, StandResult]) -> str:
    """How far the CoM is back after the front and the back push."""
    recoveries = [(d, by[f"{d} push"]) for d in ("front", "back")]
    return "; ".join(
        f"{d}: {1000 * r.metrics['final_com_error_m']:.1f} mm "
        f"{r.config.duration_s - r.config.onset_s:g} s after the push, "
        + (f"back within {SETTLE_BAND_M * 1000:g} mm after "
           f"{r.metrics['settling_time_s']:.2f} s" if math.isfinite(r.metrics["settling_time_s"])
           else f"not yet back within {SETTLE_BAND_M * 1000:g} mm")
        for d, r in recoveries
    )  # fmt: skip


def _response_bullets(by: dict[str, StandResult]) -> list[str]:
    """Recovery, the ball, the ZMP outside, the foot force layer, the ZMP limits, the robot."""
    front, back = (by[f"{d} push"].metrics for d in ("front", "back"))
    fball, bball, bare = (by[n].metrics for n in ("front ball", "back ball",
                                                  "front push, no foot force control"))  # fmt: skip
    outside = [name for name, r in by.items() if r.metrics["zmp_inside_fraction"] < 1.0]
    sat = max(r.metrics["zmp_command_saturated_fraction"] for r in by.values())
    p = ForceDistributionParams()
    settle = _settle(by)
    return [
        f"- **The CoM recovers slowly** ({settle}): Table 1's K11 = {p.k11:g} 1/s^2, "
        f"K12 = {p.k12:g} 1/s "
        "make a critically damped loop of its square root; the table above judges the "
        "recovery against that designed loop over the time the paper's window leaves.",
        "- **The scaled ball is "
        f"{_than(fball['com_error_max_m'], front['com_error_max_m'], 'harder', 'gentler')} "
        "than the stated push**: at the humanoid's lowest level it hands over "
        f"{fmt(fball['delivered_impulse_n_s'], 2)} N s (front) / "
        f"{fmt(bball['delivered_impulse_n_s'], 2)} N s (back) within milliseconds; the CoM "
        f"error reaches {fmt(fball['com_error_max_m'])} / {fmt(bball['com_error_max_m'])} "
        f"m against {fmt(front['com_error_max_m'])} / {fmt(back['com_error_max_m'])} m. "
        "The paper has no pendulum; these rows are for the cross-robot comparison.",
        "- **Runs with the measured ZMP outside the support domain at some sample**: "
        + ("; ".join(outside) if outside else "none")
        + ". The ankle F/T reading is turned into the sole wrench quasi-statically (the "
        "foot's own acceleration is neglected), so while a sole starts to roll about its edge "
        "the estimate passes that edge, which the true centre of pressure cannot.",
        f"- **The foot force layer**: without it the front push gives CoM "
        f"{fmt(bare['com_error_max_m'])} m, angles {fmt(bare['angle_error_max_rad'])} rad, "
        f"the ZMP inside {fmt(bare['zmp_inside_fraction'], 3)} of the time and the soles "
        f"tilted up to {fmt(bare['peak_foot_tilt_rad'])} rad; with it "
        f"{fmt(front['com_error_max_m'])} m, {fmt(front['angle_error_max_rad'])} rad, "
        f"{fmt(front['zmp_inside_fraction'], 3)} and {fmt(front['peak_foot_tilt_rad'])} rad: "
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
    ]
