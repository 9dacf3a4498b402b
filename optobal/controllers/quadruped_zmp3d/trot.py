"""Whole trot plan (footholds, CoG, swing paths, body attitude) and its joint targets.

``plan_trot`` strings the pure planners together (paper Fig. 3): footholds -> 3D ZMP
reference -> optimal CoG path -> swing paths -> inverse kinematics. The body is kept
level in roll and yaw (roll: Table 2's adjustment, optional); its pitch is parallel to
the support (``TrotPlan.pitch_at``; the paper chooses the body attitude by an algorithm
it does not describe).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .cog import CogPlan, _smoothstep5, plan_cog, plan_cog_ground
from .footholds import FootstepPlan, plan_trot_footholds
from .kinematics import feet_in_hip_frames, rpy_to_matrix, whole_body_ik, workspace_margin_m
from .params import GaitParams, RobotGeometry
from .swing import SwingPath, plan_swing
from .terrain import Terrain
from .zmp_reference import Timeline

#: CoG planning methods: the paper's 3D ZMP (eq. 12-28), or the ZMP on the ground plane
#: z = 0 with a prescribed CoG height (Kalakrishnan et al., the paper's ref. 13).
METHODS: tuple[str, str] = ("zmp3d", "zmp-ground")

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


def foothold_pitch_rad(stance: np.ndarray) -> float:
    """-atan((mean front z - mean hind z) / (mean front x - mean hind x)) of a stance
    (4, 3) in paper leg order (front: legs 1, 4; hind: legs 2, 3) [rad]."""
    front = stance[[0, 3]].mean(axis=0)
    hind = stance[[1, 2]].mean(axis=0)
    return -float(np.arctan2(front[2] - hind[2], front[0] - hind[0]))


@dataclass(frozen=True)
class TrotPlan:
    terrain: Terrain
    geometry: RobotGeometry
    gait: GaitParams
    footsteps: FootstepPlan
    cog: CogPlan
    swings: tuple[dict[int, SwingPath], ...]  # per step: leg -> swing path
    method: str = "zmp3d"
    # Table 2 method 3: per-step body roll amplitude [rad], applied as
    # roll_k sin^2(pi tau) over step k (tau its phase): zero at every switching time.
    roll_rad: tuple[float, ...] = ()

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
        normal (exact for a locally planar terrain).

        A stance foot uses the normal at its foothold; a swinging foot blends the
        normals of its lift-off and landing footholds by the swing phase. (Reading the
        normal under a swinging foot would jump by up to 90 degrees where the foot
        passes over a step edge, and with it the joint targets: a kick.)
        """
        feet, stance = self.foot_contacts_m(t)
        tl = self.timeline
        k = tl.step_index(t)
        normals = self._normals(feet)
        if k > 0:
            for leg in np.flatnonzero(~stance):
                ends = np.array(
                    [self.footsteps.footholds[k - 1, leg], self.footsteps.footholds[k, leg]]
                )
                n0, n1 = self._normals(ends)
                w = float(np.clip((t - tl.step_start_s(k)) / tl.step_time_s, 0.0, 1.0))
                n = (1.0 - w) * n0 + w * n1
                normals[leg] = n / np.linalg.norm(n)
        return feet + self.geometry.foot_radius_m * normals

    def _normals(self, points: np.ndarray) -> np.ndarray:
        grad = self.terrain.gradient(points[:, 0], points[:, 1])
        normal = np.column_stack([-grad[:, 0], -grad[:, 1], np.ones(len(points))])
        return normal / np.linalg.norm(normal, axis=1, keepdims=True)

    def base_pose(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Planned base position (3,) [m] and rotation matrix (3, 3) at t."""
        p, _, _ = self.cog.state_at(t)
        return p, rpy_to_matrix(np.array([self.roll_at(t), self.pitch_at(t), 0.0]))

    def pitch_at(self, t: float) -> float:
        """Planned body pitch [rad]: parallel to the support, i.e. -atan of the slope
        from the mean hind to the mean front foothold (``foothold_pitch_rad``) of the
        stance before and after each step, blended by a quintic smoothstep over the
        step (continuous to the acceleration; a terrain average sampled at points the
        body moves past jumps whenever a sample crosses a step edge)."""
        tl = self.timeline
        f = self.footsteps.footholds
        k = tl.step_index(t)
        if k == 0:
            return foothold_pitch_rad(f[0] if t < tl.dwell_s else f[-1])
        w = float(_smoothstep5(np.array((t - tl.step_start_s(k)) / tl.step_time_s))[0])
        return (1.0 - w) * foothold_pitch_rad(f[k - 1]) + w * foothold_pitch_rad(f[k])

    def _replace_roll(self, roll_rad: tuple[float, ...]) -> TrotPlan:
        """The same plan with other roll amplitudes (no kinematic re-check)."""
        return dataclasses.replace(self, roll_rad=tuple(roll_rad))

    def roll_at(self, t: float) -> float:
        """Planned body roll [rad] at t (0 unless roll_rad is set)."""
        if not self.roll_rad:
            return 0.0
        tl = self.timeline
        k = tl.step_index(t)
        if k == 0:
            return 0.0
        tau = (t - tl.step_start_s(k)) / tl.step_time_s
        return float(self.roll_rad[k - 1] * np.sin(np.pi * tau) ** 2)

    def foot_forces_n(self, t: float) -> np.ndarray:
        """Planned ground forces on the feet (4, 3) [N] at t (zero on swing feet).

        The point mass's gravito-inertial force F = m (P''_G + g z) (m the whole robot)
        is shared among the stance feet by the least-norm forces with sum F and zero
        moment about the CoG (massless legs, no angular momentum change: eq. 1-6).
        """
        feet, stance = self.foot_contacts_m(t)
        c, _, a = self.cog.state_at(t)
        m = self.geometry.total_mass_kg
        force = m * (a + np.array([0.0, 0.0, self.gait.gravity_m_s2]))
        idx = np.flatnonzero(stance)
        rows = np.zeros((6, 3 * idx.size))
        for j, leg in enumerate(idx):
            r = feet[leg] - c
            rows[:3, 3 * j : 3 * j + 3] = np.eye(3)
            rows[3:, 3 * j : 3 * j + 3] = np.array(
                [[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]]
            )
        f, *_ = np.linalg.lstsq(rows, np.concatenate([force, np.zeros(3)]), rcond=None)
        out = np.zeros((4, 3))
        out[idx] = f.reshape(-1, 3)
        return out

    def feet_in_hips_m(self, t: float) -> np.ndarray:
        """Planned foot centres relative to their hips, in body axes (4, 3) [m] at t."""
        p, rot = self.base_pose(t)
        return feet_in_hip_frames(p, rot, self.foot_centres_m(t), self.geometry)

    def workspace_margin_m(self, t: float) -> np.ndarray:
        """How far inside its leg's workspace each planned foot is at t (4,) [m]
        (``kinematics.workspace_margin_m``)."""
        return workspace_margin_m(self.feet_in_hips_m(t), self.geometry)

    def joint_targets(self, t: float) -> np.ndarray:
        """Joint angles (12,) [rad] of the plan at t (legs in paper order)."""
        p, rot = self.base_pose(t)
        return whole_body_ik(p, rot, self.foot_centres_m(t), self.geometry)


def check_plan(plan: TrotPlan, every_s: float = 0.01) -> None:
    """Raise ValueError at the first sample (every_s apart) where a foot leaves its leg's
    workspace (``TrotPlan.workspace_margin_m`` < 0) or the IK has no solution."""
    for t in np.arange(0.0, plan.timeline.duration_s + 1e-9, every_s):
        try:
            margin = plan.workspace_margin_m(float(t))
            leg = int(np.argmin(margin))
            if margin[leg] < 0.0:
                d = float(np.linalg.norm(plan.feet_in_hips_m(float(t))[leg]))
                g = plan.geometry
                raise ValueError(
                    f"leg {leg + 1}: hip-foot distance {d:.3f} m outside the workspace "
                    f"[{g.reach_min_m:.3f}, {g.reach_max_m:.3f}] m"
                )
            plan.joint_targets(float(t))
        except ValueError as exc:
            raise ValueError(f"infeasible footstep plan at t = {t:.2f} s: {exc}") from None


def plan_trot(
    terrain: Terrain,
    geometry: RobotGeometry | None = None,
    gait: GaitParams | None = None,
    footsteps: FootstepPlan | None = None,
    check_every_s: float = 0.01,
    method: str = "zmp3d",
    roll_rad: tuple[float, ...] = (),
) -> TrotPlan:
    """Plan a trot over ``terrain`` and check it kinematically.

    method: "zmp3d" (``plan_cog``, the paper) or "zmp-ground" (``plan_cog_ground``).
    roll_rad: per-step body roll amplitudes (``TrotPlan.roll_rad``), or () for none.

    Raises ValueError if a step is longer than the leg reach, if no swing path clears
    the terrain, or if any foot leaves the leg's workspace along the plan
    (``check_plan``, every check_every_s; 0 skips the check).
    """
    geometry = geometry or RobotGeometry()
    gait = gait or GaitParams()
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if footsteps is None:
        footsteps = plan_trot_footholds(terrain, geometry, gait)
    if roll_rad and len(roll_rad) != footsteps.n_steps:
        raise ValueError(
            f"roll_rad needs one value per step ({footsteps.n_steps}), got {len(roll_rad)}"
        )
    cog = plan_cog(footsteps, gait) if method == "zmp3d" else plan_cog_ground(footsteps, gait)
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
                    0.0,
                    gait.vertical_landing,
                    gait.swing_profile,
                )
                for leg in pair
            }
        )
    plan = TrotPlan(terrain, geometry, gait, footsteps, cog, tuple(swings), method, tuple(roll_rad))
    if check_every_s > 0.0:
        check_plan(plan, check_every_s)
    return plan
