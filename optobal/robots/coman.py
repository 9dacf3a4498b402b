"""The COMAN-like humanoid's facts in one place (names, springs, limits, gains).

Every element name used by the code is spelled here once; `tests/test_coman_model.py`
checks that the compiled MJCF agrees with these constants. Sources of the numbers:
`scenes/coman/README.md`.
"""

from __future__ import annotations

from optobal.paths import SCENES_DIR

ROBOT_DIR = SCENES_DIR / "coman"
ROBOT_XML = ROBOT_DIR / "robot.xml"
SCENE_PENDULUM_XML = ROBOT_DIR / "scene_pendulum.xml"

#: Standing postures, each a keyframe of robot.xml (docs/balance.md "Stances"): `zero`,
#: every joint 0 (paper 003 sec. V-A, the fixed-gain runs); `centred`, knees bent with the
#: CoM over the middle of the soles (sec. III-B, the blind strategy).
STANCE_KEYS = {"zero": "zero", "centred": "centred"}
#: The stance of the robot alone (worlds without a scenario: tests, recordings, calibration
#: default): centred, the posture with the most margin to both polygon edges.
DEFAULT_STANCE = "centred"
BASE_BODY = "pelvis"
TORSO_BODY = "torso"
CAMERA = "head_rgbd"
#: Physics time step [s]: robot.xml's <option timestep> (tests/world/test_coman_model.py).
PHYSICS_TIMESTEP_S = 0.001
#: Camera frame period [s]: 25 fps, the ASUS Xtion PRO Live of paper 003 (sec. V-A).
CAMERA_FRAME_PERIOD_S = 0.04
#: Physics steps per camera frame (40 at 1 kHz).
CAMERA_FRAME_STEPS = round(CAMERA_FRAME_PERIOD_S / PHYSICS_TIMESTEP_S)
IMU_SITE = "imu"
SIDES = ("r", "l")

#: The six series-elastic joints of each leg, hip to ankle.
LEG_JOINTS = ("hip_pitch", "hip_roll", "hip_yaw", "knee", "ankle_pitch", "ankle_roll")
#: Sagittal joints used by the 3-DoF double-support reduction of paper 003 (ankle, knee, hip).
SAGITTAL_JOINTS = ("ankle_pitch", "knee", "hip_pitch")
SEA_JOINTS = tuple(f"{s}_{j}" for s in SIDES for j in LEG_JOINTS)
WAIST_JOINTS = ("waist_pitch", "waist_roll", "waist_yaw")
ARM_JOINTS = tuple(
    f"{s}_{j}"
    for s in SIDES
    for j in ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow", "wrist_yaw")
)
SERVO_JOINTS = WAIST_JOINTS + ARM_JOINTS
#: All 25 link joints, in actuator order (SEA motors first, then the servos).
LINK_JOINTS = SEA_JOINTS + SERVO_JOINTS

MOTOR_SUFFIX = "_motor"
SPRING_SUFFIX = "_spring"


def motor_joint(link_joint: str) -> str:
    """Name of the rotor hinge (theta) that drives the SEA link joint `link_joint`."""
    return link_joint + MOTOR_SUFFIX


def spring_tendon(link_joint: str) -> str:
    """Name of the fixed tendon theta - q that models the SEA spring of `link_joint`."""
    return link_joint + SPRING_SUFFIX


def is_sagittal(link_joint: str) -> bool:
    return link_joint.split("_", 1)[1] in ("hip_pitch", "knee", "ankle_pitch")


# --- SEA parameters (paper 003 eq. 1-2; README gives the sources) ---------------------
K_SAGITTAL = 395.0  # spring stiffness of hip/knee/ankle pitch SEAs [N m/rad] (COMAN)
K_LATERAL = 1000.0  # leg roll/yaw springs, stiffer than sagittal (our choice) [N m/rad]
ROTOR_INERTIA = 0.1387  # reflected motor inertia J [kg m^2] (COMAN SEA)
ROTOR_DAMPING = 1.0  # motor viscous damping D [N m s/rad] (assumed)
TAU_MAX_SAGITTAL = 55.0  # peak motor torque of sagittal leg drives [N m]
TAU_MAX_LATERAL = 40.0  # peak motor torque of leg roll/yaw drives [N m]


def spring_stiffness(link_joint: str) -> float:
    return K_SAGITTAL if is_sagittal(link_joint) else K_LATERAL


def torque_limit(link_joint: str) -> float:
    return TAU_MAX_SAGITTAL if is_sagittal(link_joint) else TAU_MAX_LATERAL


# --- Feet ----------------------------------------------------------------------------
FOOT_BODY = {s: f"{s}_foot" for s in SIDES}
SOLE_GEOM = {s: f"{s}_sole" for s in SIDES}
SOLE_SITE = {s: f"{s}_sole_center" for s in SIDES}
ANKLE_FT_SITE = {s: f"{s}_ankle_ft" for s in SIDES}
ANKLE_FORCE_SENSOR = {s: f"{s}_ankle_force" for s in SIDES}
ANKLE_TORQUE_SENSOR = {s: f"{s}_ankle_torque" for s in SIDES}
FOOT_LENGTH = 0.20  # sole length [m]
FOOT_WIDTH = 0.10  # sole width [m]
TOE_FROM_ANKLE = 0.13  # toe edge ahead of the ankle axis [m]
HEEL_FROM_ANKLE = 0.07  # heel edge behind the ankle axis [m]
ANKLE_HEIGHT = 0.09  # ankle axis above the sole [m]

# --- Whole robot (targets from DESIGN.md / paper 003 section V-A) ----------------------
TOTAL_MASS = 31.2  # [kg]
HEIGHT = 0.945  # [m]
HEAD_TOP_SITE = "head_top"
