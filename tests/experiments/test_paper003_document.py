"""The paper-003 results document states only numbers that come from the results.

Two checks: the template's literal text holds no number except references to the paper
(section, figure, equation numbers), and every number in a rendered document is a value
of the summary it was rendered from (formatted as the template formats). The checker is
itself shown to fail on a hand-typed number.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import document_checks
import numpy as np
import pytest
from document_checks import literal_text

from optobal.experiments.paper003 import document
from optobal.experiments.paper003.runs import (
    CONSTRAINT_MASSES_KG,
    LABELS,
    MAP_LABELS,
    MAP_RODS_M,
    map_masses,
)
from optobal.experiments.paper003.summary import summarise
from optobal.experiments.scenario import LEVEL_NAMES, LEVELS_BY_READING

#: References to the paper and the figure folder: the only digits literal text may hold.
REFERENCE = re.compile(
    r"(?i:paper) ?003|Fig\. [\d\-, ;]+|sec\. [IVX]+(?:-[A-Z])?|eq\. [\d\-, ]+|k_P,min"
)


def test_the_template_types_in_no_number_of_its_own():
    for text in literal_text(Path(document.__file__)):
        assert not re.search(r"\d", REFERENCE.sub("", text)), text


def _row(rng, section: str, label: str, **fields) -> dict:
    survived = bool(rng.random() < 0.5)
    scheme = label.startswith("vision") or label == "oracle"
    return {
        "section": section, "label": label, "reading": "A", "level": None, "drop_m": 0.1,
        "seed": 0, "mass_kg": 10.0, "rod_m": 2.0, "stance": "zero", "latency_s": 0.04,
        "frame_drop": 0.0, "pivot_height_m": float(rng.uniform(2.5, 2.6)),
        "outcome": "survived" if survived else "fell", "cop": float(rng.uniform(0.3, 1.1)),
        "com_m": float(rng.uniform(0.01, 0.3)), "sole_tilt_rad": float(rng.uniform(0, 0.4)),
        "impact_s": float(rng.uniform(1.1, 1.3)), "wall_s": 1.0,
        "first_estimate_s": float(rng.uniform(0, 0.3)) if label.startswith("vision") else math.nan,
        "trigger_s": float(rng.uniform(0.5, 0.9)) if scheme else math.nan,
        "lean_reached": bool(rng.random() < 0.5) if scheme else None,
        "lean_error_m": float(rng.uniform(0, 0.05)) if scheme else math.nan,
        "k_min_lead_s": float(rng.uniform(-0.2, 0.3)) if scheme else math.nan,
        **fields,
    }


def synthetic_rows(seed: int = 0) -> list[dict]:
    rng = np.random.default_rng(seed)
    rows = []
    for section, reading in (("A", "A"), ("B", "B"), ("previous", "A")):
        for label in LABELS:
            for level in LEVEL_NAMES:
                rows += [_row(rng, section, label, level=level, reading=reading, seed=s,
                              drop_m=LEVELS_BY_READING[reading][level]) for s in range(3)]
    for label in MAP_LABELS:
        for rod in MAP_RODS_M:
            for mass in map_masses(label):
                rows += [_row(rng, "map", label, level=lv, rod_m=rod, mass_kg=mass)
                         for lv in LEVEL_NAMES]
    rows += [_row(rng, "constraint", "fixed-high", level="low", mass_kg=m, seed=s)
             for m in CONSTRAINT_MASSES_KG for s in range(3)]
    for step in range(3):
        rows += [{**_row(rng, "bisection", label, seed=100 + s, drop_m=0.1 + 0.05 * step),
                  "step": step} for label in ("vision", "oracle", "blind") for s in range(3)]
    rows += [_row(rng, "faults", "vision", latency_s=lat, frame_drop=fd)
             for lat in (0.0, 0.1) for fd in (0.0, 0.4)]
    return rows


META = {"command": "python scripts/reproduce_paper003.py --seeds 3", "date": "2031-07-19",
        "machine": "x86_64", "cores": 2, "minutes": 17.25}


def stray_numbers(doc: str, summary: dict) -> list[str]:
    return document_checks.stray_numbers(doc, summary, REFERENCE)


def test_every_number_in_the_document_is_a_value_of_the_results():
    summary = summarise(synthetic_rows(), META)
    doc = document.render(summary)
    assert stray_numbers(doc, summary) == []
    assert "2031-07-19" in doc and "17 min" in doc


def test_the_check_fails_on_a_number_typed_into_the_document():
    summary = summarise(synthetic_rows(), META)
    doc = document.render(summary) + "\nThe high level delivers ~987.654 N s.\n"
    assert stray_numbers(doc, summary) == ["987.654"]


def test_the_document_follows_the_results_it_is_given():
    rows = synthetic_rows()
    before = document.render(summarise(rows, META))
    for r in rows:
        if r["section"] == "A" and r["label"] == "fixed-high" and r["level"] == "low":
            r["outcome"] = "survived"
    summary = summarise(rows, META)
    after = document.render(summary)
    assert before != after
    assert summary["side_by_side"]["fixed_high_falls_at_low"] == {
        "value": 0, "of": 3, "reproduced": False}
    assert "fell 0/3 | not reproduced" in after


@pytest.mark.parametrize("outcome, reproduced", [("survived", True), ("fell", False)])
def test_the_scheme_row_is_reproduced_only_when_every_run_survived(outcome, reproduced):
    rows = synthetic_rows()
    for r in rows:
        if r["section"] == "A" and r["label"] == "vision":
            r["outcome"] = "survived"
    rows[[i for i, r in enumerate(rows) if r["section"] == "A"
          and r["label"] == "vision"][0]]["outcome"] = outcome
    verdict = summarise(rows, META)["side_by_side"]["scheme_survives_all_levels"]
    assert verdict["reproduced"] is reproduced
