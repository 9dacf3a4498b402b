"""The E-FSM biped's ball release, as the cross-robot protocol needs it (issue 20).

The biped's pendulum scene already releases the ball at rest from its drop height
(``swing``): it hangs beside the robot from t = 0, the bottom of its swing at the standing
CoM height touching the upper body's collision box on the side it comes from
(`world.place_ball`), and is held at its release angle until the release. Since the ball
is in view from t = 0, a head camera learns the background for the whole hold (at least
the onset, >= `MIN_HOLD_S` in the protocol). This module adds what the protocol asks of
the release:

- ``release_jitter``: the hand-released pendulum's height and phase
  (`optobal.sim.disturbance.jittered_release`: sigma 2 mm, a frame period), drawn on a
  stream of its own (`streams`), so every existing run draws what it drew before;
- ``catch_ball`` (this robot's field): the pendulum is parked far away
  `BALL_WITHDRAW_S` after its arrival (a real pendulum is caught after one hit), as the
  shared `PendulumBall` does; paper 001's runs let it swing on.

Geometry against the shared `release_scene` (measured on the home keyframe): the rest
centre here is at the facts' 0.95 m and touches the box (no gap), there at the measured
CoM height 0.9484 m with a 2 mm gap: 1.6 mm and 2 mm apart (the ball meets the robot
~1 ms earlier here at 2 m/s), kept so that paper 001's ball runs stay as they are.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.sim.disturbance import jittered_release, quarter_swing_s
from optobal.sim.scene import BALL_WITHDRAW_S

#: The protocol's shortest hold of the ball at its release point before the release [s]
#: (the head camera's background: a few frames at 25 fps; vision_common brief).
MIN_HOLD_S = 0.2
#: The children of the scenario seed's `SeedSequence`: the release jitter, then the head
#: camera's perception (frame drops and noise). The robot's initial joint perturbation
#: draws from `default_rng(seed)` itself, as before.
RELEASE_STREAM, WATCH_STREAM = 0, 1


def streams(seed: int) -> tuple[np.random.Generator, np.random.Generator]:
    """The seeded (release, watch) generators of a run (`RELEASE_STREAM`, ...)."""
    children = np.random.SeedSequence(seed).spawn(2)
    return (np.random.default_rng(children[RELEASE_STREAM]),
            np.random.default_rng(children[WATCH_STREAM]))  # fmt: skip


@dataclass(frozen=True)
class SwingRelease:
    """The realised release of one ball run.

    drop_height_m: the realised drop height [m]; release_s: when the hinge is let go [s];
    angle_rad: the hinge's release angle (negative: on the side the ball comes from);
    arrival_s: the exact quarter swing, release to the bottom [s]; withdraw_s: when the
    pendulum is parked (inf: never).
    """

    drop_height_m: float
    release_s: float
    angle_rad: float
    arrival_s: float
    withdraw_s: float

    def held(self, t_s: float) -> bool:
        """The ball is held at its release angle at `t_s`."""
        return t_s < self.release_s

    def due_for_withdrawal(self, t_s: float) -> bool:
        return t_s >= self.withdraw_s


def swing_release(scenario: WalkScenario) -> SwingRelease:
    """The scenario's release: exact (the scenario's drop height at `onset_s`) or, with
    `release_jitter`, drawn from the release stream."""
    drop, release = scenario.drop_height_m, float(scenario.onset_s)
    if scenario.release_jitter:
        rng, _ = streams(scenario.seed)
        drop, release = jittered_release(drop, release, scenario.rod_length_m, True, rng)
    arrival = quarter_swing_s(drop, scenario.rod_length_m)
    withdraw = release + arrival + BALL_WITHDRAW_S if scenario.catch_ball else math.inf
    angle = -math.acos(1.0 - drop / scenario.rod_length_m)
    return SwingRelease(drop, release, angle, arrival, withdraw)
