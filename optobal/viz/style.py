"""What every figure shares: resolution, sizes, per-controller markers, human labels.

Figures are written at `DPI` (150); a figure of several panels is at least
`MIN_MULTI_PANEL_WIDTH_IN` wide (1200 px), and legends sit outside the data
(`legend_outside`). Controllers get a fixed colour, marker and line style each, so that
equal results drawn on top of each other stay visible (`controller_style`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from PIL import Image  # noqa: E402 - matplotlib's own dependency

DPI = 150
#: 1200 px at `DPI`: the narrowest a figure of several panels may be [in].
MIN_MULTI_PANEL_WIDTH_IN = 8.0
MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
LINESTYLES = ("-", "--", "-.", ":")
#: Known controllers keep their look across figures; others take the next free style.
KNOWN_CONTROLLERS = ("vision", "oracle", "blind", "fixed-high", "fixed-low")

#: Metric column -> axis label with its unit.
METRIC_LABELS = {
    "peak_cop_excursion": "peak CoP excursion [fraction of the polygon half-length]",
    "peak_com_displacement_m": "peak CoM displacement [m]",
    "impact_speed_mps": "impact speed [m/s]",
    "impact_time_s": "impact time [s]",
    "settling_time_s": "settling time after impact [s]",
    "peak_motor_torque_nm": "peak motor torque [N m]",
    "saturation_time_s": "time with a motor saturated [s]",
    "lead_before_impact_s": "trigger lead before impact [s]",
}
_UNITS = (("_mps", "m/s"), ("_m_s", "m/s"), ("_n_m", "N m"), ("_nm", "N m"), ("_n_s", "N s"),
          ("_n", "N"), ("_m", "m"), ("_s", "s"), ("_j", "J"), ("_rad", "rad"))


def metric_label(name: str) -> str:
    """Axis label of a metric column: a known label, else the words and the unit its
    name ends with (``settling_time_s`` -> ``settling time [s]``)."""
    if name in METRIC_LABELS:
        return METRIC_LABELS[name]
    for suffix, unit in _UNITS:
        if name.endswith(suffix):
            return f"{name[: -len(suffix)].replace('_', ' ')} [{unit}]"
    return name.replace("_", " ")


def controller_style(name: str, others: list[str] | tuple[str, ...] = ()) -> dict[str, Any]:
    """Colour, marker and line style of controller `name` (`others`: every controller of
    the figure, which places an unknown name after the known ones)."""
    order = list(KNOWN_CONTROLLERS) + sorted(set(others) - set(KNOWN_CONTROLLERS))
    i = order.index(name) if name in order else len(order)
    return {
        "color": plt.get_cmap("tab10")(i % 10),
        "marker": MARKERS[i % len(MARKERS)],
        "linestyle": LINESTYLES[i % len(LINESTYLES)],
    }


def dodge(index: int, count: int, span: float) -> float:
    """Horizontal offset of series `index` of `count`, spread over `span` (centred)."""
    return 0.0 if count <= 1 else (index - (count - 1) / 2) * span / (count - 1)


def legend_outside(ax: Any, **kwargs: Any) -> Any:
    """The axes' legend to the right of it, outside the data."""
    return ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                     fontsize=8, **kwargs)


def multi_panel_size(width_in: float, height_in: float) -> tuple[float, float]:
    """A multi-panel figure size, widened to `MIN_MULTI_PANEL_WIDTH_IN` if narrower."""
    return max(width_in, MIN_MULTI_PANEL_WIDTH_IN), height_in


def save(fig: Any, path: Path | str, palette: int | None = None) -> Path:
    """Write `fig` at `DPI` and close it; `palette`: quantise to that many colours (a
    quarter of the size for line plots committed to the docs)."""
    path = Path(path)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    if palette:
        with Image.open(path) as img:
            small = img.convert("RGB").convert("P", palette=Image.Palette.ADAPTIVE,
                                               colors=palette)
        small.save(path, optimize=True)
    return path

