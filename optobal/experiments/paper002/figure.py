"""The paper-002 reproduction's figures beyond the paper's Fig. 8a, 9, 12 (which
`paper_eval.write_figures` draws): Fig. 8b's, 10's and 12's kinds from the contact runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from optobal.controllers.quadruped_zmp3d.experiment import TrotResult
from optobal.controllers.quadruped_zmp3d.moments import multibody_moments, point_mass_moments
from optobal.viz.style import multi_panel_size, plt, save

#: Colours the committed line plots are quantised to (`optobal.viz.style.save`'s palette:
#: about a quarter of the size).
FIGURE_PALETTE = 64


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


def fig_disturbance(shown: list[tuple[str, TrotResult]], onset_s: float, path: Path) -> None:
    """Base y off the plan and tilt of the disturbance runs, the onset dotted."""
    fig, ax = plt.subplots(1, 2, figsize=multi_panel_size(11.0, 3.5), layout="constrained")
    for label, r in shown:
        run = r.run
        ax[0].plot(run.t_s, run.base_pos_m[:, 1] - run.planned_base_pos_m[:, 1], label=label)
        ax[1].plot(run.t_s, run.tilt_rad, label=label)
    for a in ax:
        a.axvline(onset_s, color="k", ls=":", lw=0.8)
    ax[0].set(xlabel="time [s]", ylabel="base y - plan [m]")
    ax[1].set(xlabel="time [s]", ylabel="tilt from plan [rad]")
    ax[0].legend(fontsize="x-small")
    save(fig, path)
