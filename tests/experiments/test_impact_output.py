"""The main job's user view: paths checked first, progress on a terminal only, the summary
block (outcome first), --json, file modes, no empty folder left behind."""

from __future__ import annotations

import io
import json
import os
import re
import stat
from types import SimpleNamespace

import pytest

from optobal.cli import main
from optobal.experiments import impact
from optobal.experiments.run_progress import RunProgress
from optobal.experiments.scenario import Scenario
from optobal.experiments.store import ResultStore
from optobal.runs.output import write_json_atomic

BLIND = ["impact", "--controller", "blind", "--duration", "1.5"]


@pytest.fixture
def umask_022():
    previous = os.umask(0o022)
    yield
    os.umask(previous)


def _mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def test_impact_prints_an_aligned_block_that_starts_with_the_outcome(tmp_path, capsys):
    assert main([*BLIND, "--out", str(tmp_path / "run")]) == 0
    lines = capsys.readouterr().out.rstrip("\n").split("\n")
    assert re.match(r"^blind moderate: (survived|fell|diverged) \(.+\)$", lines[0]), lines[0]
    rows = lines[1:]
    labels = [row[:16].strip() for row in rows]
    assert labels[:4] == ["scenario", "pendulum", "stance", "impact speed"]
    assert labels[-1] == "files"
    assert "pivot 2.54 m high (preset paper)" in rows[1] and rows[2].endswith("centred")
    assert "peak CoP" in labels and "gains K_P" in labels
    columns = {len(row) - len(row[2:].lstrip()) for row in rows}  # all indented by two
    assert columns == {2}
    starts = {re.match(r"  \S.*?\s{2,}(?=\S)", row).end() for row in rows}
    assert len(starts) == 1, f"values not aligned: {rows}"
    assert all(len(line) < 100 for line in lines[:-1])  # the files row holds paths
    assert str(tmp_path / "run" / "result.json") in rows[-1]


def test_json_prints_what_result_json_holds(tmp_path, capsys):
    out = tmp_path / "run"
    assert main([*BLIND, "--json", "--out", str(out)]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed == json.loads((out / "result.json").read_text())
    assert printed["outcome"] in ("survived", "fell", "diverged")


def test_a_missing_rerun_folder_is_created(tmp_path):
    rrd = tmp_path / "new" / "deeper" / "run.rrd"
    assert main([*BLIND, "--out", str(tmp_path / "run"), "--rerun", str(rrd)]) == 0
    assert rrd.stat().st_size > 10_000


def test_a_rerun_path_that_cannot_be_made_is_refused_before_any_work(tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    out = tmp_path / "run"
    code = main([*BLIND, "--out", str(out), "--rerun", str(blocker / "run.rrd")])
    assert code == 2
    assert "--rerun" in capsys.readouterr().err
    assert not out.exists()


def test_an_existing_recording_needs_force(tmp_path, capsys):
    rrd = tmp_path / "run.rrd"
    rrd.write_bytes(b"old")
    assert main([*BLIND, "--out", str(tmp_path / "run"), "--rerun", str(rrd)]) == 2
    assert "--force" in capsys.readouterr().err and rrd.read_bytes() == b"old"
    assert not (tmp_path / "run").exists()


def test_an_out_path_under_a_file_is_refused(tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    assert main([*BLIND, "--out", str(blocker / "run")]) == 2
    assert "--out" in capsys.readouterr().err


def test_a_run_that_fails_leaves_no_empty_output_folder(tmp_path, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("simulated crash in the run")

    monkeypatch.setattr(impact, "run_impact", broken)
    out, rrd = tmp_path / "run" / "inner", tmp_path / "rec" / "run.rrd"
    with pytest.raises(RuntimeError, match="simulated crash"):
        impact.run_and_write(Scenario.at_level("blind", "low"), out, rerun=rrd, progress=False)
    # the empty --out folders are gone; the recording made so far is kept to look at
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rec"]
    assert [p.name for p in (tmp_path / "rec").iterdir()] == ["run.rrd"]


def test_a_run_refused_before_it_starts_leaves_nothing(tmp_path, monkeypatch):
    def refuse(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(impact, "calibrate_if_needed", refuse)
    with pytest.raises(KeyboardInterrupt):
        impact.run_and_write(
            Scenario.at_level("blind", "low"), tmp_path / "a" / "b", rerun=tmp_path / "r" / "x.rrd"
        )
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(KeyboardInterrupt):  # the recording's folder inside --out
        impact.run_and_write(
            Scenario.at_level("blind", "low"), tmp_path / "a", rerun=tmp_path / "a" / "r" / "x.rrd"
        )
    assert list(tmp_path.iterdir()) == []


def test_result_json_and_store_rows_get_the_usual_file_mode(tmp_path, umask_022):
    out = tmp_path / "run"
    assert main([*BLIND, "--out", str(out)]) == 0
    assert _mode(out / "result.json") == 0o644
    assert _mode(write_json_atomic(tmp_path / "cache.json", {"a": 1})) == 0o644  # t_res cache
    store = ResultStore.create(tmp_path / "store")
    with store.writing():
        row = store.append({"scenario_hash": "0123456789abcdef", "outcome": "survived"})
    assert _mode(row) == 0o644
    assert _mode(store.root / "store.json") == 0o644


class _Inner:
    def __init__(self):
        self.calls = []

    def on_tick(self, state, *args):
        self.calls.append("tick")

    def on_frame(self, frame, result):
        self.calls.append("frame")

    def on_estimate(self, stamp, estimate):
        self.calls.append("estimate")

    def close(self):
        self.calls.append("close")


def _drive(progress: RunProgress) -> None:
    for i in range(1, 40):
        progress.on_tick(SimpleNamespace(time_s=i * 0.025))
        if i % 8 == 0:
            progress.on_frame(None, None)
    progress.on_estimate(0.5, None)
    progress.close()


def test_the_progress_line_is_silent_when_stderr_is_not_a_terminal():
    stream, inner = io.StringIO(), _Inner()
    _drive(RunProgress(1.0, inner=inner, stream=stream))
    assert stream.getvalue() == ""
    assert inner.calls.count("tick") == 39 and inner.calls.count("frame") == 4
    assert inner.calls[-2:] == ["estimate", "close"]


def test_the_progress_line_shows_simulated_time_and_frames_on_a_terminal():
    stream = io.StringIO()
    _drive(RunProgress(1.0, stream=stream, enabled=True))
    text = stream.getvalue()
    assert "simulating" in text and "/1.00 s" in text and "camera frames" in text


def _summary(peak: float, azimuth: float = 0.0, side: str = "away") -> dict:
    return {
        "scenario": {"controller": "blind", "level": "high", "drop_height_m": 0.21,
                     "ball_mass_kg": 6.0, "rod_length_m": 1.0, "azimuth_deg": azimuth,
                     "seed": 0},
        "pivot_height_m": 1.54, "stance": "centred", "preset": "rod1m-6kg",
        "outcome": "survived", "reason": "standing at the end",
        "metrics": {"impact_speed_mps": 2.0, "peak_cop_excursion": peak,
                    "peak_com_displacement_m": 0.05},
        "peak_cop_side": side, "wall_time_s": 1.0, "sim_time_s": 3.5,
        "files": {"folder": "out", "result": "result.json", "figure": "cop.png"},
    }


def test_a_peak_cop_at_the_polygon_edge_reads_as_the_feet_rotating():
    rows = dict(impact.summary_rows(_summary(1.07)))
    assert rows["peak CoP"].startswith("reached the heel (feet rotated)")
    assert dict(impact.summary_rows(_summary(1.07, side="toward")))["peak CoP"].startswith(
        "reached the toes"
    )
    assert "edge of the feet" in dict(impact.summary_rows(_summary(1.2, azimuth=90)))["peak CoP"]
    assert "reached" not in dict(impact.summary_rows(_summary(0.8)))["peak CoP"]
    assert impact.format_summary(_summary(0.8)).split("\n")[0] == (
        "blind high: survived (standing at the end)"
    )


class _Table:
    instances: list = []

    def __init__(self, scene, stance):
        self.path, self.asked, self.stance = "cache/tres.json", [], stance
        _Table.instances.append(self)

    def has(self, direction):
        return False

    def entry(self, direction):
        self.asked.append(direction)


def test_a_needed_calibration_is_announced_before_it_runs(monkeypatch):
    monkeypatch.setattr(impact, "TresTable", _Table)
    said: list[str] = []
    impact.calibrate_if_needed(Scenario.at_level("oracle", "low", azimuth_deg=30.0), said.append)
    assert len(said) == 1 and said[0].startswith("calibrating t_res for this robot, scene")
    assert _Table.instances[-1].asked == [30.0]
    assert _Table.instances[-1].stance == "zero"  # where the oracle stands (paper 003)
    impact.calibrate_if_needed(Scenario.at_level("fixed-high", "low"), said.append)
    assert len(said) == 1  # fixed gains need no t_res
