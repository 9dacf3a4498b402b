"""Paired comparison of two controllers on identical scenarios and seeds.

Two runs pair when their scenarios are identical except for the controller
(`jobs.pair_hash`) and they belong to the same robot. A and B are controller names, or
cross-robot roles (``vision``, ``blind``, ``baseline``), which name each robot's own
controller in that role (`controller_for`): ``--a vision --b blind`` on the cross-robot
store pairs every robot's vision variant with its blind controller. Pairs with an
``error`` on either side are left out (and counted). For each pair:

- outcome: a *win* for A when A survived and B did not, a *loss* when B survived and A
  did not, a tie otherwise; the exact two-sided sign test (binomial, p = 1/2) on wins
  against losses, ties dropped;
- each metric: the difference A - B, its median and interquartile range, how often A is
  lower or higher, and the sign test on those counts (which direction is better depends
  on the metric, so none is assumed).

`write_comparison` writes ``compare.md`` and ``compare.png`` (paired scatter of one
metric, wins/ties/losses per impact level) into ``DIR/compare-<a>-vs-<b>/``.
"""

from __future__ import annotations

import argparse
import math
from collections import Counter, defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from optobal.errors import ConfigError
from optobal.experiments.jobs import headline_metric, jobs, pair_hash
from optobal.experiments.report import (
    fmt,
    impact_of,
    load_rows,
    markdown_table,
    metric_names,
    safe_name,
    scenario_of,
)
from optobal.experiments.store import StoreError
from optobal.viz.style import metric_label, multi_panel_size, plt, save

Row = dict[str, Any]


def sign_test(plus: int, minus: int) -> float:
    """Exact two-sided sign test: P(a split at least this uneven | p = 1/2)."""
    n = plus + minus
    if n == 0:
        return 1.0
    k = min(plus, minus)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2**n
    return min(1.0, 2 * tail)


@dataclass
class Comparison:
    a: str
    b: str
    pairs: list[tuple[Row, Row]] = field(default_factory=list)
    unpaired_a: int = 0
    unpaired_b: int = 0
    with_error: int = 0

    @property
    def wins(self) -> int:
        return sum(_win(ra, rb) == 1 for ra, rb in self.pairs)

    @property
    def losses(self) -> int:
        return sum(_win(ra, rb) == -1 for ra, rb in self.pairs)

    @property
    def ties(self) -> int:
        return len(self.pairs) - self.wins - self.losses

    @property
    def p_value(self) -> float:
        return sign_test(self.wins, self.losses)


def _win(ra: Row, rb: Row) -> int:
    sa, sb = ra["outcome"] == "survived", rb["outcome"] == "survived"
    return int(sa) - int(sb)


def controller_for(robot: str, name: str) -> str:
    """The controller `name` stands for on `robot`: a cross-robot role (``blind``,
    ``vision``, ``baseline``: `optobal.runs.job.CrossRobot`) names that robot's controller
    in the role; any other name is a controller's own."""
    job = jobs().get(robot)
    roles = job.cross_robot.controllers() if job is not None and job.cross_robot else {}
    return roles.get(name, name)


def pair_runs(rows: Sequence[Row], a: str, b: str) -> Comparison:
    """Pairs (A row, B row) on identical scenarios except the controller; A and B are
    controllers or cross-robot roles (`controller_for`), resolved per robot."""
    if a == b:
        raise ConfigError(f"--a and --b: both are {a!r}; compare two different controllers")

    def side(r: Row) -> str | None:
        robot = str(r.get("robot"))
        for name in (a, b):
            if r["controller"] == controller_for(robot, name):
                return name
        return None

    sides: dict[str, dict[tuple[str, str], Row]] = {a: {}, b: {}}
    for r in rows:
        name = side(r)
        if name is not None:
            key = (str(r.get("robot")), pair_hash(scenario_of(r)))
            sides[name][key] = r
    controllers = sorted({r["controller"] for r in rows})
    for name, option in ((a, "--a"), (b, "--b")):
        if not sides[name]:
            raise ConfigError(
                f"{option} {name!r}: no runs of this controller (or cross-robot role) in the "
                f"store; controllers present: {', '.join(controllers) or 'none'}"
            )
    cmp = Comparison(a, b)
    for key, ra in sorted(sides[a].items()):
        rb = sides[b].get(key)
        if rb is None:
            cmp.unpaired_a += 1
        elif "error" in (ra["outcome"], rb["outcome"]):
            cmp.with_error += 1
        else:
            cmp.pairs.append((ra, rb))
    cmp.unpaired_b = sum(key not in sides[a] for key in sides[b])
    return cmp


def metric_rows(cmp: Comparison) -> list[list[Any]]:
    """Per metric: n, median and IQR of A - B, A lower / higher / equal, sign-test p."""
    out = []
    for name in metric_names(r for pair in cmp.pairs for r in pair):
        key = f"metric.{name}"
        d = []
        for ra, rb in cmp.pairs:
            va, vb = ra.get(key), rb.get(key)
            if isinstance(va, int | float) and isinstance(vb, int | float):
                if math.isfinite(va) and math.isfinite(vb):
                    d.append(va - vb)
        arr = np.array(d, dtype=float)
        if arr.size == 0:
            out.append([name, 0, "-", "-", "-", "-", "-", "-"])
            continue
        q1, med, q3 = np.percentile(arr, [25, 50, 75])
        lower, higher = int((arr < 0).sum()), int((arr > 0).sum())
        out.append(
            [
                name,
                arr.size,
                fmt(med),
                f"[{fmt(q1)}, {fmt(q3)}]",
                lower,
                higher,
                int(arr.size - lower - higher),
                f"{sign_test(lower, higher):.3g}",
            ]
        )
    return out


def per_impact_rows(cmp: Comparison) -> list[list[Any]]:
    groups: dict[Any, Counter] = defaultdict(Counter)
    for ra, rb in cmp.pairs:
        w = _win(ra, rb)
        groups[impact_of(ra)]["win" if w > 0 else "loss" if w < 0 else "tie"] += 1
    return [
        [imp.label, sum(c.values()), c["win"], c["tie"], c["loss"]]
        for imp, c in sorted(groups.items())
    ]


def plot_comparison(cmp: Comparison, metric: str, path: Path) -> Path:
    """Paired scatter of `metric` (B vs A, diagonal = equal) and wins/ties/losses per
    impact level; legends below the panels, outside the data."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=multi_panel_size(12.0, 5.6),
                                   layout="constrained")
    key = f"metric.{metric}"
    colours = {1: "tab:green", 0: "tab:gray", -1: "tab:red"}
    markers = {1: "^", 0: "o", -1: "v"}
    names = {
        1: f"{cmp.a} survived, {cmp.b} not",
        0: "same outcome",
        -1: f"{cmp.b} survived, {cmp.a} not",
    }
    for w in (0, 1, -1):
        pts = [
            (ra.get(key), rb.get(key))
            for ra, rb in cmp.pairs
            if _win(ra, rb) == w
            and isinstance(ra.get(key), int | float)
            and isinstance(rb.get(key), int | float)
        ]
        if pts:
            xs, ys = zip(*pts, strict=True)
            ax1.scatter(xs, ys, s=22, color=colours[w], marker=markers[w], alpha=0.8,
                        label=names[w])
    lim = [v for ra, rb in cmp.pairs for v in (ra.get(key), rb.get(key))]
    lim = [v for v in lim if isinstance(v, int | float) and math.isfinite(v)]
    if lim:
        lo, hi = min(lim), max(lim)
        ax1.plot([lo, hi], [lo, hi], color="k", lw=1, ls="--", label="equal")
    ax1.set_xlabel(f"{cmp.a}: {metric_label(metric)}", fontsize=8)
    ax1.set_ylabel(f"{cmp.b}: {metric_label(metric)}", fontsize=8)
    ax1.grid(alpha=0.3)
    ax1.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    ax1.set_title(f"{len(cmp.pairs)} paired runs")
    impacts = per_impact_rows(cmp)
    x = np.arange(len(impacts))
    for offset, (col, label, colour) in zip(
        (-0.25, 0.0, 0.25),
        (
            (2, f"{cmp.a} wins", "tab:green"),
            (3, "ties", "tab:gray"),
            (4, f"{cmp.b} wins", "tab:red"),
        ),
        strict=True,
    ):
        ax2.bar(x + offset, [row[col] for row in impacts], width=0.25, color=colour, label=label)
    ax2.set_xticks(x, [row[0] for row in impacts], fontsize=8, rotation=25, ha="right")
    ax2.set_xlabel("impact")
    ax2.set_ylabel("pairs [count]")
    ax2.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.4), ncol=3)
    ax2.grid(alpha=0.3, axis="y")
    ax2.set_title(
        f"wins {cmp.wins}, ties {cmp.ties}, losses {cmp.losses}; sign test p = {cmp.p_value:.3g}"
    )
    return save(fig, path)


def write_comparison(
    store_dir: Path | str,
    a: str,
    b: str,
    out: Path | str | None = None,
    metric: str | None = None,
) -> Path:
    """Write ``compare.md`` and ``compare.png`` for controllers `a` vs `b`; returns the
    markdown path. `out` defaults to ``<store_dir>/compare-<a>-vs-<b>``; `metric` to the
    robot's headline metric (`Job.headline_metric`)."""
    store_dir = Path(store_dir)
    rows = load_rows(store_dir)
    cmp = pair_runs(rows, a, b)
    if not cmp.pairs:
        raise ConfigError(
            f"--a {a!r} --b {b!r}: no paired runs (identical scenarios and seeds, both "
            f"without error) in {store_dir}; {cmp.unpaired_a} runs of {a} and "
            f"{cmp.unpaired_b} of {b} have no partner, {cmp.with_error} pairs had an error"
        )
    names = metric_names(r for pair in cmp.pairs for r in pair)
    if metric is None:
        metric = headline_metric(str(cmp.pairs[0][0].get("robot")), names)
    if metric not in names:
        raise ConfigError(f"--metric {metric!r}: allowed values are {', '.join(names)}")
    out = Path(out) if out is not None else store_dir / f"compare-{safe_name(a)}-vs-{safe_name(b)}"
    try:
        out.mkdir(parents=True, exist_ok=True)
        figure = plot_comparison(cmp, metric, out / "compare.png")
    except OSError as err:
        raise StoreError(f"--out {out}: cannot write the comparison ({err.strerror})") from err
    lines = [
        f"# `{a}` (A) vs `{b}` (B): {store_dir}",
        "",
        f"{len(cmp.pairs)} pairs on identical scenarios and seeds (controller aside). "
        f"Left out: {cmp.with_error} pairs with an `error` run, {cmp.unpaired_a} runs of "
        f"{a} and {cmp.unpaired_b} of {b} without a partner.",
        "",
        "## Outcomes",
        "",
        markdown_table(
            [
                "pairs",
                f"wins ({a} survived, {b} not)",
                "ties",
                f"losses ({b} survived, {a} not)",
                "sign test p (two-sided)",
            ],
            [[len(cmp.pairs), cmp.wins, cmp.ties, cmp.losses, f"{cmp.p_value:.3g}"]],
        ),
        "",
        "Per impact level:",
        "",
        markdown_table(["impact", "pairs", "wins", "ties", "losses"], per_impact_rows(cmp)),
        "",
        "## Metrics (differences A - B per pair)",
        "",
        markdown_table(
            ["metric", "n", "median A - B", "IQR", "A lower", "A higher", "equal", "sign test p"],
            metric_rows(cmp),
        ),
        "",
        f"![{a} vs {b}]({figure.name})",
        "",
    ]
    path = out / "compare.md"
    try:
        path.write_text("\n".join(lines))
    except OSError as err:
        raise StoreError(f"{path}: cannot write the comparison ({err.strerror})") from err
    return path


def cmd_compare(args: argparse.Namespace) -> int:
    path = write_comparison(args.store, args.a, args.b, args.out, args.metric)
    print(f"compare -> {path}")
    return 0


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the `compare` subcommand."""
    p = sub.add_parser("compare", help="paired comparison of two controllers in a store")
    p.add_argument("store", type=Path, metavar="DIR", help="results store (a sweep's --out)")
    p.add_argument("--a", required=True, metavar="CONTROLLER",
                   help="a controller, or a cross-robot role: vision, blind, baseline")
    p.add_argument("--b", required=True, metavar="CONTROLLER")
    p.add_argument("--metric", help="metric of the paired scatter (default: the robot's "
                   "headline metric, `run_experiment robots`)")
    p.add_argument("--out", type=Path, metavar="DIR", help="default DIR/compare-A-vs-B")
    p.set_defaults(func=cmd_compare)
    return p
