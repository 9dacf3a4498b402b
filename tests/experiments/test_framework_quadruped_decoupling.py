"""The paper-000 quadruped through the shared framework's command line: sweep, compare,
report, parameters given as text, determinism, and its own ``trot`` command.

Runs are tiny (0.3-0.4 s of trot, a ball 0.15 s in): seconds of simulated time in all.
"""

from __future__ import annotations

import json
import math

import pytest

from optobal.cli import main
from optobal.experiments.store import ResultStore
from optobal.runs.row import is_volatile

ROBOT = "quadruped_decoupling"
A, B = "decoupling-ric", "decoupling"
#: A ball from the left at 0.15 s of a 0.4 s trot, two drop heights x 5 seeds (the
#: report's maximum survivable height needs 5 runs per height: majority of 5).
SWEEP = [
    "sweep", "--robot", ROBOT, "--controllers", f"{A},{B}", "--drop-heights", "0.05,0.13",
    "--repeats", "5", "--workers", "2", "--duration", "0.4",
    "--param", "disturbance=ball", "--param", "azimuth_deg=90", "--param", "onset_s=0.15",
]  # fmt: skip


def _rows(store) -> list[dict]:
    return ResultStore(store).rows()


def _deterministic(row: dict) -> dict:
    return {
        k: ("NaN" if isinstance(v, float) and math.isnan(v) else v)
        for k, v in row.items()
        if not is_volatile(k)
    }


@pytest.fixture(scope="module")
def ball_store(tmp_path_factory):
    store = tmp_path_factory.mktemp("qd") / "store"
    assert main([*SWEEP, "--out", str(store)]) == 0
    return store


def test_a_ball_sweep_of_both_controllers_finishes_without_errors(ball_store):
    rows = _rows(ball_store)
    assert len(rows) == 2 * 2 * 5
    assert {r["outcome"] for r in rows} <= {"survived", "fell"}, [r["reason"] for r in rows]
    assert {r["controller"] for r in rows} == {A, B}
    assert {r["scenario.drop_height_m"] for r in rows} == {0.05, 0.13}
    assert all(r["scenario.disturbance"] == "ball" and r["scenario.azimuth_deg"] == 90.0
               for r in rows)  # fmt: skip
    assert all(math.isfinite(r["metric.peak_tilt_after_disturbance_rad"]) for r in rows)


def test_compare_pairs_every_run(ball_store):
    assert main(["compare", str(ball_store), "--a", A, "--b", B]) == 0
    text = (ball_store / f"compare-{A}-vs-{B}" / "compare.md").read_text()
    assert "10 pairs on identical scenarios and seeds" in text
    assert f"0 pairs with an `error` run, 0 runs of {A} and 0 of {B} without a partner" in text


def test_report_has_survival_vs_energy_and_maximum_drop_height_with_data(ball_store):
    assert main(["report", str(ball_store)]) == 0
    text = (ball_store / "report" / "report.md").read_text()
    assert f"## Robot `{ROBOT}`" in text
    assert "no data for this figure" not in text
    assert "-survival-vs-energy.png" in text and "-max-drop-height.png" in text
    assert "### Maximum survivable drop height (majority of 5)" in text
    assert "n<5" not in text  # every height decided
    for name in ("survival-vs-energy", "max-drop-height"):
        assert (ball_store / "report" / f"{ROBOT}-{name}.png").stat().st_size > 1000


def test_text_parameters_are_coerced_and_the_same_seed_gives_the_same_row(tmp_path):
    sweep = ["sweep", "--robot", ROBOT, "--controllers", A, "--workers", "1",
             "--duration", "0.3", "--param", "seed=2", "--param", "speed_m_s=0.3",
             "--param", "disturbance=push", "--param", "onset_s=0.1",
             "--param", "push_impulse_n_s=4"]  # fmt: skip
    rows = []
    for name in ("one", "two"):
        assert main([*sweep, "--out", str(tmp_path / name)]) == 0
        (row,) = _rows(tmp_path / name)
        rows.append(row)
    row = rows[0]
    assert row["outcome"] != "error", row["reason"]
    assert row["scenario.seed"] == 2 and isinstance(row["scenario.seed"], int)
    assert row["scenario.speed_m_s"] == 0.3 and row["scenario.push_impulse_n_s"] == 4.0
    assert _deterministic(rows[0]) == _deterministic(rows[1])


def test_the_trot_command_writes_result_json_and_needs_force_to_overwrite(tmp_path, capsys):
    out = tmp_path / "trot"
    argv = ["trot", "--duration", "0.3", "--controller", B, "--speed", "0.4", "--out", str(out)]
    assert main(argv) == 0
    summary = json.loads((out / "result.json").read_text())
    assert summary["robot"] == ROBOT and summary["controller"] == B
    assert summary["scenario"]["speed_m_s"] == 0.4 and summary["scenario"]["duration_s"] == 0.3
    assert (out / "states.png").is_file() and (out / "forces.png").is_file()
    assert f"{ROBOT} {B}: survived" in capsys.readouterr().out
    assert main(argv) == 2  # result.json is there: refused
    assert "--force" in capsys.readouterr().err
    assert main([*argv, "--force", "--json", "--robot", ROBOT]) == 0
    assert json.loads(capsys.readouterr().out)["scenario"]["controller"] == B


def test_the_trot_command_refuses_a_bad_value_and_leaves_no_folder(tmp_path, capsys):
    out = tmp_path / "bad"
    assert main(["trot", "--duration", "0.3", "--controller", "nope", "--out", str(out)]) == 2
    assert "controller" in capsys.readouterr().err and not out.exists()
