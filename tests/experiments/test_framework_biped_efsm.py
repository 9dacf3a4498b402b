"""The E-FSM biped (paper 001) on the shared framework, through the command line: a sweep
of both controllers over two ball drop heights, its comparison and report, parameters
given as text, deterministic rows, and the robot's own ``walk`` command."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from optobal.cli import main
from optobal.controllers.biped_efsm.job import JOB
from optobal.experiments.jobs import execute
from optobal.experiments.report import load_rows
from optobal.runs.row import is_volatile

A, B = "efsm-oswbc", "efsm-oswbc-no-epsilon"
#: Walking in place (two steps) with the ball released at once, each run 0.6 s of
#: simulated time: the impact (a quarter swing of the 1 m rod, ~0.5 s) happens in it.
GRID = ["--robot", "biped_efsm", "--controllers", f"{A},{B}", "--workers", "2",
        "--duration", "0.6", "--param", "task=in_place", "--param", "steps=2",
        "--param", "disturbance=ball", "--param", "onset_s=0.0"]  # fmt: skip


@pytest.fixture(scope="module")
def store(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """2 controllers x 2 drop heights x 2 seeds, then seeds 2-4 at the lower height so
    that it has the 5 runs per controller the maximum-drop-height majority needs."""
    out = tmp_path_factory.mktemp("efsm") / "store"
    assert main(["sweep", *GRID, "--drop-heights", "0.05,0.13", "--repeats", "2",
                 "--out", str(out)]) == 0  # fmt: skip
    assert main(["sweep", *GRID, "--drop-heights", "0.05", "--first-seed", "2",
                 "--repeats", "3", "--out", str(out)]) == 0  # fmt: skip
    return out


def test_the_sweep_finishes_every_run_without_an_error(store: Path) -> None:
    rows = load_rows(store)
    assert len(rows) == 2 * 2 * 2 + 2 * 3
    assert not [r for r in rows if r["outcome"] == "error"], [r["reason"] for r in rows]
    assert {r["controller"] for r in rows} == {A, B}
    # the parameters given as text arrived typed: an int and floats
    assert {r["scenario.steps"] for r in rows} == {2}
    assert all(isinstance(r["scenario.steps"], int) for r in rows)
    assert {r["scenario.onset_s"] for r in rows} == {0.0}
    assert {r["scenario.drop_height_m"] for r in rows} == {0.05, 0.13}
    assert {r["scenario.ball_mass_kg"] for r in rows} == {17.2}
    assert all(math.isfinite(r[f"metric.{JOB.headline_metric}"]) for r in rows)
    assert all(r["metric.ball_force_max_n"] > 0.0 for r in rows)  # the ball did hit


def test_compare_pairs_every_run(store: Path) -> None:
    assert main(["compare", str(store), "--a", A, "--b", B]) == 0
    text = (store / f"compare-{A}-vs-{B}" / "compare.md").read_text()
    assert "7 pairs on identical scenarios and seeds (controller aside)" in text
    assert f"Left out: 0 pairs with an `error` run, 0 runs of {A} and 0 of {B}" in text


def test_report_has_survival_vs_energy_and_max_drop_height_with_data(store: Path) -> None:
    out = store.parent / "report"
    assert main(["report", str(store), "--out", str(out)]) == 0
    text = (out / "report.md").read_text()
    assert "## Robot `biped_efsm`" in text
    assert "### Maximum survivable drop height (majority of 5)" in text
    for name in ("survival vs impact energy", "maximum survivable drop height"):
        assert f"- {name}: no data for this figure" not in text
        assert f"![{name}](" in text
    assert (out / "biped_efsm-survival-vs-energy.png").is_file()
    assert (out / "biped_efsm-max-drop-height.png").is_file()


def test_the_same_seed_gives_the_same_row() -> None:
    scenario = JOB.scenario({"task": "in_place", "steps": "1", "duration_s": "0.15"})
    a, b = execute(JOB.run, scenario), execute(JOB.run, scenario)
    assert a["outcome"] == "survived", a["reason"]
    fixed = [k for k in a if not is_volatile(k)]
    assert "metric.wbc_wall_ms_per_step" not in fixed
    assert {k: a[k] for k in fixed} == {k: b[k] for k in fixed}
    other = execute(JOB.run, {**scenario, "seed": 1})
    assert other["metric.com_final_x_m"] != a["metric.com_final_x_m"]


def test_walk_writes_result_json_and_refuses_to_overwrite_it_without_force(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    out = tmp_path / "walk"
    args = ["walk", "--task", "stand", "--duration", "0.05", "--out", str(out)]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert printed.startswith("biped_efsm efsm-oswbc: survived") and str(out) in printed
    summary = json.loads((out / "result.json").read_text())
    assert summary["scenario"]["task"] == "stand" and summary["robot"] == "biped_efsm"
    before = (out / "result.json").read_text()
    assert main(args) == 2  # an existing result.json needs --force
    assert "--force" in capsys.readouterr().err
    assert (out / "result.json").read_text() == before
    assert main([*args, "--force", "--json", "--controller", B, "--seed", "3"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["controller"] == B and printed["scenario"]["seed"] == 3
    assert json.loads((out / "result.json").read_text())["controller"] == B


def test_walk_checks_its_output_before_running(tmp_path: Path, capsys) -> None:
    a_file = tmp_path / "file.json"
    a_file.write_text("{}")
    assert main(["walk", "--task", "stand", "--duration", "0.05", "--out", str(a_file)]) == 2
    assert "not a directory" in capsys.readouterr().err
    assert main(["walk", "--controller", "mpc", "--out", str(tmp_path / "x")]) == 2
    assert not (tmp_path / "x").exists()
