"""Paper 004's biped through the shared framework, from the command line: a sweep over
both controllers and two ball drop heights, its paired comparison and its report."""

from __future__ import annotations

import math

import pytest

from optobal.cli import main
from optobal.experiments.report import load_rows
from optobal.runs.row import is_volatile
from optobal.runs.units import GRAVITY_M_S2

ROBOT = "biped_force_distribution"
A, B = "force-distribution", "force-distribution-no-admittance"
#: Short runs: the ball hits 0.05 s in and the run is watched for 0.3 s in all.
SHORT = ["--duration", "0.3", "--param", "disturbance=ball", "--param", "onset_s=0.05"]
HEIGHTS = (0.05, 0.13)


def _same(a, b) -> bool:
    nan = isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)
    return nan or a == b


def _sweep(out, *more: str) -> int:
    return main(["sweep", "--robot", ROBOT, "--workers", "2", "--out", str(out), *more])


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    """Both controllers, two drop heights, seeds 0-1, then seeds 2-4 into the same store
    (the report's maximum drop height needs 5 runs per height)."""
    out = tmp_path_factory.mktemp("bfd") / "sweep"
    grid = ["--controllers", f"{A},{B}", "--drop-heights", ",".join(map(str, HEIGHTS)), *SHORT]
    assert _sweep(out, *grid, "--repeats", "2") == 0
    assert _sweep(out, *grid, "--repeats", "3", "--first-seed", "2") == 0
    return out


def test_the_sweep_finishes_every_run_without_an_error(store):
    rows = load_rows(store)
    assert len(rows) == 2 * len(HEIGHTS) * 5
    assert not [r for r in rows if r["outcome"] == "error"]
    assert {r["controller"] for r in rows} == {A, B}
    assert {r["scenario.drop_height_m"] for r in rows} == set(HEIGHTS)
    assert {r["scenario.disturbance"] for r in rows} == {"ball"}
    for r in rows:  # the pendulum's speed at the bottom of its swing, sqrt(2 g dh)
        speed = math.sqrt(2.0 * GRAVITY_M_S2 * r["scenario.drop_height_m"])
        assert r["metric.impact_speed_m_s"] == pytest.approx(speed)


def test_compare_pairs_every_run_of_the_two_controllers(store, capsys):
    assert main(["compare", str(store), "--a", A, "--b", B]) == 0
    text = (store / f"compare-{A}-vs-{B}" / "compare.md").read_text()
    assert f"{len(HEIGHTS) * 5} pairs on identical scenarios and seeds" in text
    assert f"Left out: 0 pairs with an `error` run, 0 runs of {A} and 0 of {B}" in text


def test_the_report_has_survival_against_energy_and_the_maximum_drop_height(store):
    assert main(["report", str(store)]) == 0
    text = (store / "report" / "report.md").read_text()
    assert f"## Robot `{ROBOT}`" in text
    assert "no data for this figure" not in text
    assert "survival-vs-energy.png" in text and "max-drop-height.png" in text
    assert (store / "report" / f"{ROBOT}-survival-vs-energy.png").is_file()
    assert (store / "report" / f"{ROBOT}-max-drop-height.png").is_file()


def test_an_int_and_a_float_parameter_given_as_text_and_the_same_seed_gives_the_same_row(
    store, tmp_path
):
    out = tmp_path / "again"
    assert _sweep(out, "--controllers", A, "--drop-heights", "0.13", *SHORT,
                  "--param", "seed=2", "--param", "joint_noise_rad=0.002") == 0  # fmt: skip
    (row,) = load_rows(out)
    assert row["scenario.seed"] == 2 and row["scenario.joint_noise_rad"] == 0.002
    (same,) = [r for r in load_rows(store) if r["scenario_hash"] == row["scenario_hash"]]
    columns = {c for c in row if not is_volatile(c)} | {c for c in same if not is_volatile(c)}
    differ = [c for c in columns if not _same(row.get(c), same.get(c))]
    assert not differ, differ
    assert any(c.startswith("metric.") for c in columns)
