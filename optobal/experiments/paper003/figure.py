"""The mass x rod map of the paper-003 reproduction as one figure."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from optobal.experiments.scenario import LEVEL_NAMES  # noqa: E402


def plot_mass_map(mass_map: dict, path: Path) -> Path:
    """One panel per controller (rows) and rod (columns): the fraction of seeds that
    survived, per ball mass (x) and level (y); the paper's pattern marked on vision's."""
    cells = mass_map["cells"]
    labels, rods = list(cells), list(next(iter(cells.values())))
    fig, axes = plt.subplots(len(labels), len(rods), figsize=(12, 2.3 * len(labels) + 1),
                             squeeze=False, constrained_layout=True)
    image = None
    for i, label in enumerate(labels):
        for j, rod in enumerate(rods):
            masses = list(cells[label][rod])
            grid = np.array([[c["survived"] / c["runs"] if c["runs"] else np.nan
                              for c in cells[label][rod][m].values()] for m in masses]).T
            ax = axes[i, j]
            image = ax.imshow(grid, origin="lower", aspect="auto", cmap="RdYlGn", vmin=0, vmax=1)
            ax.set_xticks(range(len(masses)), [f"{m:g}" for m in masses])
            ax.set_yticks(range(len(LEVEL_NAMES)), LEVEL_NAMES, fontsize=8)
            ax.set_title(f"{label}, rod {rod:g} m", fontsize=10)
            if label == "vision":
                held = [k for k, m in enumerate(masses) if mass_map["pattern"][rod].get(m)]
                ax.scatter(held, [len(LEVEL_NAMES) - 0.5] * len(held), marker="v", color="k",
                           clip_on=False, label="paper's pattern holds")
                if held:
                    ax.legend(loc="upper left", bbox_to_anchor=(0, -0.25), fontsize=8)
            if i == len(labels) - 1:
                ax.set_xlabel("ball mass [kg]")
    fig.colorbar(image, ax=axes, shrink=0.6, label="fraction of seeds that survived")
    fig.suptitle("Paper 003, reading A: survival per ball mass, rod and level")
    path = Path(path)
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return path
