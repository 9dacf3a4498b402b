"""Report and compare on a small hand-made store (synthetic rows, no simulation)."""

from __future__ import annotations

from pathlib import Path

import pytest

from optobal.cli import main
from optobal.errors import ConfigError
from optobal.experiments.compare import pair_runs, sign_test, write_comparison
from optobal.experiments.report import (
    max_survivable_drop_height,
    wilson_interval,
    write_report,
)
from optobal.experiments.store import ResultStore
from optobal.runs import row as row_module

LEVELS = {"low": 0.05, "moderate": 0.13, "high": 0.21}
PNG = b"\x89PNG\r\n\x1a\n"


def _row(controller, level, seed, outcome, cop=0.5, robot="coman", **extra):
    scenario = {
        "robot": robot,
        "controller": controller,
        "seed": seed,
        "ball_mass_kg": 6.0,
        "azimuth_deg": 0.0,
        **extra,
    }
    if level is not None:
        scenario.update(level=level, drop_height_m=LEVELS[level])
    if outcome == "error":
        row = row_module.error_row(scenario, RuntimeError("solver blew up"), 0.1)
    else:
        summary = {
            "outcome": outcome,
            "reason": "synthetic",
            "metrics": {"peak_cop_excursion": cop, "settling_time_s": 0.4 + seed / 10},
        }
        row = row_module.flatten_summary(summary, scenario)
    return row_module.stamp(row)


def _rows() -> list[dict]:
    """vision survives low and moderate, 3 of 5 at high; blind survives low, 2 of 5 at
    moderate, none at high; seed 5 at high: vision errored, blind fell."""
    rows = []
    for i, level in enumerate(LEVELS):
        for seed in range(5):
            v = level != "high" or seed < 3
            b = level == "low" or (level == "moderate" and seed < 2)
            cop = 0.3 + 0.1 * i + 0.01 * seed
            rows.append(_row("vision", level, seed, "survived" if v else "fell", cop))
            rows.append(_row("blind", level, seed, "survived" if b else "fell", cop + 0.2))
    rows.append(_row("vision", "high", 5, "error"))
    rows.append(_row("blind", "high", 5, "fell", 1.2))
    rows.append(_row("trot", None, 0, "survived", robot="quad", push_n=50.0))
    rows.append(_row("trot", None, 1, "fell", robot="quad", push_n=50.0))
    return rows


@pytest.fixture
def store_dir(tmp_path) -> Path:
    store = ResultStore.create(tmp_path / "store")
    with store.writing():
        for row in _rows():
            store.append(row)
    return store.root


def test_the_report_counts_survivals_per_controller_and_level_and_groups_by_robot(store_dir):
    path = write_report(store_dir)
    text = path.read_text()
    assert path == store_dir / "report" / "report.md"
    header = "| controller | low (0.05 m) | moderate (0.13 m) | high (0.21 m) | all |"
    assert header in text
    assert "| vision | 5/5 | 5/5 | 3/5 (+1 error) | 13/15 (+1 error) |" in text
    assert "| blind | 5/5 | 2/5 | 0/6 | 7/16 |" in text
    assert "| vision | 13 | 2 | 0 | 1 | 16 |" in text  # survived fell diverged error total
    assert "## Robot `coman`" in text and "## Robot `quad`" in text
    assert "| controller | all |\n|---|---|\n| trot | 1/2 |" in text  # no levels: one column
    assert "`RuntimeError: solver blew up`" in text
    # median [q1, q3] of the CoP excursion of vision at the low level: 0.30 .. 0.34
    assert "| vision | low (0.05 m) | 5 | 0.32 [0.31, 0.33] |" in text
    for name in (
        "coman-survival-vs-energy.png",
        "coman-peak_cop_excursion.png",
        "coman-max-drop-height.png",
    ):
        assert f"]({name})" in text
        assert (path.parent / name).read_bytes()[:8] == PNG
    assert "no data for this figure" in text  # the quadruped has no impact energy


def test_the_majority_of_5_rule_gives_the_maximum_survivable_drop_height(store_dir):
    rows = ResultStore(store_dir).rows()
    coman = [r for r in rows if r["robot"] == "coman"]
    results = {r.controller: r for r in max_survivable_drop_height(coman, [])}
    assert results["vision"].max_survivable_m == 0.21  # 3 of 5 at high is a majority
    assert results["blind"].max_survivable_m == 0.05  # 2 of 5 at moderate is not
    assert dict(results["blind"].verdicts) == {0.05: "survived", 0.13: "fell", 0.21: "fell"}
    few = [r for r in coman if not (r["controller"] == "vision" and r["scenario.seed"] == 4)]
    short = {r.controller: r for r in max_survivable_drop_height(few, [])}["vision"]
    assert short.max_survivable_m is None and "need 5" in short.note


def test_compare_pairs_identical_scenarios_and_counts_wins_losses_and_the_sign_test(store_dir):
    rows = ResultStore(store_dir).rows()
    cmp = pair_runs(rows, "vision", "blind")
    assert len(cmp.pairs) == 15 and cmp.with_error == 1
    assert (cmp.wins, cmp.ties, cmp.losses) == (6, 9, 0)
    assert cmp.p_value == pytest.approx(2 / 2**6)
    for ra, rb in cmp.pairs:
        assert ra["scenario.seed"] == rb["scenario.seed"]
        assert ra["scenario.drop_height_m"] == rb["scenario.drop_height_m"]
    path = write_comparison(store_dir, "vision", "blind")
    text = path.read_text()
    assert "| 15 | 6 | 9 | 0 | 0.0312 |" in text
    assert "| moderate (0.13 m) | 5 | 3 | 2 | 0 |" in text
    assert "| peak_cop_excursion | 15 | -0.2 | [-0.2, -0.2] | 15 | 0 | 0 | 6.1e-05 |" in text
    assert (path.parent / "compare.png").read_bytes()[:8] == PNG
    assert "1 pairs with an `error` run" in text


def test_compare_refuses_unknown_or_equal_controllers_and_a_store_without_pairs(
    store_dir, tmp_path
):
    with pytest.raises(ConfigError, match=r"--a 'oracle'.*present: blind, trot, vision"):
        write_comparison(store_dir, "oracle", "blind")
    with pytest.raises(ConfigError, match=r"both are 'blind'"):
        write_comparison(store_dir, "blind", "blind")
    with pytest.raises(ConfigError, match=r"no paired runs"):
        write_comparison(store_dir, "vision", "trot")
    with pytest.raises(ConfigError, match=r"--metric 'speed'.*peak_cop_excursion"):
        write_comparison(store_dir, "vision", "blind", metric="speed")


def test_the_sign_test_is_the_exact_two_sided_binomial():
    assert sign_test(0, 0) == 1.0
    assert sign_test(5, 5) == 1.0
    assert sign_test(10, 0) == pytest.approx(2 / 1024)
    assert sign_test(8, 2) == pytest.approx(2 * (1 + 10 + 45) / 1024)
    assert sign_test(3, 9) == sign_test(9, 3)
    lo, hi = wilson_interval(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)


def test_report_and_compare_commands_write_files_and_reject_a_missing_store(
    store_dir, tmp_path, capsys
):
    assert main(["report", str(store_dir), "--out", str(tmp_path / "rep")]) == 0
    assert (tmp_path / "rep" / "report.md").exists()
    assert main(["compare", str(store_dir), "--a", "vision", "--b", "blind"]) == 0
    assert (store_dir / "compare-vision-vs-blind" / "compare.md").exists()
    capsys.readouterr()
    assert main(["report", str(tmp_path / "nowhere")]) == 2
    assert "nowhere: no such results store" in capsys.readouterr().err
    empty = ResultStore.create(tmp_path / "empty").root
    assert main(["report", str(empty)]) == 2
    assert "holds no rows yet" in capsys.readouterr().err


def test_push_and_undisturbed_runs_are_not_counted_as_ball_impacts():
    from optobal.experiments.report import impact_of, max_survivable_drop_height, survival_points

    base = {"controller": "a", "outcome": "survived", "scenario.ball_mass_kg": 4.0,
            "scenario.drop_height_m": 0.13}  # fmt: skip
    push = {**base, "scenario.disturbance": "push", "scenario.push_impulse_n_s": 2.5}
    calm = {**base, "scenario.disturbance": "none"}
    ball = {**base, "scenario.disturbance": "ball"}
    assert impact_of(push).label == "push 2.5 N s" and impact_of(calm).label == "no disturbance"
    assert impact_of(ball).label == "0.13 m"
    assert survival_points([push, calm]) == {}
    assert sum(len(p) for p in survival_points([ball, push]).values()) == 1
    assert max_survivable_drop_height([push, calm], []) == []


def test_compare_takes_a_cross_robot_role_for_each_robots_own_controller():
    """``baseline`` is the humanoid's fixed-high (its `CrossRobot`): the role pairs the
    fixed-high runs with blind's; a robot without a role keeps the literal name."""
    rows = [_row("fixed-high", "low", s, "fell") for s in range(3)]
    rows += [_row("blind", "low", s, "survived") for s in range(3)]
    cmp = pair_runs(rows, "baseline", "blind")
    assert len(cmp.pairs) == 3
    assert all(ra["controller"] == "fixed-high" for ra, _ in cmp.pairs)
    assert (cmp.wins, cmp.losses) == (0, 3)
    with pytest.raises(ConfigError, match="--a 'vision'"):
        pair_runs(rows, "vision", "blind")
