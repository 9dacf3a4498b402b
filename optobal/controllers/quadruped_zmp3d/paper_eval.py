"""The paper's own evaluation of a plan (paper 002 on eq. 35): Fig. 8a (CoG, reference
and resultant ZMP), Fig. 9 (the feet over the profile), Fig. 12 (eq. 37 on the 18-DoF
model along the plan) and Table 2 (the main method and its three reductions, all on
the main plan's footholds), each beside the paper's numbers."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from optobal.viz.style import multi_panel_size, plt, save

from .moments import DiagonalMoments, leg_gravity_moments, multibody_moments
from .scenario import REDUCTIONS, TrotConfig, make_plan
from .trot import TrotPlan

#: Table 2 of the paper: reduction -> (std M13, std M24, mean M13, mean M24,
#: max|M13|, max|M24|) [N m].
PAPER_TABLE2: dict[str, tuple[float, ...]] = {
    "none": (0.2897, 0.2801, 0.0809, 0.0197, 3.1206, 1.6440),
    "double_step_time": (0.1097, 0.0925, 0.0647, 0.0065, 0.9361, 0.5978),
    "constant_velocity_swing": (0.3461, 0.3500, 0.0693, 0.0094, 3.4657, 2.5948),
    "roll_adjustment": (0.2809, 0.3005, 0.0044, 0.0254, 1.8399, 2.2211),
}
TABLE2_KEYS = ("m13_std_nm", "m24_std_nm", "m13_mean_nm", "m24_mean_nm", "m13_max_abs_nm",
               "m24_max_abs_nm")  # fmt: skip


def _minus(a: DiagonalMoments, b: DiagonalMoments) -> DiagonalMoments:
    return DiagonalMoments(a.t_s, a.m13_nm - b.m13_nm, a.m24_nm - b.m24_nm)


def table2(config: TrotConfig, main: TrotPlan) -> dict[str, dict[str, float]]:
    """Per reduction: Table 2's statistics of eq. 37 (``total``) and of eq. 37 less its
    static leg-gravity part (``no_leg_gravity``), keys ``<part>.<stat>``."""
    out: dict[str, dict[str, float]] = {}
    for reduction in REDUCTIONS:
        variant = dataclasses.replace(config, reduction=reduction)
        plan = main if reduction == config.reduction else make_plan(variant, main.footsteps)
        total, legs = multibody_moments(plan), leg_gravity_moments(plan)
        row = {f"total.{k}": v for k, v in total.stats().items()}
        row.update({f"no_leg_gravity.{k}": v for k, v in _minus(total, legs).stats().items()})
        out[reduction] = row
    return out


def write_figures(plan: TrotPlan, folder: Path) -> dict[str, str]:
    """Fig. 8a, 9 and 12 of ``plan`` into folder; returns {name: file name}."""
    cog = plan.cog
    fig, ax = plt.subplots(1, 3, figsize=multi_panel_size(12.0, 3.5), layout="constrained")
    for i, name in enumerate("XYZ"):
        ax[i].plot(cog.t_s, cog.position_m[:, i], "b-", label="CoG")
        ax[i].plot(cog.t_s, cog.zmp_reference_m[:, i], "r-", label="reference ZMP")
        ax[i].plot(cog.t_s, cog.zmp_m[:, i], "k--", label="resultant ZMP")
        ax[i].set(xlabel="time [s]", ylabel=f"{name} [m]")
    ax[0].legend(fontsize="small")
    save(fig, folder / "fig8a.png")
    fig, ax = plt.subplots(2, 2, figsize=multi_panel_size(10.0, 7.0), layout="constrained")
    t = np.arange(0.0, plan.timeline.duration_s, 0.01)
    feet = np.array([plan.foot_contacts_m(float(ti))[0] for ti in t])
    xs = np.linspace(-1.0, 5.0, 600)
    for leg, a in zip((0, 3, 1, 2), ax.ravel(), strict=True):
        a.plot(xs, plan.terrain.height(xs, np.zeros_like(xs)), "k-", label="terrain")
        a.plot(feet[:, leg, 0], feet[:, leg, 2], "r-", label=f"path of leg {leg + 1}")
        a.set(xlabel="X [m]", ylabel="Z [m]")
        a.legend(fontsize="small")
    save(fig, folder / "fig9.png")
    total, legs = multibody_moments(plan), leg_gravity_moments(plan)
    rest = _minus(total, legs)
    fig, ax = plt.subplots(1, 2, figsize=multi_panel_size(11.0, 3.5), layout="constrained")
    for a, key, lim in ((ax[0], "m13_nm", (-4, 2)), (ax[1], "m24_nm", (-2, 2))):
        a.plot(total.t_s, getattr(total, key), label="eq. 37 (18 DoF)")
        a.plot(rest.t_s, getattr(rest, key), label="less the static leg-gravity moment")
        a.axhspan(*lim, color="0.9", zorder=0, label="Fig. 12's axis range")
        a.set(xlabel="time [s]", ylabel=key[:3].upper() + " [N m]")
        a.legend(fontsize="small")
    save(fig, folder / "fig12.png")
    return {"fig8a": "fig8a.png", "fig9": "fig9.png", "fig12": "fig12.png"}


def table2_markdown(rows: dict[str, dict[str, float]]) -> str:
    """Table 2 beside the paper's: one line per reduction and part."""
    head = "| method | part | " + " | ".join(TABLE2_KEYS) + " |"
    lines = [head, "|" + "---|" * (len(TABLE2_KEYS) + 2)]
    for reduction, row in rows.items():
        paper = " | ".join(f"{v:.4f}" for v in PAPER_TABLE2[reduction])
        lines.append(f"| {reduction} | paper | {paper} |")
        for part in ("total", "no_leg_gravity"):
            ours = " | ".join(f"{row[f'{part}.{k}']:.4f}" for k in TABLE2_KEYS)
            lines.append(f"| {reduction} | ours, {part} | {ours} |")
    return "\n".join(lines) + "\n"
