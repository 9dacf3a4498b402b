"""Build a pendulum-impact model for one scenario by editing the scene with MjSpec.

The scene file holds the defaults; ball mass and radius, rod length and approach
azimuth are written into the spec here, and the pivot is placed so that the ball at
the bottom of its swing has its centre at the robot's CoM height (in its stance) and just
touches the robot (found by a ray cast along the approach direction against the
robot's collision geoms). The drop height is realised by state initialisation: the
pendulum starts at angle phi_0 = acos(1 - dh / L) away from the robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from optobal.errors import ConfigError, SceneError
from optobal.robots import coman
from optobal.runs.units import GRAVITY_M_S2

PIVOT_BODY = "pendulum_pivot"
PENDULUM_HINGE = "pendulum_hinge"
BALL_GEOM = "ball"
ROD_GEOM = "pendulum_rod"
BALL_SITE = "ball_center"
#: Gap between ball and robot surface at the bottom of the swing [m]: "just touches",
#: kept positive so the resting ball does not preload the robot.
CONTACT_GAP_M = 0.002
COLLISION_GROUP = 3  # robot collision geoms (robot.xml class "collision")
#: The default pendulum (DESIGN.md "The pendulum"): rod 1.0 m as the Eurobench
#: Dysturbance impactor, ball radius 0.1 m, ball 6 kg against the 31.2 kg humanoid.
DEFAULT_ROD_LENGTH_M = 1.0
DEFAULT_BALL_RADIUS_M = 0.1
DEFAULT_BALL_MASS_KG = 6.0


#: Comparison robots whose scenes put the ball at the bottom of its swing with the impact
#: speed (instead of swinging it in) take it away this long afterwards [s]: a real
#: pendulum is caught after one hit. "Away" is this parking position, far outside [m].
BALL_WITHDRAW_S = 0.5
BALL_PARK_M = (0.0, 50.0, 5.0)


def ball_mass_scaled_to(robot_mass_kg: float) -> float:
    """The default ball's mass for another robot, in proportion to body mass [kg] (the
    cross-robot comparison: 6 kg for the 31.2 kg humanoid)."""
    return DEFAULT_BALL_MASS_KG * robot_mass_kg / coman.TOTAL_MASS


@dataclass(frozen=True)
class PendulumConfig:
    """Pendulum geometry for one scenario (SI units; DESIGN.md "The pendulum").

    drop_height_m: height of the ball centre above its lowest point at release [m];
    the impact speed is sqrt(2 g dh). Releases at most horizontal (dh <= L): above the
    pivot a rod-and-string pendulum would need a rod rigid under compression.
    azimuth_deg: direction the ball comes from, 0 = from +x (front), 90 = from +y (left).
    """

    drop_height_m: float
    ball_mass_kg: float = DEFAULT_BALL_MASS_KG
    ball_radius_m: float = DEFAULT_BALL_RADIUS_M
    rod_length_m: float = DEFAULT_ROD_LENGTH_M
    azimuth_deg: float = 0.0

    def __post_init__(self) -> None:
        for name in ("ball_mass_kg", "ball_radius_m", "rod_length_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ConfigError(f"{name}={value!r}: must be finite and > 0")
        if not (self.ball_radius_m < self.rod_length_m):
            raise ConfigError(
                f"ball_radius_m={self.ball_radius_m!r}: must be below rod_length_m="
                f"{self.rod_length_m!r} (the rod holds the ball by its centre)"
            )
        dh = self.drop_height_m
        if not (math.isfinite(dh) and 0.0 < dh <= self.rod_length_m):
            raise ConfigError(
                f"drop_height_m={dh!r}: allowed range (0, rod_length_m={self.rod_length_m}] "
                "(a release above the pivot's horizontal is not realisable)"
            )
        if not math.isfinite(self.azimuth_deg):
            raise ConfigError(f"azimuth_deg={self.azimuth_deg!r}: must be finite")

    @property
    def release_angle_rad(self) -> float:
        """Pendulum angle at release, away from the robot: acos(1 - dh / L)."""
        return math.acos(1.0 - self.drop_height_m / self.rod_length_m)

    @property
    def impact_speed_mps(self) -> float:
        """Ideal speed at the bottom of the swing, sqrt(2 g dh) [m/s]."""
        return math.sqrt(2.0 * GRAVITY_M_S2 * self.drop_height_m)

    @property
    def approach_direction(self) -> NDArray[np.float64]:
        """Unit vector from the robot towards where the ball comes from (horizontal)."""
        a = math.radians(self.azimuth_deg)
        return np.array([math.cos(a), math.sin(a), 0.0])


@dataclass(frozen=True)
class PendulumGeometry:
    """Where the pendulum ended up in the compiled model."""

    pivot_world: NDArray[np.float64]  # (3,)
    rest_ball_center_world: NDArray[np.float64]  # (3,) ball centre at the bottom of the swing
    hinge_axis_world: NDArray[np.float64]  # (3,) positive rotation swings the ball away
    approach_direction: NDArray[np.float64]  # (3,)
    release_angle_rad: float


def load_spec(path: Path) -> mujoco.MjSpec:
    """Parse a scene file, with an error that names the file."""
    path = Path(path)
    if not path.is_file():
        raise SceneError(f"scene file {path} does not exist")
    try:
        return mujoco.MjSpec.from_file(str(path))
    except Exception as err:  # mujoco raises ValueError with the parser's message
        raise SceneError(f"scene file {path} is not valid MJCF: {err}") from err


def compile_spec(spec: mujoco.MjSpec, path: Path) -> mujoco.MjModel:
    try:
        return spec.compile()
    except Exception as err:
        raise SceneError(f"scene file {path} does not compile: {err}") from err


def stance_data(model: mujoco.MjModel, stance: str) -> mujoco.MjData:
    """MjData at the stance's keyframe (`coman.STANCE_KEYS`), forward kinematics done."""
    if stance not in coman.STANCE_KEYS:
        raise ConfigError(f"stance={stance!r}: allowed values are {', '.join(coman.STANCE_KEYS)}")
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(coman.STANCE_KEYS[stance]).id)
    mujoco.mj_forward(model, data)
    return data


def _robot_surface_distance(
    model: mujoco.MjModel, origin: NDArray, direction: NDArray, stance: str
) -> float:
    """Distance from `origin` (outside the robot) along -direction to the robot's surface."""
    data = stance_data(model, stance)
    groups = np.zeros(6, dtype=np.uint8)
    groups[COLLISION_GROUP] = 1
    geomid = np.array([-1], dtype=np.int32)
    dist = mujoco.mj_ray(model, data, origin, -direction, groups, 0, -1, geomid)
    if dist < 0:
        raise SceneError("the pendulum's approach ray misses the robot: no contact surface")
    return float(dist)


def stance_com(model: mujoco.MjModel, stance: str) -> NDArray[np.float64]:
    """The robot's CoM [m] standing in `stance`."""
    return stance_data(model, stance).subtree_com[model.body(coman.BASE_BODY).id].copy()


def build_pendulum_model(
    config: PendulumConfig,
    scene_xml: Path = coman.SCENE_PENDULUM_XML,
    stance: str = coman.DEFAULT_STANCE,
) -> tuple[mujoco.MjModel, PendulumGeometry]:
    """Compile the pendulum scene for `config` with the robot in `stance`; returns the model
    and its geometry (the ball at rest touches the robot at its CoM height in that stance)."""
    spec = load_spec(scene_xml)
    for kind, name in (("body", PIVOT_BODY), ("joint", PENDULUM_HINGE), ("geom", BALL_GEOM)):
        if getattr(spec, kind)(name) is None:
            raise SceneError(f"scene file {scene_xml} has no {kind} named {name!r}")
    base = compile_spec(spec, scene_xml)
    com = stance_com(base, stance)
    d = config.approach_direction
    far = 3.0  # start the ray well outside the robot [m]
    origin = com + far * d
    surface = origin - _robot_surface_distance(base, origin, d, stance) * d
    rest = surface + (config.ball_radius_m + CONTACT_GAP_M) * d
    rest[2] = com[2]
    length = config.rod_length_m
    pivot = rest + np.array([0.0, 0.0, length])
    axis = np.cross(d, [0.0, 0.0, 1.0])  # positive rotation moves the ball along +d (away)

    spec.body(PIVOT_BODY).pos = pivot
    spec.joint(PENDULUM_HINGE).axis = axis
    ball = spec.geom(BALL_GEOM)
    ball.pos = [0.0, 0.0, -length]
    ball.size = [config.ball_radius_m, 0.0, 0.0]
    ball.mass = config.ball_mass_kg
    rod = spec.geom(ROD_GEOM)
    if rod is not None:
        rod.fromto = [0.0, 0.0, 0.0, 0.0, 0.0, -(length - config.ball_radius_m)]
    site = spec.site(BALL_SITE)
    if site is not None:
        site.pos = [0.0, 0.0, -length]
    model = compile_spec(spec, scene_xml)
    geometry = PendulumGeometry(
        pivot_world=pivot,
        rest_ball_center_world=rest,
        hinge_axis_world=axis,
        approach_direction=d,
        release_angle_rad=config.release_angle_rad,
    )
    return model, geometry
