"""The paper-000 quadruped's facts in one place (scene files, names, masses, lengths).

The Spotmini-like robot of paper 000's Table I, rebuilt in `scenes/quadruped_decoupling/`
(its README gives the source of every number). Every MJCF name the code uses is spelled
here once; `tests/world/test_robot_facts_quadruped_decoupling.py` checks these constants
against the compiled model. The controller's own parameter sets (Table I-III as
dataclasses) are `optobal.controllers.quadruped_decoupling.params`, with these defaults.
"""

from __future__ import annotations

from optobal.paths import SCENES_DIR
from optobal.robots import coman

ROBOT = "quadruped_decoupling"

# ---- scene files --------------------------------------------------------------------
SCENE_DIR = SCENES_DIR / ROBOT
ROBOT_XML = SCENE_DIR / "robot.xml"  # the robot alone (no floor, no light)
SCENE_XML = SCENE_DIR / "scene.xml"  # the robot on a flat floor: the trot of sec. 4
SCENE_PENDULUM_XML = SCENE_DIR / "scene_pendulum.xml"  # the same plus the parked pendulum

# ---- names (robot.xml) --------------------------------------------------------------
TRUNK_BODY = "trunk"  # root body, origin at the trunk's CoM (the paper's {B} origin)
TRUNK_COLLISION_GEOM = "trunk_collision"  # the box the pendulum ball hits
ROOT_JOINT = "root"  # the trunk's free joint
HOME_KEY = "home"  # balanced posture of Fig. 1: CMPG over MP, feet at their nominal ^B O_f
#: The head RGB-D camera of the cross-robot comparison (robot.xml, at the trunk's front): the
#: humanoid's intrinsics and rate (`coman.CAMERA`, `coman.CAMERA_FRAME_PERIOD_S`).
CAMERA = "head_rgbd"
START_KEY = "trot_start"  # sec. 4.1: "CMPG is 0.03 m ahead of MP initially"
IMU_SITE = "imu"  # at the trunk origin
IMU_QUAT_SENSOR = "imu_quat"  # framequat of the imu site
IMU_GYRO_SENSOR = "imu_gyro"  # gyro of the imu site (trunk axes)
#: Paper leg numbering (sec. 2.2): leg 1 left front, 2 right front, 3 right hind, 4 left hind.
LEG_NAMES: tuple[str, str, str, str] = ("lf", "rf", "rh", "lh")
#: The three hinges of a leg, hip to foot (sec. 2.2: "hip roll, hip pitch, knee pitch").
JOINT_ROLES: tuple[str, str, str] = ("hip_roll", "hip_pitch", "knee")
#: Leg link bodies, hip to foot, each named ``{leg}_{link}``.
LINK_BODIES: tuple[str, str, str] = ("hip", "upper_leg", "lower_leg")


def joint_name(leg: int, role: str) -> str:
    """MJCF name of a leg joint and of the motor that drives it, e.g. ``lf_knee``."""
    return f"{LEG_NAMES[leg]}_{role}"


def link_body_name(leg: int, link: str) -> str:
    """MJCF name of a leg link body, e.g. ``lf_lower_leg``."""
    return f"{LEG_NAMES[leg]}_{link}"


def foot_site_name(leg: int) -> str:
    """Site at the centre of the foot sphere of ``leg`` (its touch-sensor volume too)."""
    return f"{LEG_NAMES[leg]}_foot"


def foot_geom_name(leg: int) -> str:
    """The foot sphere of ``leg`` (its collision geom with the floor)."""
    return f"{LEG_NAMES[leg]}_foot"


def touch_sensor_name(leg: int) -> str:
    """The touch sensor of ``leg``'s foot."""
    return f"{LEG_NAMES[leg]}_foot_touch"


#: Every leg joint (and motor), paper leg order, hip roll to knee within a leg.
JOINT_NAMES: tuple[str, ...] = tuple(joint_name(leg, r) for leg in range(4) for r in JOINT_ROLES)

# ---- masses [kg] (Table I) ----------------------------------------------------------
TOTAL_MASS_KG = 45.0  # Table I "mass of robot"; the model's masses sum to it exactly
HIP_MASS_KG = 0.5  # Table I, the hip roll link (between roll and pitch axes)
UPPER_LEG_MASS_KG = 0.3  # Table I
LOWER_LEG_MASS_KG = 0.137  # Table I, foot included
#: The trunk: the total less four legs of 0.937 kg (legs 8.3 %, sec. 4.1 "eight percent").
TRUNK_MASS_KG = 41.252

# ---- lengths [m] (Table I unless stated) --------------------------------------------
L0_M = 0.1172  # hip roll axis to hip pitch axis, sideways
L1_M = 0.3681  # upper leg, hip pitch to knee
L2_M = 0.3525  # lower leg, knee to foot-sphere centre
FOOT_RADIUS_M = 0.0351  # foot sphere
COM_HEIGHT_M = 0.599  # "initial height of CoM": the trunk CoM above the floor in `home`
#: "Distance from hip to CoM": the hip roll axes at (+-x, +-y, -z) from the trunk CoM
#: (that the hips are 0.0085 m *below* the CoM is our reading).
HIP_OFFSET_M: tuple[float, float, float] = (0.3359, 0.0528, 0.0085)
#: Trunk box half-extents (robot.xml, 0.80 x 0.20 x 0.15 m, our choice: spans the hips):
#: where the pendulum ball touches the trunk.
TRUNK_HALF_EXTENTS_M: tuple[float, float, float] = (0.40, 0.10, 0.075)

# ---- motors (Table I) ---------------------------------------------------------------
TORQUE_LIMIT_N_M = 230.0  # "maximum motor torque" (ctrlrange and forcerange)
SPEED_LIMIT_RAD_S = 21.0  # "maximum motor rotating speed" (enforced by the controller)
TIMESTEP_S = 0.001  # Table III control period 1 ms; physics at the same rate

# ---- the pendulum ball (a scenario value; the scene holds no mass) ------------------
#: The humanoid's default ball (``optobal.sim.scene.DEFAULT_BALL_MASS_KG``, 6 kg for the
#: 31.2 kg COMAN), restated here because `robots` sits below `sim`; the facts test checks
#: that BALL_MASS_KG is ``ball_mass_scaled_to(TOTAL_MASS_KG)`` exactly.
HUMANOID_BALL_MASS_KG = 6.0
#: Default ball: the humanoid's, scaled to this robot's body mass: 6 x 45 / 31.2 = 8.65 kg.
BALL_MASS_KG = HUMANOID_BALL_MASS_KG * TOTAL_MASS_KG / coman.TOTAL_MASS
#: Rod (pivot to ball centre) and ball radius of scene_pendulum.xml: the humanoid scene's
#: default pendulum (DESIGN.md "The pendulum"); a scenario may ask for others.
SCENE_ROD_LENGTH_M = 1.0
SCENE_BALL_RADIUS_M = 0.1
