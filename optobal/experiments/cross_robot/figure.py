"""The cross-robot figure: survival against severity, one panel per robot."""

from __future__ import annotations

from pathlib import Path

from optobal.viz.style import controller_style, dodge, multi_panel_size, plt, save

from .runs import ROLES


def plot_survival(s: dict, path: Path) -> Path:
    """Per robot: the share of seeds that survived at each level (markers and lines) for
    blind, vision and the paper's baseline, and each one's largest survivable severity
    from the bisection (dotted vertical line)."""
    robots = list(s["robots"])
    fig, axes = plt.subplots(
        1, len(robots), figsize=multi_panel_size(3.2 * len(robots), 4.6),
        sharey=True, layout="constrained", squeeze=False,
    )  # fmt: skip
    levels = list(s["levels"].values())
    span = 0.3 * (levels[1] - levels[0]) if len(levels) > 1 else 0.0
    for ax, robot in zip(axes[0], robots, strict=True):
        r = s["robots"][robot]
        for k, role in enumerate(ROLES):
            style = controller_style(role, ROLES)
            cells = list(r["levels"][role].values())
            x = [v + dodge(k, len(ROLES), span) for v in levels]
            y = [c["survived"] / c["runs"] if c["runs"] else float("nan") for c in cells]
            ax.plot(x, y, label=f"{role} ({r['controllers'][role]})", **style)
            ax.axvline(r["largest"][role], color=style["color"], linestyle=":", linewidth=1.5)
        ax.set_title(robot, fontsize=9)
        ax.set_xlabel("severity s = m_b v / (M sqrt(g l))", fontsize=8)
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.2))  # below the data
    axes[0][0].set_ylabel("share of seeds that survived")
    fig.suptitle("Survival against severity (dotted: the largest severity survived, bisection)")
    return save(fig, path, palette=64)  # a line plot committed to the docs
