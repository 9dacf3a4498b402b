"""The cross-robot document: bisection on the stored rows, and only numbers of its summary.

Synthetic rows (no simulation): each role of the humanoid survives exactly below a known
severity, so the bisection must bracket it, and the document must show what the summary
holds and nothing typed in.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
from document_checks import literal_text, stray_numbers

from optobal.errors import ConfigError
from optobal.experiments.cross_robot import document
from optobal.experiments.cross_robot.runs import (
    ROLES,
    bisect,
    level_scenarios,
    severity_of,
)
from optobal.experiments.cross_robot.summary import level_cells, summarise
from optobal.runs import row as row_module
from optobal.runs.identity import scenario_hash

#: Where each role of the synthetic humanoid stops surviving (severity).
THRESHOLD = {"blind": 0.16, "vision": 0.30, "baseline": 0.05}  # between, above, below the levels
ROLE_OF = {"blind": "blind", "vision": "vision", "fixed-high": "baseline"}
REFERENCE = re.compile(r"(?i:paper) ?003|Fig\. [\d\-, ;]+|eq\. [\d\-, ]+")
META = {"command": "python scripts/reproduce_cross_robot.py", "date": "2031-07-19",
        "machine": "x86_64, 2 cores", "minutes": 41.0}  # fmt: skip


def _row(scenario: dict) -> dict:
    role = ROLE_OF[scenario["controller"]]
    flat = {"robot": scenario["robot"], "scenario.ball_mass_kg": scenario["ball_mass_kg"],
            "scenario.drop_height_m": scenario["drop_height_m"]}  # fmt: skip
    s = severity_of(flat)
    survived = s < THRESHOLD[role]
    summary = {
        "outcome": "survived" if survived else "fell",
        "reason": "synthetic",
        "metrics": {
            "impact_time_s": 1.2,
            "trigger_time_s": 0.9 + scenario["seed"] / 100 if role == "vision" else math.nan,
        },
    }
    return row_module.stamp(row_module.flatten_summary(summary, scenario))


class Store:
    """Rows made on demand for the scenarios asked for (the sweep's stand-in)."""

    def __init__(self) -> None:
        self.rows: dict[str, dict] = {}

    def execute(self, scenarios: list[dict]) -> list[dict]:
        for s in scenarios:
            self.rows.setdefault(scenario_hash(s), _row(s))
        return [self.rows[scenario_hash(s)] for s in scenarios]


@pytest.fixture(scope="module")
def store_and_summary():
    store = Store()
    seeds, steps = 3, 4
    store.execute(level_scenarios(["coman"], seeds))
    _, brackets = level_cells("coman", store.rows, seeds)
    bisect(brackets, steps, seeds, store.execute)
    return store, summarise(list(store.rows.values()), ["coman"], seeds, steps)


def test_the_bisection_brackets_each_roles_true_limit(store_and_summary):
    _, summary = store_and_summary
    coman = summary["robots"]["coman"]
    for role in ROLES:
        low, high = coman["brackets"][role]
        assert low <= THRESHOLD[role] <= high, role
        assert coman["largest"][role] == low
    assert coman["ratio"] == pytest.approx(coman["largest"]["vision"] / coman["largest"]["blind"])


def test_survival_at_the_levels_follows_the_rows(store_and_summary):
    _, summary = store_and_summary
    for role, cells in summary["robots"]["coman"]["levels"].items():
        for name, cell in cells.items():
            expected = summary["levels"][name] < THRESHOLD[role]
            assert cell["survived"] == (cell["runs"] if expected else 0), (role, name)


def test_the_template_types_in_no_number_of_its_own():
    for text in literal_text(Path(document.__file__)):
        assert not re.search(r"\d", REFERENCE.sub("", text)), text


def test_every_number_in_the_document_is_a_value_of_the_summary(store_and_summary):
    _, summary = store_and_summary
    doc = document.render(summary, META)
    assert stray_numbers(doc, {**summary, "meta": META}, REFERENCE) == []
    assert stray_numbers(doc + "\nvision wins 12.345 times\n", summary, REFERENCE) != []


def test_a_store_without_a_protocol_run_is_refused_with_the_command_to_complete_it(
    store_and_summary,
):
    store, _ = store_and_summary
    rows = list(store.rows.values())[1:]
    with pytest.raises(ConfigError, match="reproduce_cross_robot.py"):
        summarise(rows, ["coman"], 3, 4)
