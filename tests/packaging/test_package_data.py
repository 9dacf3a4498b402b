"""The scenes are package data: found through importlib.resources, shipped in the wheel."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from importlib.resources import files
from pathlib import Path

from optobal.paths import SCENES_DIR
from optobal.robots import coman

ROOT = Path(__file__).resolve().parents[2]


def test_the_scenes_folder_is_found_through_importlib_resources():
    resource = files("optobal") / "_scenes" / "coman" / "scene_pendulum.xml"
    assert resource.is_file()
    assert SCENES_DIR / "coman" / "scene_pendulum.xml" == Path(str(resource))
    assert coman.ROBOT_DIR.resolve() == (ROOT / "scenes" / "coman").resolve()


def test_the_package_data_folder_is_the_top_level_scenes_folder():
    assert SCENES_DIR.resolve() == (ROOT / "scenes").resolve()


def test_the_wheel_holds_every_scene_file(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", str(ROOT), "-w", str(tmp_path)],
        check=True,
        capture_output=True,
        cwd=tmp_path,
    )
    (wheel,) = tmp_path.glob("optobal-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {
        f"optobal/_scenes/{p.relative_to(ROOT / 'scenes').as_posix()}"
        for p in (ROOT / "scenes").rglob("*")
        if p.is_file()
    }
    assert "optobal/_scenes/coman/scene_pendulum.xml" in expected
    assert expected <= names, f"missing from the wheel: {sorted(expected - names)}"
