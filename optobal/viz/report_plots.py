"""The figures of a sweep report, drawn from data the report computed (no row logic here).

- `plot_survival`: survival fraction against impact energy, one marker and line style per
  controller, each controller offset a little along x so equal results stay visible,
  error bars = Wilson 95 % score intervals (`SURVIVAL_CAPTION` says so under the plot).
- `plot_metric`: a metric per impact level and controller: a box where a group has
  `MIN_BOX_SAMPLES` or more values, the values themselves as points below that.
- `plot_drop_heights`: the maximum survivable drop height per controller; a height that
  is only a lower bound (survived everything tested) is drawn as a marker with an arrow
  up, a controller that fell at the lowest tested height as an arrow down from it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from optobal.viz.style import (
    controller_style,
    dodge,
    legend_outside,
    metric_label,
    plt,
    save,
)

#: Below this many values a box plot says nothing: the values are drawn as points.
MIN_BOX_SAMPLES = 5
SURVIVAL_CAPTION = (
    "Error bars: Wilson 95 % score intervals of the survival fraction (runs survived / valid "
    "runs). Controllers are offset slightly along x so that equal results stay visible."
)


@dataclass(frozen=True)
class SurvivalPoint:
    energy_j: float
    survived: int
    runs: int
    low: float  # Wilson 95 % interval of survived / runs
    high: float


def plot_survival(
    series: Mapping[str, Sequence[SurvivalPoint]], path: Path, title: str
) -> Path | None:
    """Survival fraction against impact energy [J], one series per controller."""
    if not any(series.values()):
        return None
    fig, ax = plt.subplots(figsize=(8.0, 4.6), layout="constrained")
    energies = [p.energy_j for pts in series.values() for p in pts]
    span = 0.04 * (max(energies) - min(energies) or max(energies) or 1.0)
    names = sorted(series)
    for i, name in enumerate(names):
        pts = sorted(series[name], key=lambda p: p.energy_j)
        if not pts:
            continue
        x = np.array([p.energy_j for p in pts]) + dodge(i, len(names), span)
        frac = np.array([p.survived / p.runs for p in pts])
        low, high = np.array([p.low for p in pts]), np.array([p.high for p in pts])
        err = np.maximum(0.0, [frac - low, high - frac])  # rounding: 0 - 1e-17
        ax.errorbar(x, frac, yerr=err, capsize=3, markersize=6, label=name, alpha=0.9,
                    **controller_style(name, names))
    ax.set_xlabel("impact energy m g dh [J]")
    ax.set_ylabel("survival fraction [runs survived / valid runs]")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(alpha=0.3)
    legend_outside(ax, title="controller")
    ax.set_title(title)
    fig.text(0.01, 0.005, SURVIVAL_CAPTION, fontsize=7, wrap=True, va="bottom")
    fig.get_layout_engine().set(rect=(0, 0.06, 1, 0.94))
    return save(fig, path)


def plot_metric(
    groups: Mapping[str, Mapping[str, np.ndarray]],
    levels: Sequence[str],
    metric: str,
    path: Path,
    title: str,
) -> Path | None:
    """`metric` per impact level (`levels`, x) and controller (`groups[controller]
    [level]` -> values): boxes from `MIN_BOX_SAMPLES` values, points below."""
    names = sorted(c for c, by_level in groups.items() if any(len(v) for v in by_level.values()))
    if not names or not levels:
        return None
    width = 0.8 / len(names)
    fig, ax = plt.subplots(figsize=(min(14.0, max(8.0, 0.7 * len(levels) * len(names) + 3)),
                                    4.6), layout="constrained")
    rng = np.random.default_rng(0)  # jitter of the points only
    for j, name in enumerate(names):
        style = controller_style(name, names)
        for i, level in enumerate(levels):
            values = np.asarray(groups[name].get(level, []), dtype=float)
            pos = i + dodge(j, len(names), 0.8 - width)
            if values.size >= MIN_BOX_SAMPLES:
                box = ax.boxplot([values], positions=[pos], widths=width * 0.85,
                                 patch_artist=True, manage_ticks=False)
                box["boxes"][0].set(facecolor=style["color"], alpha=0.5)
            elif values.size:
                xs = pos + rng.uniform(-0.25, 0.25, values.size) * width
                ax.plot(xs, values, ls="none", marker=style["marker"], color=style["color"],
                        markersize=6, alpha=0.9)
        ax.plot([], [], ls="none", marker=style["marker"], color=style["color"], label=name)
    ax.set_xticks(range(len(levels)), levels, fontsize=8, rotation=20, ha="right")
    ax.set_xlim(-0.6, len(levels) - 0.4)
    if metric == "peak_cop_excursion":
        ax.axhline(1.0, color="k", ls="--", lw=1, label="polygon edge (feet rotate)")
    ax.set_xlabel("impact")
    ax.set_ylabel(metric_label(metric))
    ax.grid(alpha=0.3, axis="y")
    legend_outside(ax, title=f"boxes: >= {MIN_BOX_SAMPLES} runs,\npoints: fewer")
    ax.set_title(title)
    return save(fig, path)


@dataclass(frozen=True)
class DropHeightBar:
    label: str  # controller (and condition)
    height_m: float | None  # highest height survived with every lower one (None: none)
    lower_bound: bool  # the next height was not decided (survived all, or too few runs)
    lowest_tested_m: float | None  # the lowest height, where a controller with none fell


def plot_drop_heights(bars: Sequence[DropHeightBar], path: Path, title: str) -> Path | None:
    """Maximum survivable drop height per controller: a bar where the limit was found,
    a hatched bar with an up arrow where it is only a lower bound, a down arrow from the
    lowest tested height where even that one fell. Controllers with nothing decided
    (too few runs at the lowest height) are left out; no bar at all: no figure."""
    drawn = [b for b in bars if b.height_m is not None or b.lowest_tested_m is not None]
    if not drawn:
        return None
    fig, ax = plt.subplots(figsize=(max(6.0, 1.2 * len(drawn) + 3.0), 4.2),
                           layout="constrained")
    top = max((b.height_m or b.lowest_tested_m or 0.0) for b in drawn)
    arrow = 0.12 * top
    lower = {"facecolor": "white", "edgecolor": "tab:blue", "hatch": "//", "width": 0.6}
    for i, b in enumerate(drawn):
        if b.height_m is not None and not b.lower_bound:
            ax.bar(i, b.height_m, color="tab:blue", alpha=0.8, width=0.6)
        elif b.height_m is not None:
            ax.bar(i, b.height_m, **lower)
            ax.annotate("", xy=(i, b.height_m + arrow), xytext=(i, b.height_m),
                        arrowprops={"arrowstyle": "-|>", "color": "tab:blue"})
            ax.text(i, b.height_m + arrow, "limit higher", ha="center", va="bottom",
                    fontsize=7)
        else:
            ax.annotate("", xy=(i, 0.0), xytext=(i, b.lowest_tested_m),
                        arrowprops={"arrowstyle": "-|>", "color": "tab:red"})
            ax.plot(i, b.lowest_tested_m, marker="_", markersize=18, color="tab:red")
    ax.set_xticks(range(len(drawn)), [b.label for b in drawn], fontsize=8, rotation=20,
                  ha="right")
    ax.set_ylim(0.0, top + 2.2 * arrow)
    ax.set_ylabel("max survivable drop height [m]")
    ax.grid(alpha=0.3, axis="y")
    ax.set_title(title)
    handles = [
        Patch(color="tab:blue", alpha=0.8, label="limit found"),
        Patch(facecolor="white", edgecolor="tab:blue", hatch="//",
              label="lower bound (next height\nnot decided)"),
        Line2D([], [], color="tab:red", marker="v", ls="none",
               label="below the lowest tested\nheight (fell there)"),
    ]
    legend_outside(ax, handles=handles)
    return save(fig, path)
