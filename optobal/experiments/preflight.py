"""Checks of a pendulum scenario's compiled scene before any run: faults that would
otherwise give a plausible-looking wrong result.

- A non-finite number in the scene (MuJoCo only warns about a NaN in the XML and then
  simulates with it: a NaN friction gave a "survived" run) is a SceneError naming the
  file, the model field and the element.
- A time step so large that the ball moves more than a quarter of its radius per step
  at the impact speed (the contact would be found late, deep inside the robot, or the
  ball would pass through it) is a ConfigError naming the time step and the scene.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np

from optobal.errors import ConfigError, SceneError
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.scene import build_pendulum_model

#: The ball may move at most this fraction of its radius per physics step at impact.
MAX_BALL_TRAVEL_PER_STEP = 0.25

# model fields: prefix -> object type whose name the row index gives
_PREFIX_TYPES = {
    "body_": mujoco.mjtObj.mjOBJ_BODY,
    "jnt_": mujoco.mjtObj.mjOBJ_JOINT,
    "dof_": None,
    "geom_": mujoco.mjtObj.mjOBJ_GEOM,
    "site_": mujoco.mjtObj.mjOBJ_SITE,
    "actuator_": mujoco.mjtObj.mjOBJ_ACTUATOR,
    "tendon_": mujoco.mjtObj.mjOBJ_TENDON,
    "light_": mujoco.mjtObj.mjOBJ_LIGHT,
    "cam_": mujoco.mjtObj.mjOBJ_CAMERA,
    "mat_": mujoco.mjtObj.mjOBJ_MATERIAL,
}


def _element(model: mujoco.MjModel, field: str, row: int) -> str:
    for prefix, kind in _PREFIX_TYPES.items():
        if field.startswith(prefix) and kind is not None:
            name = mujoco.mj_id2name(model, kind, row)
            return f"{kind.name.removeprefix('mjOBJ_').lower()} {name or f'#{row}'}"
    return f"row {row}"


def non_finite_fields(model: mujoco.MjModel) -> list[str]:
    """'field of element' for every model array (and option) holding NaN or inf."""
    found = []
    for field in dir(model):
        if field.startswith("_"):
            continue
        try:
            value = getattr(model, field)
        except Exception:  # noqa: BLE001 - a few attributes cannot be read on some builds
            continue
        if not isinstance(value, np.ndarray) or not np.issubdtype(value.dtype, np.floating):
            continue
        bad = np.argwhere(~np.isfinite(value))
        if bad.size:
            found.append(f"{field} of {_element(model, field, int(bad[0][0]))}")
    for field in ("timestep", "gravity", "wind", "density", "viscosity", "impratio"):
        if not np.all(np.isfinite(getattr(model.opt, field))):
            found.append(f"option {field}")
    return found


def check_finite(model: mujoco.MjModel, scene: Path) -> None:
    bad = non_finite_fields(model)
    if bad:
        raise SceneError(
            f"scene file {scene}: non-finite value (NaN or inf) in {', '.join(bad)}; "
            "every number of a scene must be finite"
        )


def check_time_step(model: mujoco.MjModel, scene: Path, drop_height_m: float,
                    ball_radius_m: float) -> None:
    """Refuse a time step at which the ball, at its impact speed sqrt(2 g h), moves more
    than `MAX_BALL_TRAVEL_PER_STEP` of its radius per step."""
    dt = float(model.opt.timestep)
    speed = math.sqrt(2.0 * GRAVITY_M_S2 * max(drop_height_m, 0.0))
    limit = MAX_BALL_TRAVEL_PER_STEP * ball_radius_m
    if speed * dt > limit:
        raise ConfigError(
            f"timestep={dt:g} s in scene file {scene}: at the impact speed {speed:.2f} m/s "
            f"the ball moves {speed * dt * 100:.1f} cm per step, more than "
            f"{MAX_BALL_TRAVEL_PER_STEP:g} of its radius ({limit * 100:.1f} cm): the contact "
            f"would be missed or found deep inside the robot. Use a time step <= "
            f"{limit / speed:.4f} s"
        )


def check_scenario_scene(scenario) -> None:
    """Compile `scenario`'s pendulum scene and run every check above (before any run);
    a scene that does not compile raises SceneError from the scene module."""
    check_scenes([scenario])


def check_scenes(scenarios) -> None:
    """`check_scenario_scene` for many scenarios (a sweep): each scene compiled once;
    the time step checked against every scenario's drop height and ball radius."""
    models: dict[Path, mujoco.MjModel] = {}
    for scenario in scenarios:
        scene = scenario.scene_path
        if scene not in models:
            models[scene], _ = build_pendulum_model(scenario.pendulum, scene)
            check_finite(models[scene], scene)
        check_time_step(models[scene], scene, scenario.drop_height_m, scenario.ball_radius_m)
