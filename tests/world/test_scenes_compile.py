"""Every scene compiles, steps under bounded control without warnings, names everything."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from optobal.paths import SCENES_DIR

COMAN_SCENES = sorted((SCENES_DIR / "coman").glob("*.xml"))


@pytest.mark.parametrize("path", COMAN_SCENES, ids=lambda p: p.name)
def test_coman_scene_compiles_and_steps_with_bounded_control_without_warnings(path: Path):
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("centred").id)
    rng = np.random.default_rng(0)
    lo, hi = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    home_ctrl = np.clip(data.qpos[model.actuator_trnid[:, 0]] * 0, lo, hi)
    for _ in range(300):
        data.ctrl[:] = np.clip(home_ctrl + 0.05 * (hi - lo) * rng.uniform(-1, 1, model.nu), lo, hi)
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning), [
        (mujoco.mjtWarning(i).name, w.number) for i, w in enumerate(data.warning) if w.number
    ]
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))


@pytest.mark.parametrize("path", COMAN_SCENES, ids=lambda p: p.name)
def test_every_joint_actuator_sensor_tendon_site_and_camera_is_named(path: Path):
    model = mujoco.MjModel.from_xml_path(str(path))
    kinds = {
        "joint": (model.njnt, mujoco.mjtObj.mjOBJ_JOINT),
        "actuator": (model.nu, mujoco.mjtObj.mjOBJ_ACTUATOR),
        "sensor": (model.nsensor, mujoco.mjtObj.mjOBJ_SENSOR),
        "tendon": (model.ntendon, mujoco.mjtObj.mjOBJ_TENDON),
        "site": (model.nsite, mujoco.mjtObj.mjOBJ_SITE),
        "camera": (model.ncam, mujoco.mjtObj.mjOBJ_CAMERA),
        "body": (model.nbody, mujoco.mjtObj.mjOBJ_BODY),
    }
    for kind, (count, obj) in kinds.items():
        unnamed = [i for i in range(count) if not mujoco.mj_id2name(model, obj, i)]
        if kind == "body":
            unnamed = [i for i in unnamed if i != 0]  # the world body
        assert not unnamed, f"unnamed {kind}s: {unnamed}"
