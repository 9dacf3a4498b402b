"""Fixed-gain baselines under pendulum impacts, determinism, and the impact CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from optobal.cli import main
from optobal.experiments.runner import run_impact
from optobal.experiments.scenario import PENDULUM_PRESETS, PREVIOUS_DEFAULT, Scenario
from optobal.runs.outcome import Outcome

# The first three pin optobal's first default scenario (rod 1 m, 6 kg, standing centred);
# the paper preset's pattern is tested in tests/experiments/test_paper003_scenario.py.


def test_fixed_low_falls_under_the_high_impact_of_the_6_kg_ball_standing_centred():
    result = run_impact(Scenario.at_level("fixed-low", "high", **PREVIOUS_DEFAULT))
    assert result.verdict.outcome is Outcome.FELL
    assert result.metrics.impact_speed_mps == pytest.approx(2.03, abs=0.03)


def test_fixed_high_standing_centred_falls_under_the_high_impact_with_a_9_kg_ball():
    # With the default 6 kg ball fixed-high survives the high level by a hair: the impulse
    # (~13.2 N s) equals what a rigid robot standing centred can absorb (M omega d =
    # 31.2 * 4.26 * 0.10 = 13.3 N s, heel 0.10 m behind the CoM). See README.
    result = run_impact(
        Scenario.at_level("fixed-high", "high", **{**PREVIOUS_DEFAULT, "ball_mass_kg": 9.0})
    )
    assert result.verdict.outcome is Outcome.FELL


def test_both_fixed_gain_controllers_standing_centred_survive_the_dysturbance_ball_at_low():
    dysturbance = {**PENDULUM_PRESETS["dysturbance"].fields(), "stance": "centred"}
    for controller in ("fixed-high", "fixed-low"):
        result = run_impact(Scenario.at_level(controller, "low", **dysturbance))
        assert result.verdict.outcome is Outcome.SURVIVED, controller
        assert 0.0 < result.metrics.peak_cop_excursion < 1.0


def test_same_scenario_and_seed_give_the_identical_run_and_another_seed_differs():
    a = run_impact(Scenario.at_level("fixed-low", "moderate", seed=3, duration_s=1.6))
    b = run_impact(Scenario.at_level("fixed-low", "moderate", seed=3, duration_s=1.6))
    c = run_impact(Scenario.at_level("fixed-low", "moderate", seed=4, duration_s=1.6))
    np.testing.assert_array_equal(a.trace.cop, b.trace.cop)
    np.testing.assert_array_equal(a.trace.com, b.trace.com)
    np.testing.assert_equal(a.metrics.to_dict(), b.metrics.to_dict())
    assert a.release_time_s != c.release_time_s


def test_impact_cli_prints_the_summary_block_and_writes_json_and_png(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(
        [
            "impact",
            "--controller",
            "fixed-high",
            "--level",
            "low",
            "--duration",
            "1.3",
            "--out",
            str(out),
        ]
    )
    assert code == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[0].startswith("fixed-high low: ")
    assert any("peak CoP" in x for x in lines) and any("impact speed" in x for x in lines)
    data = json.loads((out / "result.json").read_text())
    assert data["outcome"] in ("survived", "fell")
    assert data["scenario"]["controller"] == "fixed-high"
    png = (out / "cop.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["--controller", "nope"], "invalid choice"),
        (["--level", "extreme"], "invalid choice"),
        (["--ball-mass", "0"], "--ball-mass must be > 0"),
        (["--ball-mass", "-2"], "--ball-mass must be > 0"),
        (["--ball-radius", "0"], "--ball-radius must be > 0"),
        (["--rod-length", "-1"], "--rod-length must be > 0"),
        (["--drop-height", "0"], "--drop-height must be > 0"),
        (["--drop-height", "2.5"], "drop_height_m=2.5"),
        (["--rod-length", "1", "--drop-height", "1.5"], "drop_height_m=1.5"),
        (["--level", "low", "--drop-height", "0.1"], "not allowed with argument"),
        (["--ball-radius", "2.2"], "ball_radius_m=2.2"),
        (["--stance", "tiptoe"], "invalid choice"),
        (["--preset", "nope"], "invalid choice"),
        (["--reading", "C"], "invalid choice"),
    ],
)
def test_bad_impact_input_exits_nonzero_names_the_parameter_and_writes_nothing(
    tmp_path, capsys, argv, needle
):
    out = tmp_path / "never"
    try:
        code = main(["impact", *argv, "--out", str(out)])
    except SystemExit as exc:  # argparse errors
        code = exc.code
    assert code != 0
    assert needle in capsys.readouterr().err
    assert not out.exists()


def test_existing_results_are_not_overwritten_without_force(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    (out / "result.json").write_text('{"keep": true}')
    code = main(["impact", "--level", "low", "--duration", "1.0", "--out", str(out)])
    assert code == 2
    assert "--force" in capsys.readouterr().err
    assert json.loads((out / "result.json").read_text()) == {"keep": True}
    assert (
        main(["impact", "--level", "low", "--duration", "1.0", "--out", str(out), "--force"]) == 0
    )
    assert "outcome" in json.loads((out / "result.json").read_text())


@pytest.mark.parametrize("content", [None, "<mujoco><worldbody><body></mujoco>", "<mujoco/>"])
def test_an_unreadable_or_invalid_scene_file_is_refused_before_any_output(
    tmp_path, capsys, content
):
    scene = tmp_path / "scene.xml"
    if content is not None:
        scene.write_text(content)
    out = tmp_path / "run"
    code = main(["impact", "--level", "low", "--scene", str(scene), "--out", str(out)])
    assert code == 2
    err = capsys.readouterr().err
    assert str(scene) in err
    assert not out.exists()
