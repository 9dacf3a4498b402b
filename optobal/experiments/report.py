"""Markdown report of a results store: tables and figures, per robot.

`write_report(store_dir)` writes ``report.md`` and PNG figures into ``DIR/report/``:

- outcome counts per controller x impact level (survived / valid runs, errors apart);
- median and interquartile range of every ``metric.*`` column per controller x level;
- maximum survivable drop height per controller (and per any other varied parameter)
  by the majority-of-5 rule: a height is survived when at least 3 of its first 5 valid
  runs (lowest seeds, ``error`` rows left out) survived; the maximum survivable height
  is the highest tested height with it and every lower tested height survived;
- figures (`optobal.viz.report_plots`): survival fraction vs impact energy (ball mass x
  g x drop height) per controller with 95 % Wilson intervals, the peak CoP excursion per
  level and controller (boxes from 5 runs, points below), and the maximum survivable
  drop heights (lower bounds drawn as bounds).

Reading the store never changes it; everything here is a pure function of its rows.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import re
from collections import Counter, defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from optobal.errors import ConfigError
from optobal.experiments.jobs import headline_metric
from optobal.experiments.store import SCHEMA_VERSION, ResultStore, StoreError
from optobal.runs.units import GRAVITY_M_S2
from optobal.viz.report_plots import (
    SURVIVAL_CAPTION,
    DropHeightBar,
    SurvivalPoint,
    plot_metric,
    plot_survival,
)
from optobal.viz.report_plots import plot_drop_heights as draw_drop_heights
from optobal.viz.style import metric_label

#: Majority-of-5 rule for a survived drop height (paper 003 repeats each level 5 times).
MAJORITY_RUNS = 5
MAJORITY_NEEDED = 3
#: Scenario fields that are not part of a "condition" (they vary within one).
NOT_CONDITION = ("seed", "controller", "drop_height_m", "level", "robot")

Row = dict[str, Any]


# ---------------------------------------------------------------- row helpers


def load_rows(store_dir: Path | str) -> list[Row]:
    """All rows of the store at `store_dir` (one per run)."""
    return ResultStore(store_dir).rows()


def scenario_of(row: Row) -> dict[str, Any]:
    """The full scenario of a row (from its JSON column: exact, typed)."""
    text = row.get("scenario_json")
    if text:
        return json.loads(text)
    return {k[len("scenario.") :]: v for k, v in row.items() if k.startswith("scenario.")}


@dataclass(frozen=True, order=True)
class Impact:
    """An impact level for grouping: sorted by drop height, labelled by its name."""

    drop_height_m: float
    label: str


def is_ball_impact(row: Row) -> bool:
    """The run's disturbance is the ball pendulum (rows without the column: the humanoid's
    stores before the shared vocabulary, always a ball)."""
    return row.get("scenario.disturbance", "ball") == "ball"


def _push_label(row: Row) -> str:
    impulse, force = row.get("scenario.push_impulse_n_s"), row.get("scenario.push_force_n")
    if isinstance(impulse, int | float):
        return f"push {impulse:g} N s"
    return f"push {force:g} N x {row.get('scenario.push_duration_s'):g} s"


def impact_of(row: Row) -> Impact:
    """The row's impact for grouping: its ball's drop height (and level), its push, or
    no disturbance."""
    kind = row.get("scenario.disturbance", "ball")
    if kind == "none":
        return Impact(math.inf, "no disturbance")
    if kind == "push":
        return Impact(math.inf, _push_label(row))
    dh = row.get("scenario.drop_height_m")
    level = row.get("scenario.level")
    if isinstance(dh, int | float) and math.isfinite(dh):
        label = f"{level} ({dh:g} m)" if level else f"{dh:g} m"
        return Impact(float(dh), label)
    return Impact(math.inf, str(level) if level else "all")


def metric_names(rows: Iterable[Row]) -> list[str]:
    names: set[str] = set()
    for row in rows:
        names.update(k[len("metric.") :] for k in row if k.startswith("metric."))
    return sorted(names)


def finite(values: Iterable[Any]) -> np.ndarray:
    arr = np.array([v for v in values if isinstance(v, int | float)], dtype=float)
    return arr[np.isfinite(arr)]


def fmt(value: float, digits: int = 3) -> str:
    if value is None or not math.isfinite(value):
        return "-"
    return f"{value:.{digits}g}"


def median_iqr(values: Iterable[Any]) -> str:
    """``median [q1, q3] (n)`` of the finite values, or ``-``."""
    arr = finite(values)
    if arr.size == 0:
        return "-"
    q1, med, q3 = np.percentile(arr, [25, 50, 75])
    return f"{fmt(med)} [{fmt(q1)}, {fmt(q3)}]"


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a binomial proportion (n > 0)."""
    p = successes / n
    denom = 1 + z * z / n
    center = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, center - half), min(1.0, center + half)


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def safe_name(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", text).strip("-") or "x"


def condition_of(row: Row, varied: Sequence[str]) -> tuple:
    """The values of the varied non-impact parameters (ball mass, azimuth, ...)."""
    return tuple(row.get(f"scenario.{name}") for name in varied)


def varied_parameters(rows: Sequence[Row]) -> list[str]:
    """Scenario fields (other than seed, controller, impact) that take >1 value."""
    values: dict[str, set] = defaultdict(set)
    for row in rows:
        for key, value in row.items():
            if key.startswith("scenario."):
                values[key[len("scenario.") :]].add(json.dumps(value))
    return sorted(n for n, v in values.items() if len(v) > 1 and n not in NOT_CONDITION)


# ---------------------------------------------------------------- tables


def outcome_table(rows: Sequence[Row]) -> str:
    """survived/valid per controller x impact level, plus totals per outcome."""
    impacts = sorted({impact_of(r) for r in rows})
    controllers = sorted({r["controller"] for r in rows})
    cells: dict[tuple[str, Impact], Counter] = defaultdict(Counter)
    for r in rows:
        cells[(r["controller"], impact_of(r))][r["outcome"]] += 1

    def cell(counts: Counter) -> str:
        valid = sum(v for k, v in counts.items() if k != "error")
        if not counts:
            return ""
        text = f"{counts.get('survived', 0)}/{valid}"
        if counts.get("error"):
            text += f" (+{counts['error']} error)"
        return text

    if len(impacts) == 1 and not math.isfinite(impacts[0].drop_height_m):
        impacts = []  # no impact levels: the "all" column alone
    body = []
    for c in controllers:
        total = Counter(r["outcome"] for r in rows if r["controller"] == c)
        body.append([c, *[cell(cells[(c, imp)]) for imp in impacts], cell(total)])
    survival = markdown_table(["controller", *[i.label for i in impacts], "all"], body)
    outcomes = ("survived", "fell", "diverged", "error")
    totals = []
    for c in controllers:
        counts = Counter(r["outcome"] for r in rows if r["controller"] == c)
        totals.append([c, *[counts.get(o, 0) for o in outcomes], sum(counts.values())])
    return (
        "Survived / valid runs (valid = not `error`):\n\n"
        + survival
        + "\n\nRuns per outcome:\n\n"
        + markdown_table(["controller", *outcomes, "total"], totals)
    )


def metrics_table(rows: Sequence[Row]) -> str:
    """median [q1, q3] of each metric per controller x impact level (valid runs)."""
    names = metric_names(rows)
    if not names:
        return "No metrics in these rows."
    groups: dict[tuple[str, Impact], list[Row]] = defaultdict(list)
    for r in rows:
        if r["outcome"] != "error":
            groups[(r["controller"], impact_of(r))].append(r)
    body = []
    for (c, imp), members in sorted(groups.items()):
        body.append(
            [c, imp.label, len(members)]
            + [median_iqr(m.get(f"metric.{n}") for m in members) for n in names]
        )
    return "Median [first quartile, third quartile] over valid runs:\n\n" + markdown_table(
        ["controller", "impact", "n", *names], body
    )


@dataclass(frozen=True)
class DropHeightResult:
    """Majority-of-5 verdicts of one controller and condition."""

    controller: str
    condition: tuple
    verdicts: tuple[tuple[float, str], ...]  # (height, "survived" | "fell" | "n<5")
    max_survivable_m: float | None  # None: not even the lowest height
    note: str


def max_survivable_drop_height(
    rows: Sequence[Row], varied: Sequence[str]
) -> list[DropHeightResult]:
    """Majority-of-5 maximum survivable drop height per controller and condition."""
    groups: dict[tuple[str, tuple], dict[float, list[Row]]] = defaultdict(lambda: defaultdict(list))
    for r in rows:
        dh = r.get("scenario.drop_height_m")
        if r["outcome"] == "error" or not is_ball_impact(r) or not isinstance(dh, int | float):
            continue
        groups[(r["controller"], condition_of(r, varied))][float(dh)].append(r)
    results = []
    for (controller, cond), by_height in sorted(groups.items(), key=lambda kv: str(kv[0])):
        verdicts = []
        for h in sorted(by_height):
            runs = sorted(by_height[h], key=lambda r: r.get("scenario.seed") or 0)[:MAJORITY_RUNS]
            if len(runs) < MAJORITY_RUNS:
                verdicts.append((h, f"n<{MAJORITY_RUNS}"))
                continue
            survived = sum(r["outcome"] == "survived" for r in runs)
            verdicts.append((h, "survived" if survived >= MAJORITY_NEEDED else "fell"))
        best: float | None = None
        note = ""
        for i, (h, verdict) in enumerate(verdicts):
            if verdict == "survived":
                best = h
                continue
            if verdict.startswith("n<"):
                note = f"stops at {h:g} m: only {len(by_height[h])} valid runs (need 5)"
            else:
                later = [g for g, v in verdicts[i + 1 :] if v == "survived"]
                if later:
                    note = f"not monotone: also survived at {', '.join(f'{g:g}' for g in later)} m"
                elif best is None:
                    note = f"fell at the lowest tested height {h:g} m"
            break
        else:
            if verdicts:
                note = "survived every tested height (the limit lies higher)"
        results.append(DropHeightResult(controller, cond, tuple(verdicts), best, note))
    return results


def drop_height_table(results: Sequence[DropHeightResult], varied: Sequence[str]) -> str:
    if not results:
        return "No drop heights in these rows."
    body = []
    for res in results:
        tested = ", ".join(
            f"{h:g}{'' if v == 'survived' else ' (' + v + ')'}" for h, v in res.verdicts
        )
        best = f"{res.max_survivable_m:g}" if res.max_survivable_m is not None else "none"
        body.append([res.controller, *res.condition, tested, best, res.note])
    return (
        f"A height counts as survived when at least {MAJORITY_NEEDED} of its first "
        f"{MAJORITY_RUNS} valid runs (lowest seeds) survived; the maximum survivable height "
        "is the highest tested height survived together with every lower one.\n\n"
        + markdown_table(
            ["controller", *varied, "tested heights [m]", "max survivable [m]", "note"], body
        )
    )


# ---------------------------------------------------------------- figures


def survival_points(rows: Sequence[Row]) -> dict[str, list[SurvivalPoint]]:
    """Per controller: survival at each impact energy m g dh [J] with its Wilson 95 %
    interval (``error`` rows left out)."""
    points: dict[str, dict[float, list[bool]]] = defaultdict(lambda: defaultdict(list))
    for r in rows:
        m, dh = r.get("scenario.ball_mass_kg"), r.get("scenario.drop_height_m")
        if r["outcome"] == "error" or not is_ball_impact(r) or not isinstance(m, int | float):
            continue
        if not isinstance(dh, int | float):
            continue
        energy = round(float(m) * GRAVITY_M_S2 * float(dh), 6)
        points[r["controller"]][energy].append(r["outcome"] == "survived")
    return {
        c: [
            SurvivalPoint(e, sum(v), len(v), *wilson_interval(sum(v), len(v)))
            for e, v in sorted(by_e.items())
        ]
        for c, by_e in points.items()
    }


def plot_survival_vs_energy(rows: Sequence[Row], path: Path, title: str) -> Path | None:
    """Survival fraction vs impact energy m g dh [J] per controller (Wilson 95 %)."""
    return plot_survival(survival_points(rows), path, title)


def plot_metric_boxes(rows: Sequence[Row], metric: str, path: Path, title: str) -> Path | None:
    """`metric` per impact level, one box (or, below 5 runs, points) per controller."""
    key = f"metric.{metric}"
    valid = [r for r in rows if r["outcome"] != "error"]
    impacts = sorted({impact_of(r) for r in valid})
    groups = {
        c: {
            imp.label: finite(
                r.get(key) for r in valid if r["controller"] == c and impact_of(r) == imp
            )
            for imp in impacts
        }
        for c in sorted({r["controller"] for r in valid})
    }
    return plot_metric(groups, [imp.label for imp in impacts], metric, path, title)


def _drop_height_bar(res: DropHeightResult) -> DropHeightBar:
    verdicts = [v for _, v in res.verdicts]
    undecided = next((v for v in verdicts if v != "survived"), "n<")
    lowest = res.verdicts[0] if res.verdicts else None
    return DropHeightBar(
        label=res.controller
        + ("\n" + ", ".join(f"{v}" for v in res.condition) if res.condition else ""),
        height_m=res.max_survivable_m,
        lower_bound=res.max_survivable_m is not None and undecided.startswith("n<"),
        lowest_tested_m=lowest[0] if lowest is not None and lowest[1] == "fell" else None,
    )


def plot_drop_heights(results: Sequence[DropHeightResult], path: Path, title: str) -> Path | None:
    """Maximum survivable drop height per controller and condition (lower bounds marked)."""
    return draw_drop_heights([_drop_height_bar(res) for res in results], path, title)


# ---------------------------------------------------------------- the report


def _versions(rows: Sequence[Row]) -> str:
    parts = []
    for key in sorted({k for r in rows for k in r if k.startswith("version.")}):
        values = sorted({str(r.get(key)) for r in rows if r.get(key) is not None})
        parts.append(f"{key[len('version.') :]} {', '.join(values)}")
    return "; ".join(parts) or "unknown"


def robot_section(rows: Sequence[Row], robot: str, out: Path) -> list[str]:
    """Markdown lines of one robot's section; writes its figures into `out`."""
    varied = varied_parameters(rows)
    lines = [f"## Robot `{robot}`", ""]
    lines += [
        f"{len(rows)} runs; controllers: {', '.join(sorted({r['controller'] for r in rows}))}"
    ]
    if varied:
        lines[-1] += f"; also varied: {', '.join(varied)}"
    lines += ["", "### Outcomes", "", outcome_table(rows), ""]
    lines += ["### Metrics", "", metrics_table(rows), ""]
    heights = max_survivable_drop_height(rows, varied)
    lines += ["### Maximum survivable drop height (majority of 5)", ""]
    lines += [drop_height_table(heights, varied), ""]
    lines += ["### Figures", ""]
    stem = safe_name(robot)
    headline = headline_metric(robot, metric_names(rows))
    figures = [
        (
            plot_survival_vs_energy(
                rows, out / f"{stem}-survival-vs-energy.png", f"{robot}: survival vs impact energy"
            ),
            "survival vs impact energy. " + SURVIVAL_CAPTION,
        ),
        (
            plot_metric_boxes(
                rows,
                headline,
                out / f"{stem}-{safe_name(headline)}.png",
                f"{robot}: {metric_label(headline)}",
            ),
            metric_label(headline),
        ),
        (
            plot_drop_heights(
                heights,
                out / f"{stem}-max-drop-height.png",
                f"{robot}: max survivable drop height (majority of 5)",
            ),
            "maximum survivable drop height",
        ),
    ]
    for path, caption in figures:
        name = caption.split(".")[0]
        if path is None:
            lines.append(f"- {name}: no data for this figure")
        else:
            lines.append(f"![{name}]({path.name})")
            if caption != name:
                lines += ["", f"*{caption}*"]
        lines.append("")
    errors = [r for r in rows if r["outcome"] == "error"]
    if errors:
        reasons = Counter(str(r.get("reason", ""))[:160] for r in errors)
        lines += ["### Errors", ""]
        lines += [
            markdown_table(["runs", "reason"], [[n, f"`{k}`"] for k, n in reasons.most_common()])
        ]
        lines.append("")
    return lines


def write_report(store_dir: Path | str, out: Path | str | None = None) -> Path:
    """Write ``report.md`` and its figures for the store at `store_dir`; returns the
    markdown path. `out` defaults to ``<store_dir>/report``."""
    store_dir = Path(store_dir)
    rows = load_rows(store_dir)
    if not rows:
        raise ConfigError(f"{store_dir}: the results store holds no rows yet; run a sweep first")
    out = Path(out) if out is not None else store_dir / "report"
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise StoreError(f"--out {out}: cannot create the report folder ({err.strerror})") from err
    by_robot: dict[str, list[Row]] = defaultdict(list)
    for r in rows:
        by_robot[str(r.get("robot") or "unknown")].append(r)
    lines = [
        f"# Sweep report: `{store_dir}`",
        "",
        f"{len(rows)} runs of {len(by_robot)} robot(s) ({', '.join(sorted(by_robot))}); "
        f"results-store schema {SCHEMA_VERSION}; {_versions(rows)}. "
        f"Written {_dt.datetime.now(_dt.UTC).isoformat(timespec='seconds')}.",
        "",
    ]
    for robot in sorted(by_robot):
        lines += robot_section(by_robot[robot], robot, out)
    path = out / "report.md"
    try:
        path.write_text("\n".join(lines).rstrip() + "\n")
    except OSError as err:
        raise StoreError(f"{path}: cannot write the report ({err.strerror})") from err
    return path


def cmd_report(args: argparse.Namespace) -> int:
    path = write_report(args.store, args.out)
    print(f"report -> {path}")
    return 0


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the `report` subcommand."""
    p = sub.add_parser("report", help="markdown report (tables, figures) of a results store")
    p.add_argument("store", type=Path, metavar="DIR", help="results store (a sweep's --out)")
    p.add_argument("--out", type=Path, metavar="DIR", help="report folder (default DIR/report)")
    p.set_defaults(func=cmd_report)
    return p
