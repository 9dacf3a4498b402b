"""Every scene file of every robot compiles, keeps MuJoCo's gravity, and steps 0.5 s
from its initial state with zero controls without a warning or a non-finite value."""

from __future__ import annotations

from pathlib import Path
from xml.etree import ElementTree

import mujoco
import numpy as np
import pytest

from optobal.paths import SCENES_DIR
from optobal.runs.units import GRAVITY_M_S2

SCENES = sorted(SCENES_DIR.glob("*/*.xml"))
#: Simulated time per scene [s]: the issue's battery (half a second of physics).
BATTERY_S = 0.5


def test_the_battery_covers_every_robot_folder():
    assert {p.parent.name for p in SCENES} == {
        d.name for d in SCENES_DIR.iterdir() if d.is_dir() and any(d.glob("*.xml"))
    }
    assert len({p.parent.name for p in SCENES}) >= 5


@pytest.mark.parametrize("path", SCENES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_scene_compiles_and_steps_half_a_second_without_a_warning(path: Path):
    model = mujoco.MjModel.from_xml_path(str(path))
    assert model.opt.gravity[2] == -GRAVITY_M_S2  # the one gravity of optobal/runs/units.py
    data = mujoco.MjData(model)
    if model.nkey:  # a scene with keyframes starts from its first (standing) one
        mujoco.mj_resetDataKeyframe(model, data, 0)
    for _ in range(int(round(BATTERY_S / model.opt.timestep))):
        mujoco.mj_step(model, data)
    warnings = [(mujoco.mjtWarning(i).name, w.number) for i, w in enumerate(data.warning)
                if w.number]  # fmt: skip
    assert not warnings
    assert np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()


@pytest.mark.parametrize("path", SCENES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_no_scene_carries_a_disturbance_mass(path: Path):
    """The ball's mass is always the scenario's (``ball_mass_kg``), never the file's."""
    balls = [g for g in ElementTree.parse(path).iter("geom") if "ball" in g.get("name", "")]
    assert not [g.get("name") for g in balls if "mass" in g.attrib or "density" in g.attrib]
