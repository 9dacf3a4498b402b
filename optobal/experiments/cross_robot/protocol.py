"""One pendulum-impact protocol for robots of every size (docs/experiments.md,
"Cross-robot comparison").

Severity is the ball's momentum over the robot's, at the velocity scale of its height:

    s = m_b v / (M sqrt(g l)),   v = sqrt(2 g dh),

with M the robot's mass and l its standing CoM height (both measured on its model,
`optobal.sim.robot_size`). Why this one: the elastic impact of paper 003's reading
(eq. 13-14) gives the CoM a velocity dv = 2 m_b v / (m_b + M), and a linear inverted
pendulum of height l moves on the time scale sqrt(l / g), so dv / sqrt(g l) =
2 s / (1 + rho) is the dimensionless velocity kick (a Froude number). With the ball mass
in a fixed proportion rho = m_b / M, the rod L and the ball radius in a fixed proportion to
l, and the ball's centre at the CoM height, two robots at the same s see dynamically
similar impacts: the same kick in units of sqrt(g l), the same swing time in units of
sqrt(l / g), the same geometry in units of l. A capture-point fraction would also need
each robot's support polygon, which walking and trotting robots change every step; s
needs only M and l, which every robot has at all times.

The proportions are paper 003's scenario on the humanoid (`optobal.experiments.scenario`:
the paper preset's 10 kg ball and 2.0 m rod, the five release heights of sec. V-A under
reading A), so the humanoid's protocol ball is its paper scenario, and every other robot
gets that scenario scaled to its size.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from optobal.errors import invalid
from optobal.experiments.scenario import LEVELS, PENDULUM_PRESETS
from optobal.robots import coman
from optobal.runs.units import GRAVITY_M_S2
from optobal.sim.robot_size import RobotSize, measure_size

#: The reference robot and its paper scenario: the humanoid standing at `zero` (the
#: paper's pose for the scheme and fixed gains, sec. V-A) and the paper pendulum preset.
REFERENCE_STANCE = "zero"
#: The reference robot's registry name (listed first in the document).
REFERENCE_ROBOT = "coman"
_PAPER = PENDULUM_PRESETS["paper"]


def reference_size() -> RobotSize:
    """The humanoid's mass and CoM height at `REFERENCE_STANCE`, measured."""
    return measure_size(str(coman.ROBOT_XML), coman.STANCE_KEYS[REFERENCE_STANCE])


def severity(ball_mass_kg: float, drop_height_m: float, size: RobotSize) -> float:
    """s = m_b sqrt(2 g dh) / (M sqrt(g l)) (module docstring), dimensionless."""
    return (
        ball_mass_kg
        * math.sqrt(2.0 * GRAVITY_M_S2 * drop_height_m)
        / (size.mass_kg * math.sqrt(GRAVITY_M_S2 * size.com_height_m))
    )


def velocity_kick(s: float, mass_ratio: float) -> float:
    """The elastic impact's CoM velocity over sqrt(g l): 2 s / (1 + rho)."""
    return 2.0 * s / (1.0 + mass_ratio)


@dataclass(frozen=True)
class Proportions:
    """The protocol's fixed proportions: ball mass / robot mass, rod / CoM height, ball
    radius / CoM height."""

    mass_ratio: float
    rod_per_height: float
    radius_per_height: float


def proportions() -> Proportions:
    """Paper 003's scenario on the humanoid, as proportions (module docstring)."""
    ref = reference_size()
    return Proportions(
        _PAPER.ball_mass_kg / ref.mass_kg,
        _PAPER.rod_length_m / ref.com_height_m,
        _PAPER.ball_radius_m / ref.com_height_m,
    )


def level_severities() -> dict[str, float]:
    """Paper 003's five levels (reading A drop heights) as severities on the humanoid."""
    ref = reference_size()
    return {name: severity(_PAPER.ball_mass_kg, dh, ref) for name, dh in LEVELS.items()}


@dataclass(frozen=True)
class ProtocolBall:
    """The pendulum of one robot at one severity (SI units)."""

    severity: float
    ball_mass_kg: float
    rod_length_m: float
    ball_radius_m: float
    drop_height_m: float

    def fields(self) -> dict[str, float]:
        """The scenario fields this ball sets (the `Disturbance` vocabulary)."""
        return {
            "ball_mass_kg": self.ball_mass_kg,
            "rod_length_m": self.rod_length_m,
            "ball_radius_m": self.ball_radius_m,
            "drop_height_m": self.drop_height_m,
        }


def max_severity() -> float:
    """The largest severity the protocol can release, for any robot: the drop height
    equal to the rod (dh = L = (L / l) l in dh = (l / 2) (s / rho)^2)."""
    p = proportions()
    return p.mass_ratio * math.sqrt(2.0 * p.rod_per_height)


def ball_for(size: RobotSize, s: float) -> ProtocolBall:
    """The ball that hits a robot of `size` at severity `s`: m_b = rho M, L and the radius
    in proportion to l, dh = (l / 2) (s / rho)^2 (s solved for dh)."""
    if not (math.isfinite(s) and s > 0.0):
        raise invalid("severity", s, "a finite number > 0")
    if s > max_severity():
        raise invalid(
            "severity", s, f"at most {max_severity():.3f} "
            "(a release at most horizontal: drop height <= rod)"
        )  # fmt: skip
    p = proportions()
    l = size.com_height_m
    rod = p.rod_per_height * l
    drop = 0.5 * l * (s / p.mass_ratio) ** 2
    return ProtocolBall(s, p.mass_ratio * size.mass_kg, rod, p.radius_per_height * l, drop)
