"""quadruped_zmp3d on the shared framework, through the command line: a sweep of both
controllers under the pendulum ball, its paired comparison and its report, parameters
given as text, determinism per seed, and the robot's own ``trot`` command.

Short trots: 2 steps of 0.2 s between the 1 s four-support dwells (2.9 s simulated), the
ball from the left at 1.2 s (mid-swing of step 1).
"""

from __future__ import annotations

import argparse
import json
import math

import pytest

from optobal.cli import main
from optobal.controllers.quadruped_zmp3d.command import add_commands, cmd_trot
from optobal.experiments.store import ResultStore
from optobal.runs.commands import add_robot_handler, shared_command
from optobal.runs.row import is_volatile

ROBOT = "quadruped_zmp3d"
CONTROLLERS = ("zmp3d", "zmp-ground")
GRID = ["--param", "terrain=flat", "--param", "n_steps=2", "--param", "step_time_s=0.2",
        "--param", "disturbance=ball", "--param", "onset_s=1.2", "--azimuth", "90"]  # fmt: skip


def _sweep(out, *extra: str) -> int:
    return main(["sweep", "--robot", ROBOT, "--controllers", ",".join(CONTROLLERS),
                 "--workers", "2", "--out", str(out), *GRID, *extra])  # fmt: skip


def _deterministic(row: dict) -> dict:
    return {
        k: ("NaN" if isinstance(v, float) and math.isnan(v) else v)
        for k, v in row.items()
        if not is_volatile(k)
    }


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    """Two drop heights x 2 seeds, then seeds 2-4 at the lower height (so that height has
    the 5 runs the maximum-survivable-height verdict needs): 14 runs."""
    out = tmp_path_factory.mktemp("zmp3d") / "sweep"
    assert _sweep(out, "--drop-heights", "0.05,0.13", "--repeats", "2") == 0
    assert _sweep(out, "--drop-heights", "0.05", "--first-seed", "2", "--repeats", "3") == 0
    return out


def test_the_sweep_runs_every_scenario_without_an_error(store):
    rows = ResultStore(store).rows()
    assert len(rows) == 14
    assert {r["outcome"] for r in rows} <= {"survived", "fell"}
    assert {r["controller"] for r in rows} == set(CONTROLLERS)
    for r in rows:
        # the text parameters arrived typed
        assert r["scenario.n_steps"] == 2 and r["scenario.onset_s"] == 1.2
        assert r["scenario.azimuth_deg"] == 90.0 and r["scenario.disturbance"] == "ball"
        assert r["metric.ball_hit_base"] == 1.0
        assert math.isfinite(r["metric.peak_tumbling_moment_nm"])
    assert {r["scenario.drop_height_m"] for r in rows} == {0.05, 0.13}


def test_compare_pairs_every_run(store, capsys):
    assert main(["compare", str(store), "--a", "zmp3d", "--b", "zmp-ground"]) == 0
    text = (store / "compare-zmp3d-vs-zmp-ground" / "compare.md").read_text()
    assert "7 pairs on identical scenarios and seeds (controller aside)" in text
    assert "Left out: 0 pairs with an `error` run, 0 runs of zmp3d and 0 of zmp-ground" in text


def test_the_report_has_survival_and_maximum_drop_height_with_data(store, capsys):
    assert main(["report", str(store)]) == 0
    text = (store / "report" / "report.md").read_text()
    assert f"## Robot `{ROBOT}`" in text
    assert "![survival vs impact energy]" in text
    assert "### Maximum survivable drop height" in text and "No drop heights" not in text
    assert "![maximum survivable drop height]" in text
    assert "no data for this figure" not in text
    for png in ("survival-vs-energy", "max-drop-height", "peak_tumbling_moment_nm"):
        assert (store / "report" / f"{ROBOT}-{png}.png").is_file(), png


def test_the_same_seed_gives_the_same_row(store, tmp_path):
    again = tmp_path / "again"
    assert main(["sweep", "--robot", ROBOT, "--controllers", "zmp-ground", "--workers", "1",
                 "--out", str(again), *GRID, "--drop-heights", "0.13"]) == 0  # fmt: skip
    (row,) = ResultStore(again).rows()
    first = {r["scenario_hash"]: r for r in ResultStore(store).rows()}[row["scenario_hash"]]
    assert _deterministic(row) == _deterministic(first)


def test_a_float_parameter_given_as_text_reaches_the_run(tmp_path):
    out = tmp_path / "feedback"
    argv = ["sweep", "--robot", ROBOT, "--controllers", "zmp3d", "--workers", "1",
            "--out", str(out), "--param", "terrain=flat", "--param", "n_steps=2",
            "--param", "step_time_s=0.2", "--param", "body_feedback_gain=0.5"]  # fmt: skip
    assert main(argv) == 0
    (row,) = ResultStore(out).rows()
    assert row["scenario.body_feedback_gain"] == 0.5 and row["outcome"] == "survived"


def test_the_trot_command_writes_result_json_and_refuses_to_overwrite_it(tmp_path, capsys):
    out = tmp_path / "trot"
    argv = ["trot", "--robot", ROBOT, "--terrain", "flat", "--steps", "2", "--controller",
            "zmp-ground", "--disturbance", "push", "--azimuth", "-90", "--onset", "1.2",
            "--push-impulse", "0.5", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert printed.startswith(f"{ROBOT} zmp-ground: ") and "peak tumbling moment" in printed
    summary = json.loads((out / "result.json").read_text())
    assert summary["controller"] == "zmp-ground" and summary["robot"] == ROBOT
    assert summary["scenario"]["push_impulse_n_s"] == 0.5
    assert summary["scenario"]["n_steps"] == 2 and (out / "trot.png").is_file()
    assert main(argv) == 2  # result.json is there: refused
    assert "--force" in capsys.readouterr().err
    assert main([*argv, "--force", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["scenario_hash"] == summary["scenario_hash"]


def test_the_trot_command_names_a_bad_option_and_leaves_no_folder(tmp_path, capsys):
    out = tmp_path / "bad"
    base = ["trot", "--robot", ROBOT, "--steps", "2", "--out", str(out)]
    assert main([*base, "--controller", "zmp2d"]) == 2
    assert "controller" in capsys.readouterr().err
    assert main([*base, "--terrain", "flat", "--duration", "3"]) == 2
    assert "--steps" in capsys.readouterr().err
    assert not out.exists()


def test_the_trot_command_shares_its_parser_with_another_robot(tmp_path):
    # As after issue 15: another robot registers `trot` first through shared_command.
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    other = shared_command(sub, "trot", "a trot")
    other.add_argument_group("--robot other").add_argument("--speed", type=float)
    add_robot_handler(other, "other", lambda args: 7)
    add_commands(sub)
    args = parser.parse_args(["trot", "--robot", "other", "--speed", "0.3"])
    assert args.func(args) == 7
    args = parser.parse_args(["trot", "--robot", ROBOT, "--terrain", "profile", "--steps", "3",
                              "--reduction", "roll_adjustment", "--body-feedback", "0.5",
                              "--out", str(tmp_path / "x")])  # fmt: skip
    assert args._handlers[ROBOT] is cmd_trot
    assert (args.terrain, args.steps, args.reduction, args.body_feedback) == (
        "profile", 3, "roll_adjustment", 0.5
    )
