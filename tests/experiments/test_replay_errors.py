"""`replay` refuses bad input on one line, with exit status 2, before writing anything; a
failed replay leaves no partial .rrd; OpenCV's and libpng's own lines never reach stderr."""

import shutil

import pytest
from sensor_recordings import SensorScene, intrinsics_flags, write_recording

from optobal.cli import main
from perception.frame import Intrinsics

HALF_KINECT = Intrinsics(262.5, 262.5, 159.5, 119.5, 320, 240)
K = intrinsics_flags(HALF_KINECT)


@pytest.fixture(scope="module")
def rec(tmp_path_factory):
    scene = SensorScene(intrinsics=HALF_KINECT, duration_s=0.5)
    return write_recording(tmp_path_factory.mktemp("errors") / "rec", scene)


def _exit_status(argv) -> int:
    """What the shell would see: main's return value, or argparse's SystemExit."""
    try:
        return main(argv)
    except SystemExit as stop:
        return int(stop.code)


def _tree(path):
    return {p: p.stat().st_mtime_ns for p in sorted(path.rglob("*"))}


BAD = [
    (["--ball-radius", "0"], "--ball-radius"),
    (["--ball-radius", "-0.1"], "--ball-radius"),
    (["--ball-radius", "nan"], "--ball-radius"),
    (["--ball-radius", "0.6"], "--ball-radius"),
    (["--ball-radius", "ten"], "--ball-radius"),
    (["--ball-colour", "beige"], "--ball-colour"),
    (["--ball-colour", "#12345"], "--ball-colour"),
    (["--ball-colour", "128,128,128"], "--ball-colour"),
    (["--ball-colour", "hsv:10,0,0"], "--ball-colour"),
    (["--camera-pose", "1,2,3"], "--camera-pose"),
    (["--camera-pose", "0,0,1,0,0,0,2"], "--camera-pose"),
    (["--camera-pitch", "10"], "--camera-pitch"),
    (["--camera-height", "-1"], "--camera-height"),
    (["--camera-height", "1", "--camera-pose", "auto"], "--camera-pose"),
    (["--impact-plane", "1,2,3"], "--impact-plane"),
    (["--impact-plane", "1,0,1,0,0,0"], "--impact-plane"),
    (["--impact-plane-frame", "robot"], "--impact-plane-frame"),
    (["--estimator", "pendulum", "--rod-length", "1"], "--estimator pendulum"),
    (["--estimator", "magic"], "--estimator"),
    (["--fx", "abc"], "--fx"),
    (["--rod-length", "-1"], "--rod-length"),
]


@pytest.mark.parametrize("flags, named", BAD, ids=[" ".join(f) for f, _ in BAD])
def test_a_bad_flag_is_one_line_exit_2_and_nothing_written(rec, tmp_path, capsys, flags, named):
    before = _tree(rec)
    rrd, table = tmp_path / "out.rrd", tmp_path / "out.csv"
    code = _exit_status(["replay", str(rec), *K, *flags, "--rerun", str(rrd), "--csv",
                         str(table)])
    out, err = capsys.readouterr()
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and named in err
    assert out == "" and not rrd.exists() and not table.exists()
    assert _tree(rec) == before


def test_the_pendulum_filter_without_a_pose_names_the_missing_gravity(rec, capsys):
    assert main(["replay", str(rec), *K, "--estimator", "pendulum"]) == 2
    err = capsys.readouterr().err
    assert "gravity" in err and "--camera-pose" in err and "rod length" in err


@pytest.mark.parametrize("content", [None, "notes.txt"])
def test_an_empty_or_non_tum_folder_is_no_recording(tmp_path, capsys, content):
    folder = tmp_path / "mine"
    folder.mkdir()
    if content:
        (folder / content).write_text("hello")
    assert main(["replay", str(folder), *K]) == 2
    err = capsys.readouterr().err
    assert f"no recording in {folder}: expected rgb.txt and depth.txt" in err
    assert len(err.strip().splitlines()) == 1


def test_existing_outputs_are_not_overwritten_without_force(rec, tmp_path, capsys):
    table = tmp_path / "t.csv"
    table.write_text("mine")
    assert main(["replay", str(rec), *K, "--csv", str(table)]) == 2
    assert "--force" in capsys.readouterr().err and table.read_text() == "mine"
    assert main(["replay", str(rec), *K, "--csv", str(table), "--force"]) == 0
    assert table.read_text().startswith("stamp_s,status")


def _frame_file(path, k, kind="rgb"):
    lines = [x for x in (path / f"{kind}.txt").read_text().splitlines() if not x.startswith("#")]
    return path / lines[k].split()[1]


def test_a_failed_replay_removes_its_partial_rerun_recording(rec, tmp_path, capsys):
    pytest.importorskip("rerun")
    broken = tmp_path / "broken"
    shutil.copytree(rec, broken)
    _frame_file(broken, 12).write_bytes(b"\x89PNG\r\n\x1a\n" + b"\0" * 40)  # late frame
    rrd = tmp_path / "partial.rrd"
    assert main(["replay", str(broken), *K, "--rerun", str(rrd)]) == 2
    assert "rgb.txt" in capsys.readouterr().err
    assert not rrd.exists()


def test_a_truncated_png_is_our_one_line_without_libpngs_own(rec, tmp_path, capfd):
    broken = tmp_path / "truncated"
    shutil.copytree(rec, broken)
    victim = _frame_file(broken, 10, "depth")
    victim.write_bytes(victim.read_bytes()[:300])
    assert main(["replay", str(broken), *K]) == 2
    err = capfd.readouterr().err  # file descriptor 2: what libpng writes, too
    assert len(err.strip().splitlines()) == 1
    assert victim.name in err and err.count("libpng") <= 1  # folded into our line only
    assert err.startswith("run_experiment replay: error:")


def test_camera_pose_auto_without_a_floor_in_view_stops_and_asks_for_the_pose(tmp_path, capsys):
    scene = SensorScene(intrinsics=HALF_KINECT, duration_s=0.3, pitch_deg=-20.0)  # looks up
    rec = write_recording(tmp_path / "nofloor", scene)
    rrd = tmp_path / "x.rrd"
    assert main(["replay", str(rec), *K, "--camera-pose", "auto", "--rerun", str(rrd)]) == 2
    err = capsys.readouterr().err
    assert "no floor" in err and "--camera-height" in err and len(err.strip().splitlines()) == 1
    assert not rrd.exists()
