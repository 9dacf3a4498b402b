"""Simulated head-camera frames, and the record / replay jobs on a short swing."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from optobal.cli import main
from optobal.experiments.recording import record
from optobal.experiments.replay import replay
from optobal.experiments.standing import StandingRobot
from optobal.sim.camera import RGBDCamera
from optobal.sim.frame_source import SimulatedFrameSource
from optobal.sim.scene import PendulumConfig
from perception.frame import Frame, Intrinsics

FRAMES = 15  # 8 held + 7 swinging


@pytest.fixture(scope="module")
def recording(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("rec") / "high"
    record(0.21, out, frames=FRAMES, seed=0, noise=True, level="high")
    return out


def test_simulated_frames_are_frames_with_the_head_camera_intrinsics_and_its_pose():
    robot = StandingRobot.pendulum(PendulumConfig(0.13))
    camera = RGBDCamera(robot.world.model, "head_rgbd")

    def push_forward(world):  # teleport the robot 1 mm forward per step
        robot.step()
        world.data.qpos[0] += 0.001

    source = SimulatedFrameSource(robot.world, camera, push_forward, frames=3, hold_frames=1)
    frames = list(source.frames())
    camera.close()
    assert len(frames) == 3 and all(isinstance(f, Frame) for f in frames)
    assert all(f.intrinsics == Intrinsics.from_fov(640, 480, 45.0) for f in frames)
    assert [f.stamp_s for f in frames] == pytest.approx([0.0, 0.04, 0.08])
    moved = [f.camera_to_world[0, 3] - frames[0].camera_to_world[0, 3] for f in frames]
    assert moved[1] == pytest.approx(0.04, abs=0.005)  # the camera rides on the head
    assert moved[2] == pytest.approx(0.08, abs=0.01)
    # optical axis 30 deg below the horizon, looking along +x
    axis = frames[0].camera_to_world[:3, 2]
    assert np.degrees(np.arcsin(-axis[2])) == pytest.approx(30.0, abs=1.0)


def test_the_ball_is_held_for_the_background_frames_then_swings():
    robot = StandingRobot.pendulum(PendulumConfig(0.13))
    camera = RGBDCamera(robot.world.model, "head_rgbd")
    source = SimulatedFrameSource(robot.world, camera, robot.step, frames=4, hold_frames=2,
                                  release_rng=np.random.default_rng(0))
    samples = list(source.samples())
    camera.close()
    assert [s.ball_held for s in samples] == [True, True, False, False]
    assert np.allclose(samples[0].ball_centre_world, samples[1].ball_centre_world)
    assert samples[3].ball_centre_world[0] < samples[1].ball_centre_world[0] - 0.002


def test_record_then_replay_tracks_the_ball_within_a_few_cm(recording):
    assert (recording / "groundtruth.txt").is_file() and (recording / "camera.json").is_file()
    report = replay(recording)
    assert report.frames == FRAMES and report.background_frames == 8
    assert report.estimates >= 3
    assert report.position_rmse_m < 0.03
    assert np.isfinite(report.latency_median_s)


def test_replay_with_the_pendulum_filter_uses_the_recorded_rod_and_its_own_swing(
    recording, tmp_path, capsys
):
    report = replay(recording, estimator="pendulum")
    assert report.predictor == "tracked pendulum" and report.estimates >= 3
    assert report.position_rmse_m < 0.03
    bare = tmp_path / "norod"  # a recording that does not say how long the rod is
    shutil.copytree(recording, bare)
    meta = json.loads((bare / "camera.json").read_text())
    del meta["pendulum"]["rod_length_m"]
    (bare / "camera.json").write_text(json.dumps(meta))
    assert main(["replay", str(bare), "--estimator", "pendulum"]) == 2
    assert "--rod-length" in capsys.readouterr().err


def test_record_refuses_to_overwrite_a_recording_without_force(recording, capsys):
    before = (recording / "rgb.txt").read_text()
    code = main(["record", "--level", "low", "--frames", "9", "--out", str(recording)])
    err = capsys.readouterr().err
    assert code == 2
    assert str(recording) in err and "--force" in err
    assert (recording / "rgb.txt").read_text() == before  # nothing overwritten


def test_replay_without_camera_json_asks_for_intrinsics(recording, tmp_path, capsys):
    bare = tmp_path / "bare"
    shutil.copytree(recording, bare)
    (bare / "camera.json").unlink()
    assert main(["replay", str(bare)]) == 2
    err = capsys.readouterr().err
    assert "camera.json" in err and "--fx" in err
    k = Intrinsics.from_fov(640, 480, 45.0)
    # without the recorded pose the camera is at the world origin: no ground-truth scoring,
    # but the frames replay
    code = main(["replay", str(bare), "--fx", str(k.fx), "--fy", str(k.fy), "--cx", "320",
                 "--cy", "240", "--background-frames", "8"])
    assert code == 0
    assert "frames: 15" in capsys.readouterr().out


def test_replay_stops_at_a_corrupt_frame_naming_the_file_and_line_unless_skipping(
    recording, tmp_path, capsys
):
    broken = tmp_path / "broken"
    shutil.copytree(recording, broken)
    lines = [x for x in (broken / "rgb.txt").read_text().splitlines() if not x.startswith("#")]
    victim = broken / lines[10].split()[1]
    victim.write_bytes(b"not a png")
    assert main(["replay", str(broken)]) == 2
    err = capsys.readouterr().err
    assert "rgb.txt:14" in err and victim.name in err  # 3 header lines + 11th entry
    assert main(["replay", str(broken), "--skip-bad-frames"]) == 0
    captured = capsys.readouterr()
    assert "1 skipped as bad" in captured.out and victim.name in captured.err
