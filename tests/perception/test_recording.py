import warnings

import cv2
import numpy as np
import pytest
from perception_scenes import SMALL, camera_pose, linear_path

from perception.recording import (
    DEPTH_SCALE,
    RecordingError,
    RecordingSource,
    RecordingWarning,
    RecordingWriter,
)
from perception.synthetic import SyntheticBall, SyntheticFrameSource

PATH = linear_path([1.8, 0.0, 0.7], [-1.0, 0.0, 0.0])


@pytest.fixture
def recorded(tmp_path, noisy_scene):
    src = SyntheticFrameSource(np.arange(0.0, 0.2, 0.04), SyntheticBall(PATH), camera_pose(),
                               noisy_scene)
    frames = list(src.frames())
    with RecordingWriter(tmp_path / "rec", ball_radius_m=0.1, ball_rgb=(230, 90, 20)) as w:
        for f in frames:
            w.write(f, PATH(f.stamp_s))
    return tmp_path / "rec", frames


def test_recording_round_trip_is_equal_within_depth_quantisation(recorded):
    path, frames = recorded
    src = RecordingSource(path)
    back = list(src.frames())
    assert len(back) == len(frames)
    for a, b in zip(frames, back, strict=True):
        assert b.stamp_s == pytest.approx(a.stamp_s, abs=1e-6)
        assert np.array_equal(a.rgb, b.rgb)
        assert np.max(np.abs(a.depth - b.depth)) <= 0.5 / DEPTH_SCALE + 1e-6
        assert np.array_equal(a.depth == 0, b.depth == 0)
        assert np.allclose(a.camera_to_world, b.camera_to_world)
    assert src.intrinsics == SMALL and src.ball_radius_m == 0.1
    stamps, positions = src.groundtruth
    assert np.allclose(positions, [PATH(t) for t in stamps], atol=1e-6)
    assert (path / "rgb.txt").read_text().startswith("#")


def test_per_frame_camera_poses_round_trip(tmp_path, quiet_scene):
    src = SyntheticFrameSource([0.0, 0.04], None, lambda t: camera_pose(20 + 100 * t),
                               quiet_scene)
    frames = list(src.frames())
    with RecordingWriter(tmp_path / "r") as w:
        for f in frames:
            w.write(f)
    back = list(RecordingSource(tmp_path / "r").frames())
    assert np.allclose(back[1].camera_to_world, frames[1].camera_to_world)
    assert not np.allclose(back[0].camera_to_world, back[1].camera_to_world)


def test_writer_refuses_a_non_empty_directory_without_force(recorded):
    path, frames = recorded
    with pytest.raises(FileExistsError, match=str(path)):
        RecordingWriter(path)
    RecordingWriter(path, force=True).close()


def test_reader_without_camera_json_needs_intrinsics(recorded):
    path, _ = recorded
    (path / "camera.json").unlink()
    with pytest.raises(RecordingError, match="camera.json"):
        RecordingSource(path)
    assert len(list(RecordingSource(path, intrinsics=SMALL).frames())) == 5


def second_line_file(path, listing):
    return path / (path / listing).read_text().splitlines()[4].split()[1]  # 3 header lines


@pytest.mark.parametrize("damage, listing, message", [
    ("missing", "rgb.txt", "not found"),
    ("corrupt", "rgb.txt", "corrupt"),
    ("depth_dtype", "depth.txt", "16-bit"),
    ("depth_size", "depth.txt", "intrinsics say"),
])
def test_reader_errors_name_file_and_line(recorded, damage, listing, message):
    path, _ = recorded
    target = second_line_file(path, listing)
    if damage == "missing":
        target.unlink()
    elif damage == "corrupt":
        target.write_bytes(b"not a png")
    elif damage == "depth_dtype":
        cv2.imwrite(str(target), np.zeros((SMALL.height, SMALL.width), np.uint8))
    else:
        cv2.imwrite(str(target), np.zeros((10, 10), np.uint16))
    with pytest.raises(RecordingError, match=rf"{listing}:5: .*{message}"):
        list(RecordingSource(path).frames())


def test_non_monotonic_stamps_name_file_and_line(recorded):
    path, _ = recorded
    lines = (path / "depth.txt").read_text().splitlines()
    lines[5], lines[6] = lines[6], lines[5]
    (path / "depth.txt").write_text("\n".join(lines) + "\n")
    with pytest.raises(RecordingError, match=r"depth.txt:7: .*must increase"):
        RecordingSource(path)


def test_skip_bad_frames_warns_and_skips(recorded):
    path, _ = recorded
    second_line_file(path, "rgb.txt").write_bytes(b"garbage")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        frames = list(RecordingSource(path, skip_bad_frames=True).frames())
    assert len(frames) == 4
    assert [w.category for w in caught] == [RecordingWarning]
    assert "rgb.txt:5" in str(caught[0].message)


def test_rgb_and_depth_are_associated_by_nearest_stamp_within_tolerance(recorded):
    path, _ = recorded
    lines = (path / "depth.txt").read_text().splitlines()
    out = []
    for i, line in enumerate(lines):
        if line.startswith("#"):
            out.append(line)
            continue
        stamp, name = line.split()
        shift = 0.005 if i % 2 else 0.03  # every other depth image is 30 ms off
        out.append(f"{float(stamp) + shift:.6f} {name}")
    (path / "depth.txt").write_text("\n".join(out) + "\n")
    n_close = sum(1 for i, line in enumerate(lines) if not line.startswith("#") and i % 2)
    assert len(RecordingSource(path, max_association_dt_s=0.02)) == n_close
