"""Rows of the paper-003 reproduction -> every number its document states.

`summarise` computes; `optobal.experiments.paper003.document` only formats. Each number
and each verdict (reproduced or not) the document prints is a value of the dict returned
here, so a test can check the document against it.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable, Iterable, Sequence

from optobal.experiments.metrics import COP_EDGE_FRACTION
from optobal.experiments.paper003.runs import (
    CONSTRAINT_MASSES_KG,
    LABELS,
    MAP_LABELS,
    MAP_RODS_M,
    SCHEME_LABELS,
    map_masses,
)
from optobal.experiments.scenario import (
    LEVEL_NAMES,
    LEVELS_BY_READING,
    PAPER_BALL_MASS_KG,
    PAPER_CEILING_HEIGHT_M,
    PAPER_RELEASE_HEIGHTS_M,
    PENDULUM_PRESETS,
    PREVIOUS_DEFAULT,
    READINGS,
)
from optobal.runs.units import GRAVITY_M_S2


def median(values: Iterable[float]) -> float:
    """Median of the finite values (NaN when none)."""
    xs = [float(v) for v in values if v is not None and math.isfinite(v)]
    return statistics.median(xs) if xs else math.nan


def majority(flags: Sequence[bool]) -> bool:
    """More than half of `flags` are true (False for none)."""
    return 2 * sum(flags) > len(flags)


def cell(rows: Sequence[dict]) -> dict:
    """One table cell: counts and medians over the runs of one label and level."""
    leaned = [r for r in rows if math.isfinite(r["trigger_s"])]
    return {
        "runs": len(rows),
        "survived": sum(r["outcome"] == "survived" for r in rows),
        "cop": median(r["cop"] for r in rows),
        "com_cm": 100.0 * median(r["com_m"] for r in rows),
        "tilt_rad": median(r["sole_tilt_rad"] for r in rows),
        "leaned": len(leaned),
        "lead_s": median(r["impact_s"] - r["trigger_s"] for r in leaned),
        "lean_reached": sum(bool(r["lean_reached"]) for r in rows),
        "lean_error_cm": 100.0 * median(r["lean_error_m"] for r in leaned),
        "k_min_before": sum(r["k_min_lead_s"] > 0.0 for r in rows),
        "k_min_lead_s": median(r["k_min_lead_s"] for r in rows),
        "first_estimate_s": median(r["first_estimate_s"] for r in rows),
    }


def _select(rows: Iterable[dict], **match) -> list[dict]:
    return [r for r in rows if all(r[k] == v for k, v in match.items())]


def level_table(rows: Sequence[dict]) -> dict[str, dict[str, dict]]:
    """label -> level -> `cell`, over the rows of one section."""
    return {
        label: {lv: cell(_select(rows, label=label, level=lv)) for lv in LEVEL_NAMES}
        for label in LABELS
        if _select(rows, label=label)
    }


def _falls_at_low(table: dict, label: str) -> dict:
    c = table[label]["low"]
    fell = c["runs"] - c["survived"]
    return {"value": fell, "of": c["runs"], "reproduced": 2 * fell > c["runs"]}


def side_by_side(table: dict, rows: Sequence[dict]) -> dict[str, dict]:
    """The paper's statements against section A (paper preset, reading A)."""
    vision = table["vision"]
    counts = [vision[lv]["survived"] for lv in LEVEL_NAMES]
    runs = [vision[lv]["runs"] for lv in LEVEL_NAMES]
    fixed_falls = [r for r in rows if r["label"] in ("fixed-high", "fixed-low")
                   and r["outcome"] == "fell"]
    at_edge = sum(r["cop"] >= COP_EDGE_FRACTION for r in fixed_falls)
    vision_rows = _select(rows, label="vision")
    leaned = [bool(r["lean_reached"]) for r in vision_rows]
    braced = [r["k_min_lead_s"] > 0.0 for r in vision_rows]
    return {
        "fixed_high_falls_at_low": _falls_at_low(table, "fixed-high"),
        "fixed_low_falls_at_low": _falls_at_low(table, "fixed-low"),
        "scheme_survives_all_levels": {
            "counts": counts, "runs": runs, "reproduced": counts == runs and all(runs),
        },
        "cop_at_edge_before_fall": {
            "value": at_edge, "of": len(fixed_falls),
            "reproduced": bool(fixed_falls) and at_edge == len(fixed_falls),
        },
        "lean_and_brace_before_impact": {
            "lean": sum(leaned), "brace": sum(braced), "of": len(vision_rows),
            "reproduced": majority(leaned) and majority(braced),
        },
    }


def _survival(rows: Sequence[dict]) -> dict:
    return {"survived": sum(r["outcome"] == "survived" for r in rows), "runs": len(rows)}


def mass_map(rows: Sequence[dict]) -> dict:
    """label -> rod -> mass -> level -> survived / runs; and where the pattern holds."""
    cells = {
        label: {rod: {mass: {lv: _survival(_select(rows, label=label, rod_m=rod,
                                                   mass_kg=mass, level=lv))
                             for lv in LEVEL_NAMES}
                      for mass in map_masses(label)}
                for rod in MAP_RODS_M}
        for label in MAP_LABELS
    }

    def survives(label: str, rod: float, mass: float, level: str) -> bool:
        c = cells[label][rod][mass][level]
        return 2 * c["survived"] > c["runs"]

    pattern = {
        rod: {mass: (not survives("fixed-high", rod, mass, "low"))
              and all(survives("vision", rod, mass, lv) for lv in LEVEL_NAMES)
              for mass in map_masses("vision")}
        for rod in MAP_RODS_M
    }
    return {"cells": cells, "pattern": pattern}


def constraint(rows: Sequence[dict]) -> dict:
    """The 0.5 kg grid: fixed-high's falls at the low level per mass, and the smallest mass
    at which the majority fell, against the paper preset's mass."""
    falls = {m: sum(r["outcome"] == "fell" for r in _select(rows, mass_kg=m))
             for m in CONSTRAINT_MASSES_KG}
    seeds = max((len(_select(rows, mass_kg=m)) for m in CONSTRAINT_MASSES_KG), default=0)
    chosen = next((m for m in CONSTRAINT_MASSES_KG if 2 * falls[m] > seeds), math.nan)
    return {"falls": falls, "seeds": seeds, "smallest_mass_kg": chosen,
            "preset_mass_kg": PAPER_BALL_MASS_KG, "agrees": chosen == PAPER_BALL_MASS_KG}


def bisection(rows: Sequence[dict], mass_kg: float, rod_m: float) -> dict:
    """Per label the bracket [survived, fell] from the steps' majorities, its impact energy
    m g dh, and the ratios of survivable energy against blind."""
    out: dict[str, dict] = {}
    for label in dict.fromkeys(r["label"] for r in rows):
        lo, hi = 0.0, rod_m
        for step in sorted({r["step"] for r in _select(rows, label=label)}):
            mine = _select(rows, label=label, step=step)
            if majority([r["outcome"] == "survived" for r in mine]):
                lo = max(lo, mine[0]["drop_m"])
            else:
                hi = min(hi, mine[0]["drop_m"])
        out[label] = {"survives_m": lo, "falls_m": hi, "energy_j": mass_kg * GRAVITY_M_S2 * lo}
    blind = out.get("blind", {}).get("survives_m", 0.0)
    ratios = {label: (v["survives_m"] / blind if blind > 0 else math.inf)
              for label, v in out.items() if label != "blind"}
    steps = len({r["step"] for r in rows})
    seeds = len({r["seed"] for r in rows})
    return {"labels": out, "ratio_to_blind": ratios, "steps": steps, "seeds": seeds}


def faults(rows: Sequence[dict]) -> list[dict]:
    """Per (latency, frame-drop rate): survival and the median trigger lead."""
    keys = sorted({(r["latency_s"], r["frame_drop"]) for r in rows})
    return [{"latency_ms": 1000.0 * lat, "frame_drop": fd,
             **cell(_select(rows, latency_s=lat, frame_drop=fd))} for lat, fd in keys]


def _section(rows: Sequence[dict], name: str) -> list[dict]:
    return [r for r in rows if r["section"] == name]


def _fields(rows: Sequence[dict], key: str, value: Callable[[dict], float]) -> dict:
    return {r[key]: value(r) for r in rows}


def summarise(rows: Sequence[dict], meta: dict) -> dict:
    """Everything the document states, from the rows of one reproduction run."""
    paper = PENDULUM_PRESETS["paper"]
    a_rows = _section(rows, "A")
    table_a = level_table(a_rows)
    return {
        "meta": meta,
        "cop_edge_fraction": COP_EDGE_FRACTION,
        "preset": {
            **paper.fields(),
            "ceiling_m": PAPER_CEILING_HEIGHT_M,
            "pivot_height_m": median(r["pivot_height_m"] for r in a_rows),
        },
        "previous_preset": PREVIOUS_DEFAULT,
        "stances": _fields(_select(a_rows, level="low", seed=0), "label", lambda r: r["stance"]),
        "readings": {
            k: {"impact_height_m": h, "drops_m": LEVELS_BY_READING[k]} for k, h in READINGS.items()
        },
        "release_heights_cm": [100.0 * h for h in PAPER_RELEASE_HEIGHTS_M],
        "tables": {
            name: level_table(_section(rows, name)) for name in ("A", "B", "previous")
        },
        "scheme_labels": [x for x in SCHEME_LABELS if x in table_a],
        "side_by_side": side_by_side(table_a, a_rows),
        "map": mass_map(_section(rows, "map")),
        "constraint": constraint(_section(rows, "constraint")),
        "bisection": bisection(_section(rows, "bisection"), paper.ball_mass_kg,
                               paper.rod_length_m),
        "faults": faults(_section(rows, "faults")),
        "fault_drop_m": median(r["drop_m"] for r in _section(rows, "faults")),
    }
