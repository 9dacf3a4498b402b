"""The DYROS-RED-like biped's facts in one place (paper 001: names, masses, lengths, ball).

Every element name the code uses is spelled here once; `tests/world/
test_robot_facts_biped_efsm.py` checks these constants against the compiled MJCF. Sources
of the numbers: `scenes/biped_efsm/README.md` and paper 001 sec. V-A.
"""

from __future__ import annotations

from optobal.paths import SCENES_DIR

ROBOT = "biped_efsm"

# --- files -----------------------------------------------------------------------------
SCENE_DIR = SCENES_DIR / "biped_efsm"
#: The robot alone (Pinocchio builds its model from this file).
ROBOT_XML = SCENE_DIR / "robot.xml"
#: The scenes by name: flat floor (forward walking, the push), Experiment #2's obstacle,
#: the cross-robot ball pendulum (its ball set from the scenario when loaded).
SCENE_XML = {
    "flat": SCENE_DIR / "scene.xml",
    "obstacle": SCENE_DIR / "scene_obstacle.xml",
    "pendulum": SCENE_DIR / "scene_pendulum.xml",
}

# --- the robot (paper 001 sec. V-A) ------------------------------------------------------
#: Total mass [kg]: paper 001 sec. V-A (the model's segments sum to it exactly).
ROBOT_MASS_KG = 89.6
#: Height, soles to the top of the cover with straight legs [m]: paper 001 sec. V-A.
ROBOT_HEIGHT_M = 1.43
#: Foot sole length and width [m]: paper 001 sec. V-A.
FOOT_LENGTH_M = 0.30
FOOT_WIDTH_M = 0.15
#: Lateral distance of the two sole centres in the home pose [m] (hips +-0.105 m).
NOMINAL_FOOT_SPACING_M = 0.21
#: Standing CoM height above the soles in the home pose [m] (README: 0.948 m): where the
#: ball centre rests, so that it hits the upper body at the CoM height.
STANDING_COM_HEIGHT_M = 0.95
#: Half depth and half width of the upper body's collision box [m] (robot.xml): the ball
#: at rest touches this box's face toward where it comes from.
UPPER_BODY_HALF_DEPTH_M = 0.15
UPPER_BODY_HALF_WIDTH_M = 0.19

SIDES = ("right", "left")
#: The six joints of a leg, hip to ankle (paper 001 sec. V-A, Fig. 5).
LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
#: The 12 actuated joints, right leg first: also the actuator order of robot.xml.
JOINTS = tuple(f"{side}_{j}" for side in SIDES for j in LEG_JOINTS)
#: The floating base: pelvis, torso and cover are one body (no arms, 12 DoF).
UPPER_BODY = "upper_body"
#: The standing keyframe of robot.xml (knees bent 0.70 rad).
HOME_KEY = "home"
#: The head RGB-D camera of the cross-robot comparison (robot.xml, at the head's front): the
#: humanoid's intrinsics and rate (`coman.CAMERA`, `coman.CAMERA_FRAME_PERIOD_S`).
CAMERA = "head_rgbd"
IMU_QUAT_SENSOR = "imu_quat"

# --- props ---------------------------------------------------------------------------
OBSTACLE_GEOM = "obstacle"
PENDULUM_PIVOT_BODY = "pendulum_pivot"
PENDULUM_JOINT = "pendulum_hinge"
PENDULUM_BODY = "pendulum"
BALL_GEOM = "ball"
ROD_GEOM = "pendulum_rod"
BALL_SITE = "ball_center"

# --- the ball pendulum's defaults (scenario fields) -------------------------------------
#: The humanoid's 6 kg ball scaled to this robot's body mass (`optobal.sim.scene.
#: ball_mass_scaled_to`: 6 x 89.6 / 31.2 = 17.23 kg), rounded to 0.1 kg as paper 001's
#: results were generated (docs/results_paper001.md): the numbers stay identical.
DEFAULT_BALL_MASS_KG = 17.2
#: Ball radius [m], as paper 001's results used (about the humanoid's 0.1 m ball scaled
#: by height, 0.1 x 1.43 / 0.945 = 0.15 m).
DEFAULT_BALL_RADIUS_M = 0.15
#: Rod length, pivot to ball centre [m]: DESIGN.md's 1 m rod.
DEFAULT_ROD_LENGTH_M = 1.0


def sole_site(side: str) -> str:
    """The site at the centre of a sole."""
    return f"{side}_sole"


def ankle_site(side: str) -> str:
    """The site of an ankle F/T sensor (between ankle and foot)."""
    return f"{side}_ankle_ft"


def foot_body(side: str) -> str:
    return f"{side}_foot"


def foot_geom(side: str) -> str:
    """A sole's collision box."""
    return f"{side}_foot_collision"


def ankle_force_sensor(side: str) -> str:
    return f"{side}_ankle_force"


def ankle_torque_sensor(side: str) -> str:
    return f"{side}_ankle_torque"


def other_side(side: str) -> str:
    if side not in SIDES:
        raise ValueError(f"side must be one of {SIDES}, got {side!r}")
    return SIDES[1 - SIDES.index(side)]
