"""Whole trot plan (footholds, CoG, swing paths, body attitude) and its joint targets.

``plan_trot`` strings the pure planners together (paper Fig. 3): footholds -> 3D ZMP
reference -> optimal CoG path -> swing paths -> inverse kinematics. The body is kept
level in roll and yaw; its pitch follows the terrain's mean slope under the body (the
paper chooses the body attitude by an algorithm it does not describe).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gait import CogPlan, FootstepPlan, Timeline, plan_cog, plan_trot_footholds
from .kinematics import rpy_to_matrix, whole_body_ik
from .params import GaitParams, RobotGeometry
from .swing import SwingPath, plan_swing
from .terrain import Terrain

# Half-length of the window over which the body pitch averages the terrain slope [m]:
# the hip spacing (0.4 m each side), so the body lies parallel to the ground under it.
PITCH_WINDOW_M = 0.4


def terrain_pitch_rad(terrain: Terrain, x_m: float, y_m: float) -> float:
    """Body pitch [rad] parallel to the least-squares slope of the terrain over
    x_m +- PITCH_WINDOW_M (negative = nose up, rotation about +y)."""
    xs = x_m + np.linspace(-PITCH_WINDOW_M, PITCH_WINDOW_M, 41)
    zs = terrain.height(xs, np.full_like(xs, y_m))
    slope = np.polyfit(xs - x_m, zs, 1)[0]
    return -float(np.arctan(slope))


@dataclass(frozen=True)
class TrotPlan:
    terrain: Terrain
    geometry: RobotGeometry
    gait: GaitParams
    footsteps: FootstepPlan
    cog: CogPlan
    swings: tuple[dict[int, SwingPath], ...]  # per step: leg -> swing path

    @property
    def timeline(self) -> Timeline:
        return Timeline(self.gait.dwell_s, self.gait.step_time_s, self.footsteps.n_steps)

    def foot_contacts_m(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Planned foot contact points (4, 3) at t and which feet are in stance (4,)."""
        tl = self.timeline
        k = tl.step_index(t)
        if k == 0:
            idx = 0 if t < tl.dwell_s else self.footsteps.n_steps
            return self.footsteps.footholds[idx].copy(), np.ones(4, dtype=bool)
        feet = self.footsteps.footholds[k - 1].copy()
        stance = np.ones(4, dtype=bool)
        for leg, path in self.swings[k - 1].items():
            feet[leg] = path(t)
            stance[leg] = False
        return feet, stance

    def foot_centres_m(self, t: float) -> np.ndarray:
        """Planned foot-sphere centres (4, 3): contact point + radius along the terrain
        normal (exact for a locally planar terrain)."""
        feet, _ = self.foot_contacts_m(t)
        grad = self.terrain.gradient(feet[:, 0], feet[:, 1])
        normal = np.column_stack([-grad[:, 0], -grad[:, 1], np.ones(4)])
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        return feet + self.geometry.foot_radius_m * normal

    def base_pose(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Planned base position (3,) [m] and rotation matrix (3, 3) at t."""
        p, _, _ = self.cog.state_at(t)
        pitch = terrain_pitch_rad(self.terrain, float(p[0]), float(p[1]))
        return p, rpy_to_matrix(np.array([0.0, pitch, 0.0]))

    def joint_targets(self, t: float) -> np.ndarray:
        """Joint angles (12,) [rad] of the plan at t (legs in paper order)."""
        p, rot = self.base_pose(t)
        return whole_body_ik(p, rot, self.foot_centres_m(t), self.geometry)


def plan_trot(
    terrain: Terrain,
    geometry: RobotGeometry | None = None,
    gait: GaitParams | None = None,
    footsteps: FootstepPlan | None = None,
    check_every_s: float = 0.01,
) -> TrotPlan:
    """Plan a trot over ``terrain`` and check it kinematically.

    Raises ValueError if a step is longer than the leg reach, if no swing path clears
    the terrain, or if any foot leaves the leg's workspace along the plan.
    """
    geometry = geometry or RobotGeometry()
    gait = gait or GaitParams()
    if footsteps is None:
        footsteps = plan_trot_footholds(terrain, geometry, gait)
    cog = plan_cog(footsteps, gait)
    tl = Timeline(gait.dwell_s, gait.step_time_s, footsteps.n_steps)
    swings: list[dict[int, SwingPath]] = []
    for k, pair in enumerate(footsteps.swing_pairs, start=1):
        t0 = tl.step_start_s(k)
        swings.append(
            {
                leg: plan_swing(
                    footsteps.footholds[k - 1, leg],
                    footsteps.footholds[k, leg],
                    t0,
                    t0 + gait.step_time_s,
                    terrain,
                    gait.swing_height_m,
                    gait.min_clearance_m,
                )
                for leg in pair
            }
        )
    plan = TrotPlan(terrain, geometry, gait, footsteps, cog, tuple(swings))
    for t in np.arange(0.0, tl.duration_s + 1e-9, check_every_s):
        try:
            plan.joint_targets(float(t))
        except ValueError as exc:
            raise ValueError(f"infeasible footstep plan at t = {t:.2f} s: {exc}") from None
    return plan
