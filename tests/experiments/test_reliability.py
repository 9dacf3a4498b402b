"""Faults a user meets, each with what must happen (docs/reliability.md lists them all)."""

from __future__ import annotations

import dataclasses
import io
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from experiments_fake_jobs import write_sweep_script

from optobal.cli import main
from optobal.errors import ConfigError, SceneError
from optobal.experiments import jobs
from optobal.experiments import store as store_mod
from optobal.experiments.preflight import check_scenario_scene, non_finite_fields
from optobal.experiments.scenario import Scenario
from optobal.experiments.store import ResultStore, StoreError
from optobal.experiments.sweep import expand_grid, run_sweep
from optobal.paths import SCENES_DIR
from optobal.sim.scene import build_pendulum_model


@pytest.fixture(autouse=True)
def _mujoco_log_in_tmp(tmp_path, monkeypatch):
    """MuJoCo writes its warnings (a NaN in the XML) to MUJOCO_LOG.TXT in the working
    folder: keep it out of the checkout."""
    monkeypatch.chdir(tmp_path)


def _scene_copy(tmp_path: Path, old: str, new: str) -> Path:
    """The humanoid's scene folder copied, with `old` replaced by `new` in the scene."""
    folder = tmp_path / "coman"
    shutil.copytree(SCENES_DIR / "coman", folder)
    scene = folder / "scene_pendulum.xml"
    text = scene.read_text()
    assert old in text
    scene.write_text(text.replace(old, new, 1))
    return scene


def test_nan_in_a_scene_value_is_refused_before_any_run_naming_file_and_element(
    tmp_path, capsys
):
    scene = _scene_copy(tmp_path, 'friction="1.0 0.02 0.002"', 'friction="nan 0.02 0.002"')
    out = tmp_path / "run"
    code = main(["impact", "--controller", "blind", "--scene", str(scene), "--out", str(out)])
    assert code == 2
    err = capsys.readouterr().err
    assert str(scene) in err and "geom_friction of geom floor" in err
    assert not out.exists()


def test_the_shipped_scenes_hold_only_finite_numbers():
    s = Scenario.at_level("vision", "high")
    check_scenario_scene(s)  # raises on a NaN or too large a step
    model, _ = build_pendulum_model(s.pendulum, s.scene_path)
    assert non_finite_fields(model) == []
    model.geom_friction[0, 0] = float("inf")
    assert non_finite_fields(model) == [f"geom_friction of geom {model.geom(0).name}"]


def test_a_time_step_that_lets_the_ball_pass_through_is_refused_before_any_run(tmp_path):
    scene = _scene_copy(tmp_path, "<statistic", '<option timestep="0.05"/>\n  <statistic')
    s = Scenario.at_level("blind", "moderate", scene=str(scene))
    with pytest.raises(ConfigError, match=r"timestep=0.05 s in scene file .*8\.0 cm per step"):
        check_scenario_scene(s)
    out = tmp_path / "store"
    with pytest.raises(ConfigError, match="timestep=0.05"):
        run_sweep([s.to_dict()], out, workers=1, progress=False, stream=io.StringIO())
    assert not out.exists()  # refused before any run: no empty store left behind


def test_the_nan_scene_is_refused_by_a_sweep_too(tmp_path):
    scene = _scene_copy(tmp_path, 'friction="1.0 0.02 0.002"', 'friction="1.0 nan 0.002"')
    s = Scenario.at_level("fixed-high", "low", scene=str(scene))
    with pytest.raises(SceneError, match="geom_friction of geom floor"):
        run_sweep([s.to_dict()], tmp_path / "store", workers=1, progress=False,
                  stream=io.StringIO())
    assert not (tmp_path / "store").exists()


def test_a_sweep_refused_before_its_first_run_leaves_no_new_store_but_keeps_an_old_one(
    fake_job, tmp_path
):
    def refuse(todo):
        raise ConfigError("refused by the job (test)")

    jobs.register_job(dataclasses.replace(fake_job, prepare=refuse))
    scenarios = expand_grid("fake", {"controller": ["a"], "x": [0]})
    with pytest.raises(ConfigError, match="refused by the job"):
        run_sweep(scenarios, tmp_path / "new", progress=False, stream=io.StringIO())
    assert not (tmp_path / "new").exists()
    jobs.register_job(fake_job)
    run_sweep(scenarios, tmp_path / "old", progress=False, stream=io.StringIO())
    jobs.register_job(dataclasses.replace(fake_job, prepare=refuse))
    more = expand_grid("fake", {"controller": ["b"], "x": [0]})
    with pytest.raises(ConfigError, match="refused by the job"):
        run_sweep(more, tmp_path / "old", progress=False, stream=io.StringIO())
    assert ResultStore(tmp_path / "old").count() == 1


def test_a_full_disk_while_writing_a_row_keeps_every_earlier_row_and_no_partial_file(
    fake_job, tmp_path, monkeypatch
):
    """ENOSPC from the Parquet writer itself, half-way through the row file."""
    out = tmp_path / "store"
    scenarios = expand_grid("fake", {"controller": ["a"], "x": [0, 0.5, 1, 1.25]})
    real = store_mod.pq.write_table
    calls = []

    def disk_full_on_the_third_row(table, where, *args, **kwargs):
        calls.append(where)
        if len(calls) == 3:
            where.write(b"PAR1 half a row")
            raise OSError(28, "No space left on device")
        return real(table, where, *args, **kwargs)

    monkeypatch.setattr(store_mod.pq, "write_table", disk_full_on_the_third_row)
    with pytest.raises(StoreError, match=r"cannot write the row \(No space left on device\)"):
        run_sweep(scenarios, out, workers=1, progress=False, stream=io.StringIO())
    monkeypatch.setattr(store_mod.pq, "write_table", real)
    assert ResultStore(out).count() == 2
    assert list((out / "rows").glob(".*.tmp")) == []  # the half-written file was removed
    quarantine = out / "quarantine"
    assert not quarantine.exists() or not any(quarantine.iterdir())  # nothing cut off
    code = main(["sweep", "--robot", "fake", "--controllers", "a", "--param",
                 "x=0,0.5,1,1.25", "--workers", "1", "--out", str(out)])
    assert code == 0 and ResultStore(out).count() == 4  # the same command resumes


def test_two_sweeps_on_one_store_at_once_the_second_is_refused_and_the_first_finishes(
    fake_job, tmp_path
):
    out = tmp_path / "store"
    path = write_sweep_script(tmp_path / "first.py", out, [0, 0.5, 1], 0.5, workers=1)
    first = subprocess.Popen([sys.executable, str(path)], stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not list((out / "rows").glob("*.parquet")):
            time.sleep(0.05)
        assert list((out / "rows").glob("*.parquet")), "the first sweep wrote no row"
        second = expand_grid("fake", {"controller": ["b"], "x": [0]})
        with pytest.raises(StoreError, match="another process is writing to this results store"):
            run_sweep(second, out, workers=1, progress=False, stream=io.StringIO())
        assert first.wait(timeout=120) == 0
    finally:
        if first.poll() is None:
            first.kill()
            first.wait()
    assert sorted(r["scenario.controller"] for r in ResultStore(out).rows()) == ["a"] * 3
