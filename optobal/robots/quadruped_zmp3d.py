"""The paper-002 quadruped's facts in one place (scenes, names, masses, lengths, defaults).

Khorram & Moosavian 2015, Table 1; sources of every number: `scenes/quadruped_zmp3d/
README.md`. `tests/world/test_robot_facts_quadruped_zmp3d.py` checks these constants
against the compiled MJCF. The planner's model of the robot
(`optobal.controllers.quadruped_zmp3d.params.RobotGeometry`) takes its defaults from here.
"""

from __future__ import annotations

import math

from optobal.paths import SCENES_DIR
from optobal.robots import coman

ROBOT = "quadruped_zmp3d"

SCENE_DIR = SCENES_DIR / ROBOT
#: The robot alone (floating base, 12 position servos, keyframe `HOME_KEY`).
ROBOT_XML = SCENE_DIR / "robot.xml"
#: The robot on a plane floor.
SCENE_FLAT_XML = SCENE_DIR / "scene_flat.xml"
#: The robot on a placeholder height field `TERRAIN_HFIELD` (filled from a terrain
#: function before compiling, `optobal.controllers.quadruped_zmp3d.scene`).
SCENE_TERRAIN_XML = SCENE_DIR / "scene_terrain.xml"

# MJCF names (robot.xml uses exactly these).
#: The trunk: a 0.8 x 0.3 x 0.15 m box carrying the four hips at its corners.
BASE_BODY = "base"
#: Its free joint.
ROOT_JOINT = "root"
#: Each foot under its hip, body CoM 0.7 m up.
HOME_KEY = "home"
#: The head RGB-D camera of the cross-robot comparison (robot.xml, at the trunk's front): the
#: humanoid's intrinsics and rate (`coman.CAMERA`, `coman.CAMERA_FRAME_PERIOD_S`).
CAMERA = "head_rgbd"
#: The height field (and its geom) of scene_terrain.xml.
TERRAIN_HFIELD = "terrain"
#: Paper leg numbering 1..4 (Fig. 6 colours: left front, left hind, right hind, right
#: front), so the trot diagonals are legs 1-3 and 2-4; index i is paper leg i + 1.
LEG_NAMES: tuple[str, str, str, str] = ("lf", "lh", "rh", "rf")
#: The three hinges of a leg in actuator order (hip pitch about y, hip roll about x,
#: knee about y); each has a position servo of the same name. The chain from the trunk
#: runs hip roll -> hip pitch -> knee (robot.xml; why: `optobal.controllers.
#: quadruped_zmp3d.kinematics`).
JOINT_ROLES: tuple[str, str, str] = ("hip_pitch", "hip_roll", "knee")


def joint_name(leg: int, role: str) -> str:
    """MJCF name of one leg joint (and of its actuator), e.g. ``lf_hip_pitch``."""
    return f"{LEG_NAMES[leg]}_{role}"


def foot_site_name(leg: int) -> str:
    """MJCF name of the site at the centre of the foot sphere of ``leg``."""
    return f"{LEG_NAMES[leg]}_foot"


def thigh_body_name(leg: int) -> str:
    return f"{LEG_NAMES[leg]}_thigh"


def shank_body_name(leg: int) -> str:
    return f"{LEG_NAMES[leg]}_shank"


#: The 12 leg joints (= actuators) in paper order, leg by leg.
JOINT_NAMES: tuple[str, ...] = tuple(joint_name(leg, r) for leg in range(4) for r in JOINT_ROLES)

# Masses and lengths (Table 1).
#: Body mass m [kg].
BODY_MASS_KG = 10.0
#: Body length, width, height L_b, W_b, h_b [m].
BODY_LENGTH_M = 0.8
BODY_WIDTH_M = 0.3
BODY_HEIGHT_M = 0.15
#: Thigh l_1, m_1 and its CoM l_c1 from the hip [m, kg, m].
THIGH_LENGTH_M = 0.4
THIGH_MASS_KG = 0.1
THIGH_COM_M = 0.2
#: Shank l_2 (knee axis to foot-sphere centre), m_2, CoM l_c2 from the knee.
SHANK_LENGTH_M = 0.6
SHANK_MASS_KG = 0.1
SHANK_COM_M = 0.3
#: Deepest knee fold [rad]: the knee joint's range is [-KNEE_FOLD_LIMIT_RAD, 0]
#: (robot.xml; ours, the paper's hardware knee of Fig. 14 reaches -2.2 rad). With it
#: the hip-foot distance cannot fall below sqrt(l1^2 + l2^2 + 2 l1 l2 cos 2.3) = 0.45 m.
KNEE_FOLD_LIMIT_RAD = 2.3
#: Largest hip-to-foot-centre distance plans may use, as a fraction of the straight leg
#: (keeps the knee off its singular straight pose; 0.95 m).
REACH_FRACTION = 0.95
#: Height scale of eq. 35 for the contact trot (beyond the paper, terrain
#: "profile-scaled"): the paper's only hardware trot climbed a 10 deg slope, so the
#: profile's mean slope, 2.17 m over 2.6 m (39.8 deg), is scaled to tan(10 deg):
#: 0.211. The feed-forward servo trot is the paper's hardware scheme.
PROFILE_SCALE = math.tan(math.radians(10.0)) / (2.17 / 2.6)
#: Foot sphere radius [m] (ours: point-like feet as in the paper's model).
FOOT_RADIUS_M = 0.02
#: Total mass [kg]: body and four legs (the 1 g hip links between the two hip hinges
#: are left out, 0.04 %). Written as `RobotGeometry.total_mass_kg` computes it.
TOTAL_MASS_KG = BODY_MASS_KG + 4.0 * (THIGH_MASS_KG + SHANK_MASS_KG)
#: Planned height of the body CoM above the ground [m]: omega = h / g = 0.0714 s^2
#: of eq. 36.
STANCE_HEIGHT_M = 0.7
#: Half-extents of the base box [m] (where the ball meets the trunk).
BASE_HALF_EXTENTS_M: tuple[float, float, float] = (
    BODY_LENGTH_M / 2.0,
    BODY_WIDTH_M / 2.0,
    BODY_HEIGHT_M / 2.0,
)

# Disturbance defaults (the scenario's, `optobal.runs.disturbance` vocabulary).
#: The humanoid's 6 kg ball (`optobal.sim.scene.DEFAULT_BALL_MASS_KG`) scaled to this
#: robot's mass, `optobal.sim.scene.ball_mass_scaled_to(TOTAL_MASS_KG)` = 2.08 kg (the
#: facts test checks that they agree), on the humanoid's 1 m rod.
BALL_MASS_KG = 6.0 * TOTAL_MASS_KG / coman.TOTAL_MASS
#: Default drop height [m]: the humanoid's "moderate" level, paper 003 reading A
#: (impact at 1.6 m/s), as for the other comparison robots.
DEFAULT_DROP_HEIGHT_M = 0.13
#: Default push impulse [N s]: the humanoid's ~9 N s limit scaled by mass (10.8 / 31.2)
#: -> 3 N s, i.e. 0.28 m/s for the 10.8 kg robot.
DEFAULT_PUSH_IMPULSE_N_S = 3.0

# The vision-triggered variant of the cross-robot comparison (issue 20, ours:
# `optobal.controllers.quadruped_zmp3d.vision` and `.ball_release`).
#: The swing release holds the ball at its release angle this long after hanging it [s]:
#: the head camera's background model learns the scene with the held ball from these
#: 7-8 frames of 40 ms (the perception needs >= 0.2 s of them).
BALL_HOLD_S = 0.3
#: The lean's static ZMP stays this far inside the support polygon's edge [m]: the
#: planner's point mass sits 15-18 mm off the real CoM (the legs' 0.8 kg, measured in the
#: trot, docs/controllers/quadruped_zmp3d.md) and the feet are 2 cm spheres; 5 cm covers
#: both with room for the servos' lag.
LEAN_MARGIN_M = 0.05
#: The lean is reached when the base (the planner's point mass) is within this of its
#: target [m]: the humanoid's `lean_reached_m` (t_res calibration, `vision.calibrate`).
LEAN_REACHED_M = 0.01
#: The calibration gives up when the lean is not reached within this time [s].
LEAN_CALIBRATION_WINDOW_S = 3.0
#: The shifted ZMP reference holds the lean until this long after the predicted impact,
#: then returns to nominal [s]: the optimal tracking previews the return, and the CoG
#: starts back ~0.5 s before it (measured on the step response, Q = 1, R = 1e-6).
LEAN_HOLD_AFTER_IMPACT_S = 1.0
#: The feet's CoP after the impact is followed this long [s] (the protocol's 1.5 s).
COP_WINDOW_S = 1.5
#: Effective stiffness K_s of paper 003's eq. 12 at the trunk's front [N/m]: the
#: standing robot's measured contact with the protocol's moderate ball (3.46 kg) lasts
#: t_c = 0.11 s, a half period of the ball on that spring, K_s = m (pi / t_c)^2. Eq. 14
#: then asks for a lean past the support's edge at every protocol level (it would take
#: K_s < 305 N/m at the lowest level to stay inside), so the lean is the clamp.
IMPACT_STIFFNESS_N_PER_M = 2.8e3
