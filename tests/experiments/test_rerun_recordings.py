"""Rerun recordings: one per run (impact --rerun), one per scenario in a sweep."""

from __future__ import annotations

import cv2
import numpy as np

from optobal.cli import main
from optobal.experiments.runner import run_impact
from optobal.experiments.scenario import PREVIOUS_DEFAULT, Scenario
from optobal.viz.rerun_run import DEPTH_EVERY, RunRecorder
from perception import rerun_log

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


def test_depth_goes_into_a_recording_as_a_lossless_millimetre_png():
    depth = np.array([[0.4, 1.2344], [np.nan, 3.5]], dtype=np.float32)
    png = np.frombuffer(rerun_log.depth_png(depth), np.uint8)
    decoded = cv2.imdecode(png, cv2.IMREAD_UNCHANGED)
    assert decoded.dtype == np.uint16
    np.testing.assert_array_equal(decoded, [[400, 1234], [0, 3500]])


#: Every entity of docs/rerun.md that a vision run logs (the oracle-only ones aside).
VISION_ENTITIES = [
    "world/camera/image/rgb", "world/camera/image/depth", "world/camera/image/mask",
    "world/camera/image/centroid", "world/camera/image/roi", "world/ball/measurement",
    "world/ball/estimate", "world/ball/truth", "world/ball/truth_path", "world/robot/com",
    "world/robot/cop", "world/robot/support_polygon", "plots/cop_along_m", "plots/k_p_mean",
    "plots/v_t_j", "supervisor",
]


def test_a_vision_recording_keeps_every_entity_with_compressed_images(tmp_path):
    path = tmp_path / "vision.rrd"
    duration = 1.5
    run_impact(Scenario.at_level("vision", "high", duration_s=duration), recorder=RunRecorder(path))
    data = path.read_bytes()
    missing = [e for e in VISION_ENTITIES if e.encode() not in data]
    assert not missing, f"entities missing from the recording: {missing}"
    frames = round(duration / 0.04)
    assert data.count(b"image/jpeg") == frames  # every colour frame, JPEG
    assert data.count(b"image/png") == -(-frames // DEPTH_EVERY)  # depth at 5 fps, PNG
    # the default 3.5 s run must stay <= 15 MB: the same rate per simulated second here
    assert len(data) <= 15e6 * duration / 3.5
