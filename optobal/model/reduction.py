"""Double-support postures and the 3-DoF sagittal reduction of paper 003.

Postures keep both soles where they stand (the base pose follows from the right sole's
placement) and the torso upright; a lean is a parallel shift of the pelvis over the
feet: hip pitch +d, ankle pitch -d (sagittal) and hip roll +e, ankle roll -e (lateral),
knees unchanged. `lean_posture` finds (d, e) that put the CoM's ground projection at a
target point (Newton on Pinocchio's CoM).

The reduction (DESIGN.md, "The balance scheme"): link DoF q_r = [ankle, knee, hip] pitch,
each driven by the left and the right SEA (S_m: 6x3, drive order [L ankle, L knee, L hip,
R ankle, R knee, R hip], as `optobal.balance.lyapunov.double_support_selection`). Gravity
for the reduced closed chain is the potential U(q_r) = M g z_CoM(q_r) with both feet
fixed: tau_g = -dU/dq_r and its Jacobian -d^2U/dq_r^2 (eq. 4) come from Pinocchio's CoM by
central differences.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from optobal.errors import ConfigError
from optobal.model.pinocchio_model import RobotModel
from optobal.robots import coman
from optobal.runs.units import GRAVITY_M_S2

#: Drives of the reduction in `double_support_selection` order, as SEA_JOINTS names.
REDUCED_DRIVES = (
    "l_ankle_pitch",
    "l_knee",
    "l_hip_pitch",
    "r_ankle_pitch",
    "r_knee",
    "r_hip_pitch",
)
DRIVE_INDEX = np.array([coman.SEA_JOINTS.index(n) for n in REDUCED_DRIVES])  # (6,) into 12
_FD_STEP_RAD = 1e-4  # second differences of U: error O(h^2) ~ 1e-8 relative, round-off ~1e-8


def _sea(name: str) -> int:
    return coman.SEA_JOINTS.index(name)


@dataclass(frozen=True, eq=False)
class Posture:
    """A double-support posture: leg references and the full Pinocchio configuration."""

    q_links: NDArray[np.float64]  # (25,) LINK_JOINTS order [rad]
    q_pin: NDArray[np.float64]  # (nq,) Pinocchio configuration (base from the soles)
    com: NDArray[np.float64]  # (3,) world [m]

    @property
    def q_sea(self) -> NDArray[np.float64]:
        return self.q_links[: len(coman.SEA_JOINTS)]


class DoubleSupport:
    """Postures with both soles fixed at their `home` placements, and the reduction."""

    def __init__(
        self,
        model: RobotModel,
        q_home_links: NDArray[np.float64],
        base_position: NDArray[np.float64],
        base_quat_wxyz: NDArray[np.float64],
    ) -> None:
        self.model = model
        self.q_home_links = np.array(q_home_links, dtype=np.float64)
        self.base_position = np.array(base_position, dtype=np.float64)
        self.base_quat_wxyz = np.array(base_quat_wxyz, dtype=np.float64)
        q = model.configuration(self.base_position, self.base_quat_wxyz, self.q_home_links)
        self.sole_home = model.frame_placement(q, coman.SOLE_SITE["r"])
        self.mass = model.total_mass
        self.home = self.posture(0.0, 0.0)

    # --- postures -------------------------------------------------------------------
    def configuration(self, q_links: NDArray[np.float64]) -> NDArray[np.float64]:
        """Pinocchio q with the base placed so the right sole sits at its home placement."""
        m = self.model
        q = m.configuration(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]), q_links)
        pelvis_to_sole = m.frame_placement(q, coman.SOLE_SITE["r"])  # base at identity
        base = self.sole_home * pelvis_to_sole.inverse()
        q[:3] = base.translation
        q[3:7] = pin.Quaternion(base.rotation).coeffs()  # (x, y, z, w)
        return q

    def shifted_links(self, d: float, e: float) -> NDArray[np.float64]:
        q = self.q_home_links.copy()
        for s in coman.SIDES:
            q[_sea(f"{s}_hip_pitch")] += d
            q[_sea(f"{s}_ankle_pitch")] -= d
            q[_sea(f"{s}_hip_roll")] += e
            q[_sea(f"{s}_ankle_roll")] -= e
        return q

    def posture(self, d: float, e: float) -> Posture:
        q_links = self.shifted_links(d, e)
        q = self.configuration(q_links)
        return Posture(q_links=q_links, q_pin=q, com=self.model.com(q))

    def lean_posture(self, com_target_xy: NDArray[np.float64], tol_m: float = 1e-5) -> Posture:
        """The posture whose CoM projects on `com_target_xy` (world, [m])."""
        target = np.asarray(com_target_xy, dtype=np.float64)[:2]
        x = np.zeros(2)
        h = 1e-4
        for _ in range(20):
            p = self.posture(*x)
            err = p.com[:2] - target
            if np.linalg.norm(err) < tol_m:
                return p
            jac = np.column_stack(
                [(self.posture(*(x + h * np.eye(2)[i])).com[:2] - p.com[:2]) / h for i in (0, 1)]
            )
            x = x - np.linalg.solve(jac, err)
            if np.any(np.abs(x) > 0.8):
                break
        raise ConfigError(f"CoM target {target.tolist()} is out of reach of a double-support lean")

    # --- the 3-DoF reduction ----------------------------------------------------------
    def reduced_links(self, q_r: NDArray[np.float64]) -> NDArray[np.float64]:
        """Link joints (25,) with both legs' sagittal joints at q_r = [ankle, knee, hip]."""
        q = self.q_home_links.copy()
        for s in coman.SIDES:
            q[_sea(f"{s}_ankle_pitch")], q[_sea(f"{s}_knee")], q[_sea(f"{s}_hip_pitch")] = q_r
        return q

    def home_reduced(self) -> NDArray[np.float64]:
        q = self.q_home_links
        return np.array([q[_sea("r_ankle_pitch")], q[_sea("r_knee")], q[_sea("r_hip_pitch")]])

    def potential(self, q_r: NDArray[np.float64]) -> float:
        """U_g(q_r) = M g z_CoM with both feet fixed [J]."""
        return (
            self.mass
            * GRAVITY_M_S2
            * float(self.model.com(self.configuration(self.reduced_links(q_r)))[2])
        )

    def reduced_gravity(self, q_r: NDArray[np.float64]) -> NDArray[np.float64]:
        """Holding torques dU/dq_r (3,) [N m] (= -tau_g of eq. 1), central differences."""
        q_r = np.asarray(q_r, dtype=np.float64)
        h = _FD_STEP_RAD
        return np.array(
            [
                (self.potential(q_r + h * ei) - self.potential(q_r - h * ei)) / (2 * h)
                for ei in np.eye(3)
            ]
        )

    def gravity_stiffness(self, q_r: NDArray[np.float64]) -> NDArray[np.float64]:
        """d^2 U / dq_r^2 (3, 3) [N m/rad]: ||.|| is the bound of eq. 4."""
        q_r = np.asarray(q_r, dtype=np.float64)
        h = 10 * _FD_STEP_RAD
        return np.column_stack(
            [
                (self.reduced_gravity(q_r + h * ei) - self.reduced_gravity(q_r - h * ei)) / (2 * h)
                for ei in np.eye(3)
            ]
        )

    def sampled_gravity_stiffness(
        self,
        lean_range_rad: tuple[float, float],
        knee_range_rad: tuple[float, float],
        leans: int = 5,
        knees: int = 3,
    ) -> tuple[NDArray[np.float64], ...]:
        """`gravity_stiffness` (3, 3) at `leans` x `knees` postures over an operating range
        (eq. 4): sagittal leans d (ankle -d, hip +d) and knee offsets dk, the torso kept
        upright (ankle and hip -dk / 2 each). Read-only arrays, memoised per process on
        (robot file, home posture, range): ~9 ms of Pinocchio, the same for every run of a
        sweep worker."""
        return _sampled_gravity_stiffness(
            self.model,
            tuple(self.q_home_links.tolist()),
            tuple(self.base_position.tolist()),
            tuple(self.base_quat_wxyz.tolist()),
            (float(lean_range_rad[0]), float(lean_range_rad[1])),
            (float(knee_range_rad[0]), float(knee_range_rad[1])),
            leans,
            knees,
        )


@lru_cache(maxsize=8)
def _sampled_gravity_stiffness(
    model: RobotModel,
    q_home_links: tuple[float, ...],
    base_position: tuple[float, ...],
    base_quat_wxyz: tuple[float, ...],
    lean_range_rad: tuple[float, float],
    knee_range_rad: tuple[float, float],
    leans: int,
    knees: int,
) -> tuple[NDArray[np.float64], ...]:
    """`DoubleSupport.sampled_gravity_stiffness` of the double support these values define."""
    ds = DoubleSupport(
        model, np.array(q_home_links), np.array(base_position), np.array(base_quat_wxyz)
    )
    home = ds.home_reduced()
    out = []
    for d in np.linspace(*lean_range_rad, leans):
        for dk in np.linspace(*knee_range_rad, knees):
            hessian = ds.gravity_stiffness(home + np.array([-d - dk / 2, dk, d - dk / 2]))
            hessian.flags.writeable = False
            out.append(hessian)
    return tuple(out)
