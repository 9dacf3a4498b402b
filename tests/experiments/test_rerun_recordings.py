"""Rerun recordings: one per run (impact --rerun), one per scenario in a sweep."""

from __future__ import annotations

from optobal.cli import main
from optobal.experiments.runner import run_impact
from optobal.experiments.scenario import PREVIOUS_DEFAULT, Scenario
from optobal.viz.rerun_run import RunRecorder

RRD_MAGIC = b"RRF2"


def test_a_run_with_a_recorder_writes_a_rerun_file_with_the_supervisor_log(tmp_path):
    path = tmp_path / "run.rrd"
    result = run_impact(
        Scenario.at_level("blind", "moderate", duration_s=1.2, **PREVIOUS_DEFAULT),
        recorder=RunRecorder(path),
    )
    data = path.read_bytes()
    assert data[:4] == RRD_MAGIC and len(data) > 10_000
    assert b"supervisor" in data and b"plots/k_p_mean" in data and b"world/robot/cop" in data
    assert result.controller.supervisor.transitions  # there was something to log


def test_a_sweep_with_rerun_dir_keeps_one_recording_per_run_named_by_scenario_hash(tmp_path):
    out, rrd = tmp_path / "store", tmp_path / "rrd"
    code = main(
        [
            "sweep",
            "--controllers",
            "fixed-high",
            "--levels",
            "low",
            "--duration",
            "1.0",
            "--workers",
            "1",
            "--out",
            str(out),
            "--rerun-dir",
            str(rrd),
        ]
    )
    assert code == 0
    files = sorted(rrd.glob("*.rrd"))
    scenario = Scenario.at_level("fixed-high", "low", duration_s=1.0)
    assert [f.stem for f in files] == [scenario.hash()]
    assert files[0].read_bytes()[:4] == RRD_MAGIC
