"""Paper 002 (Khorram & Moosavian 2015): 3D-ZMP stable trot of a quadruped over
uneven terrain. Pure planners (terrain, ZMP, optimal CoG tracking, footholds, swing
splines, tumbling moments, leg IK) plus a feed-forward MuJoCo trot.

See docs/controllers/quadruped_zmp3d.md.
"""

from .cog import CogPlan, plan_cog, plan_cog_ground
from .footholds import (
    FootstepPlan,
    max_step_length_m,
    plan_trot_footholds,
    stance_pair,
    validate_footstep_plan,
)
from .kinematics import leg_forward_kinematics, leg_inverse_kinematics, whole_body_ik
from .params import GaitParams, RobotGeometry
from .stability import point_mass_tumbling_moment, tumbling_moment
from .swing import SwingPath, clamped_spline, plan_swing, swing_waypoints
from .terrain import TERRAINS, Terrain, eq35_height, make_terrain
from .trot import TrotPlan, plan_trot
from .zmp import (
    TrackingSolution,
    cart_table_matrices,
    omega_from_state,
    optimal_zmp_tracking,
    zmp_from_cog,
)
from .zmp_reference import (
    SwitchingPoint,
    Timeline,
    ZmpReference,
    diagonal_switching_point,
    switching_point,
    zmp_reference,
)

__all__ = [
    "TERRAINS",
    "CogPlan",
    "FootstepPlan",
    "GaitParams",
    "RobotGeometry",
    "SwingPath",
    "SwitchingPoint",
    "Terrain",
    "Timeline",
    "TrackingSolution",
    "TrotPlan",
    "ZmpReference",
    "cart_table_matrices",
    "clamped_spline",
    "diagonal_switching_point",
    "eq35_height",
    "leg_forward_kinematics",
    "leg_inverse_kinematics",
    "make_terrain",
    "max_step_length_m",
    "omega_from_state",
    "optimal_zmp_tracking",
    "plan_cog",
    "plan_cog_ground",
    "plan_swing",
    "plan_trot",
    "plan_trot_footholds",
    "point_mass_tumbling_moment",
    "stance_pair",
    "swing_waypoints",
    "switching_point",
    "tumbling_moment",
    "validate_footstep_plan",
    "whole_body_ik",
    "zmp_from_cog",
    "zmp_reference",
]
