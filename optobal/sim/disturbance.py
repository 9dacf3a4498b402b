"""The scaled pendulum ball for the comparison robots' runs (shared by their experiments).

Two releases (the scenario's ``ball_release``, `BALL_RELEASES`):

- ``bottom`` (the comparison papers' runs): at the disturbance time the pendulum's mocap
  pivot is moved beside the robot so that the ball hangs at the bottom of its swing, just
  clear of the trunk, moving toward it at the speed a release from the drop height dh
  gives there, sqrt(2 g dh);
- ``swing`` (the cross-robot protocol, as the humanoid's pendulum): the pivot is put above
  that same rest point and the ball is released at rest from its drop height, the angle
  acos(1 - dh / L) on the side it comes from; it arrives a quarter swing later
  (`quarter_swing_s`), at the same sqrt(2 g dh), and a camera sees it coming.

``BALL_WITHDRAW_S`` after the arrival the pivot goes to ``BALL_PARK_M`` (a real pendulum
is caught after one hit). Mass, rod and radius are the humanoid scene's pendulum
(``sim.scene``), the mass scaled to the robot's (``ball_mass_scaled_to``).

Scenes that already hold the pendulum (its names as in ``sim.scene``) are set up with
``configure_pendulum``; scenes without one get it added by ``add_pendulum`` (MjSpec,
before compiling).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from scipy.special import ellipk

from optobal.errors import invalid
from optobal.robots import coman
from optobal.runs.units import GRAVITY_M_S2

from .scene import (
    BALL_GEOM,
    BALL_PARK_M,
    BALL_SITE,
    BALL_WITHDRAW_S,
    CONTACT_GAP_M,
    DEFAULT_BALL_RADIUS_M,
    DEFAULT_ROD_LENGTH_M,
    PENDULUM_HINGE,
    PIVOT_BODY,
    ROD_GEOM,
)

#: How the ball is put in (module docstring).
BALL_RELEASES = ("bottom", "swing")
#: Seeded release variability (a scenario's ``release_jitter``): a hand-released pendulum
#: repeats its height to a few mm (sigma 2 mm), and the release falls anywhere in a camera
#: frame period (40 ms).
RELEASE_HEIGHT_SIGMA_M = 0.002
RELEASE_PHASE_MAX_S = coman.CAMERA_FRAME_PERIOD_S
#: The smallest realised drop height [m] (a jittered release stays a release).
MIN_DROP_HEIGHT_M = 1e-3


def jittered_release(
    drop_height_m: float,
    onset_s: float,
    rod_length_m: float,
    jitter: bool,
    rng: np.random.Generator,
) -> tuple[float, float]:
    """The realised (drop height [m], release time [s]) of a release at `onset_s`: with
    `jitter`, N(0, RELEASE_HEIGHT_SIGMA_M) on the height (kept in [MIN_DROP_HEIGHT_M,
    rod]) and U(0, RELEASE_PHASE_MAX_S) on the time. `rng` draws both either way, in that
    order, so a jittered and an exact run draw the same stream."""
    scale = 1.0 if jitter else 0.0
    drop = float(drop_height_m + scale * RELEASE_HEIGHT_SIGMA_M * rng.standard_normal())
    release = onset_s + scale * float(rng.uniform(0.0, RELEASE_PHASE_MAX_S))
    return min(max(drop, MIN_DROP_HEIGHT_M), rod_length_m), release


def quarter_swing_s(drop_height_m: float, rod_length_m: float) -> float:
    """Time from a release at rest at drop height dh to the bottom of the swing [s]: the
    exact quarter period K(sin^2(phi_0 / 2)) sqrt(L / g) of a pendulum released at
    phi_0 = acos(1 - dh / L) (K: the complete elliptic integral of the first kind, scipy's
    parameter m = k^2); (pi / 2) sqrt(L / g) for small swings."""
    phi0 = math.acos(1.0 - drop_height_m / rod_length_m)
    return float(ellipk(math.sin(phi0 / 2.0) ** 2)) * math.sqrt(rod_length_m / GRAVITY_M_S2)


def hinge_axis(direction: np.ndarray) -> np.ndarray:
    """Hinge axis for which a positive rotation swings the ball along +direction (away
    from the robot)."""
    return np.cross(np.asarray(direction, dtype=float), [0.0, 0.0, 1.0])


def configure_pendulum(spec: mujoco.MjSpec, mass_kg: float, direction: np.ndarray) -> None:
    """Set the ball's mass and the swing plane of a scene that holds the pendulum."""
    spec.geom(BALL_GEOM).mass = mass_kg
    spec.joint(PENDULUM_HINGE).axis = hinge_axis(direction)


def add_pendulum(
    spec: mujoco.MjSpec,
    mass_kg: float,
    direction: np.ndarray,
    rod_length_m: float = DEFAULT_ROD_LENGTH_M,
    radius_m: float = DEFAULT_BALL_RADIUS_M,
) -> None:
    """Add the parked pendulum (mocap pivot, hinge, visual rod, ball) to ``spec``.

    The ball (contype 0, conaffinity 1) touches geoms of contype 1: the robots'
    collision geoms (and the ground, which it never reaches at trunk height).
    """
    if not (math.isfinite(mass_kg) and mass_kg > 0.0):
        raise invalid("mass_kg", mass_kg, "must be finite and > 0")
    pivot = spec.worldbody.add_body(name=PIVOT_BODY, mocap=True, pos=list(BALL_PARK_M))
    arm = pivot.add_body(name="pendulum_ball_body")
    arm.add_joint(name=PENDULUM_HINGE, type=mujoco.mjtJoint.mjJNT_HINGE, axis=hinge_axis(direction))
    arm.add_geom(
        name=ROD_GEOM,
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[0.0, 0.0, 0.0, 0.0, 0.0, -(rod_length_m - radius_m)],
        size=[0.005, 0.0, 0.0],
        contype=0,
        conaffinity=0,
        mass=0.001,
        rgba=[0.3, 0.3, 0.3, 1.0],
    )
    arm.add_geom(
        name=BALL_GEOM,
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        pos=[0.0, 0.0, -rod_length_m],
        size=[radius_m, 0.0, 0.0],
        mass=mass_kg,
        contype=0,
        conaffinity=1,
        condim=3,
        friction=[0.3, 0.005, 0.0001],
        rgba=[0.9, 0.2, 0.1, 1.0],
    )
    arm.add_site(name=BALL_SITE, pos=[0.0, 0.0, -rod_length_m], size=[0.01, 0.0, 0.0])


class PendulumBall:
    """The ball of a compiled model with the pendulum: placed at the onset, withdrawn
    ``BALL_WITHDRAW_S`` later, its contact force on the robot summed while it is out.

    drop_height_m: release height above the bottom of the swing, [0, rod_length_m].
    direction: unit vector from the robot toward the ball
    (`optobal.runs.disturbance.azimuth_direction`). release: one of `BALL_RELEASES`.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        drop_height_m: float,
        direction: np.ndarray,
        rod_length_m: float = DEFAULT_ROD_LENGTH_M,
        radius_m: float = DEFAULT_BALL_RADIUS_M,
        gap_m: float = CONTACT_GAP_M,
        release: str = "bottom",
    ) -> None:
        if release not in BALL_RELEASES:
            raise invalid("ball_release", release, f"allowed values are {', '.join(BALL_RELEASES)}")
        if not (math.isfinite(drop_height_m) and 0.0 <= drop_height_m <= rod_length_m):
            raise invalid(
                "drop_height_m", drop_height_m, f"allowed range [0, {rod_length_m}] m (the rod)"
            )
        self.mocap = int(model.body(PIVOT_BODY).mocapid[0])
        hinge = model.joint(PENDULUM_HINGE)
        self.q_adr, self.v_adr = int(hinge.qposadr[0]), int(hinge.dofadr[0])
        self.geom = int(model.geom(BALL_GEOM).id)
        self.direction = np.asarray(direction, dtype=float)
        self.rod_length_m = rod_length_m
        self.radius_m = radius_m
        self.gap_m = gap_m
        self.speed_m_s = math.sqrt(2.0 * GRAVITY_M_S2 * drop_height_m)
        self.release = release
        self.release_angle_rad = math.acos(1.0 - drop_height_m / rod_length_m)
        #: From the placement to the bottom of the swing [s] (0 for ``bottom``).
        self.arrival_s = quarter_swing_s(drop_height_m, rod_length_m) if release == "swing" else 0.0
        self.placed = False
        self.withdrawn = False

    def rest_centre(self, surface_m: np.ndarray) -> np.ndarray:
        """Ball centre at the bottom of its swing for a robot surface point [m]."""
        return np.asarray(surface_m, dtype=float) + (self.radius_m + self.gap_m) * self.direction

    def place(self, data: mujoco.MjData, rest_centre_m: np.ndarray) -> None:
        """Hang the pendulum so that the bottom of its swing has the ball's centre at
        rest_centre_m: ``bottom`` puts the ball there moving at sqrt(2 g dh) along
        -direction (toward the robot); ``swing`` releases it at rest from its drop height
        on the side it comes from. Call mj_forward (or step) afterwards."""
        data.mocap_pos[self.mocap] = np.asarray(rest_centre_m) + np.array(
            [0.0, 0.0, self.rod_length_m]
        )
        if self.release == "swing":  # a positive hinge angle is away from the robot
            data.qpos[self.q_adr], data.qvel[self.v_adr] = self.release_angle_rad, 0.0
        else:
            data.qpos[self.q_adr] = 0.0
            data.qvel[self.v_adr] = -self.speed_m_s / self.rod_length_m  # toward the robot
        self.placed = True

    def withdraw(self, data: mujoco.MjData) -> None:
        """Park the pendulum far away, at rest."""
        data.mocap_pos[self.mocap] = BALL_PARK_M
        data.qpos[self.q_adr] = 0.0
        data.qvel[self.v_adr] = 0.0
        self.withdrawn = True

    @property
    def withdraw_after_s(self) -> float:
        """From the placement to the withdrawal [s]: the arrival, then BALL_WITHDRAW_S."""
        return self.arrival_s + BALL_WITHDRAW_S

    def due_for_withdrawal(self, t_since_onset_s: float) -> bool:
        return self.placed and not self.withdrawn and t_since_onset_s >= self.withdraw_after_s

    def touched_bodies(self, model: mujoco.MjModel, data: mujoco.MjData) -> set[int]:
        """Ids of the bodies whose geoms the ball is in contact with now."""
        out: set[int] = set()
        for i in range(data.ncon):
            c = data.contact[i]
            if self.geom == c.geom1:
                out.add(int(model.geom_bodyid[c.geom2]))
            elif self.geom == c.geom2:
                out.add(int(model.geom_bodyid[c.geom1]))
        return out

    def force_on_robot(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """Sum of the ball's contact forces on what it touches, world frame (3,) [N]."""
        total = np.zeros(3)
        f6 = np.zeros(6)
        for i in range(data.ncon):
            c = data.contact[i]
            if self.geom not in (c.geom1, c.geom2):
                continue
            mujoco.mj_contactForce(model, data, i, f6)
            f_world = c.frame.reshape(3, 3).T @ f6[:3]  # force on geom2 from geom1
            total += f_world if c.geom2 != self.geom else -f_world
        return total
