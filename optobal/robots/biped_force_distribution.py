"""Facts of paper 004's biped (``scenes/biped_force_distribution``): files, names, sizes.

A 14-axis, 21.446 kg position-controlled biped (Fujimoto and Kawamura, AMC 1998),
rebuilt from the paper's text, Table 1 and Fig. 2; the scene's README gives the source of
every number. Checked against the compiled model by
``tests/world/test_robot_facts_biped_force_distribution.py``.
"""

from __future__ import annotations

from optobal.paths import SCENES_DIR
from optobal.robots import coman

#: Registry name of the robot (the ``robot`` column of every row).
ROBOT = "biped_force_distribution"
#: Its scene folder: the robot alone, on a floor, and on a floor beside the pendulum.
ROBOT_DIR = SCENES_DIR / ROBOT
ROBOT_XML = ROBOT_DIR / "robot.xml"
SCENE_XML = ROBOT_DIR / "scene.xml"
SCENE_PENDULUM_XML = ROBOT_DIR / "scene_pendulum.xml"

#: Root body (free joint); its subtree is the whole robot, so its subtree CoM is the CoM.
TRUNK_BODY = "trunk"
#: Keyframe of the standing posture: double support, knees bent 0.6 rad, trunk upright.
HOME_KEY = "home"
#: The head RGB-D camera of the cross-robot comparison (robot.xml, at the head's front): the
#: humanoid's intrinsics and rate (`coman.CAMERA`, `coman.CAMERA_FRAME_PERIOD_S`).
CAMERA = "head_rgbd"
#: The two feet, in the order of the foot wrench u = [f_R, n_R, f_L, n_L] (paper eq. 4-5).
FEET = ("right", "left")
#: Six hinges per leg, trunk to foot (paper sec. 2: "6 joints for each leg"); a leg
#: joint is named ``<side>_<joint>``.
LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
#: One hinge per arm (paper sec. 2: "The freedom of arms is 1 for each arm").
ARM_JOINTS = ("right_shoulder_pitch", "left_shoulder_pitch")
#: Attitude (a framequat standing in for the integrated gyro) and the gyro of the IMU.
IMU_QUAT_SENSOR = "imu_quat"
IMU_GYRO_SENSOR = "imu_gyro"
#: Geom group of the robot's collision geoms (robot.xml class "collision"): the rays that
#: find where a push or the ball strikes see only these.
COLLISION_GROUP = 3

#: Total mass [kg]: Table 1's m (the text says "about 20 kg"); the model's masses sum to it.
TOTAL_MASS_KG = 21.446
#: Height in the zero pose, sole to head top [m]: Fig. 2's label "1211".
HEIGHT_M = 1.211
#: Sole box [m]: sec. 4 "the length of foot is 0.18 m"; the width 0.10 m is ours.
SOLE_LENGTH_M = 0.18
SOLE_WIDTH_M = 0.10
#: Sole centres at y = +-0.105 m: sec. 4's lateral support bound +-0.155 m = 0.105 + 0.05.
SOLE_Y_M = 0.105
#: The default ball [kg]: the humanoid's 6 kg ball (``optobal.sim.scene``'s
#: DEFAULT_BALL_MASS_KG, for its 31.2 kg) scaled to this robot's mass, as
#: ``optobal.sim.scene.ball_mass_scaled_to`` computes it: 6 x 21.446 / 31.2 = 4.124 kg.
DEFAULT_BALL_MASS_KG = 6.0 * TOTAL_MASS_KG / coman.TOTAL_MASS


def leg_joint(side: str, joint: str) -> str:
    """Name of a leg hinge (and of its motor): ``right_knee``."""
    return f"{side}_{joint}"


def sole_site(side: str) -> str:
    """Site at the sole centre, on the sole plane: where a foot's wrench is taken."""
    return f"{side}_sole"


def sole_geom(side: str) -> str:
    """The foot's contact box."""
    return f"{side}_sole"


def ankle_site(side: str) -> str:
    """Frame of the ankle force/torque sensor (at the ankle axes, on the foot body)."""
    return f"{side}_ankle_ft"


def foot_body(side: str) -> str:
    """The body below the ankle sensor."""
    return f"{side}_foot"


def ankle_force_sensor(side: str) -> str:
    return f"{side}_ankle_force"


def ankle_torque_sensor(side: str) -> str:
    return f"{side}_ankle_torque"
