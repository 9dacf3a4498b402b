"""The vision-triggered variant of paper 001's controller (ours, issue 20):
``efsm-oswbc-vision`` = ``efsm-oswbc`` + the head camera + paper 003's trigger + the lean.

Per physics step the walk calls its reaction's `sense` (`walk._Walk.sense`, before the
disturbance and the controller): `VisionReaction` renders the head RGB-D camera every
frame period and runs the shared perception and eq. 15-17 trigger (`optobal.control.
ball_watch.BallWatch`, with this robot's t_res, `calibration.t_res_s`). When it fires, the
lean of `lean.py` is planned from the prediction (the ball's speed at the impact plane, its
known mass, the robot's CoM and soles) and from then on shifts the CoM task's reference
(`EfsmWalkingController.com_shift`). The paper's controllers get `NoReaction`. Either
reports `trigger_time_s` (NaN without a trigger); the vision one also its lead and the
lean it planned.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from optobal.control.ball_watch import BallWatch, ImpactPlane, Trigger
from optobal.control.perception_frontend import FrontEndSettings
from optobal.controllers.biped_efsm.calibration import t_res_s, world_plan
from optobal.controllers.biped_efsm.controller import EfsmWalkingController
from optobal.controllers.biped_efsm.lean import LeanPlan
from optobal.controllers.biped_efsm.scenario import VISION_BASE, WalkScenario
from optobal.controllers.biped_efsm.swing import MIN_HOLD_S, streams
from optobal.controllers.biped_efsm.world import WalkWorld
from optobal.errors import invalid
from optobal.robots import biped_efsm as facts
from optobal.robots import coman
from optobal.runs.disturbance import azimuth_direction

NAN = float("nan")
#: Where the chest ray starts, beyond the ball's rest centre along u [m].
CHEST_RAY_M = 1.0


class NoReaction:
    """The paper's controllers (and a vision run without a ball): nothing is watched."""

    def sense(self, i: int) -> None:
        pass

    def metrics(self) -> dict[str, float]:
        return {"trigger_time_s": NAN}

    def close(self) -> None:
        pass


class VisionReaction:
    """The head camera, the trigger and the lean of one ball run (module docstring)."""

    def __init__(self, scenario: WalkScenario, world: WalkWorld, ctrl: EfsmWalkingController):
        if scenario.onset_s < MIN_HOLD_S:
            raise invalid(
                "onset_s", scenario.onset_s, f"at least {MIN_HOLD_S:g} s for a vision run: "
                "the camera learns its background while the ball is held",
            )  # fmt: skip
        self.s, self.world, self.ctrl = scenario, world, ctrl
        self.direction = azimuth_direction(scenario.azimuth_deg)
        data = world.data
        pivot = data.xpos[world.model.body(facts.PENDULUM_PIVOT_BODY).id]
        rest = pivot - np.array([0.0, 0.0, scenario.rod_length_m])
        com = data.subtree_com[world.ub]
        self.rest = rest
        self.ball_body = int(world.model.body(facts.PENDULUM_BODY).id)
        _, watch_rng = streams(scenario.seed)
        self.watch = BallWatch(
            world.model, data, camera=facts.CAMERA,
            settings=FrontEndSettings(scenario.rod_length_m, scenario.ball_radius_m),
            plane=ImpactPlane.at_contact(com, rest, self.direction),
            t_res_s=t_res_s(float(scenario.azimuth_deg)),
            frame_steps=coman.CAMERA_FRAME_STEPS, rng=watch_rng,
        )  # fmt: skip
        self.trigger: Trigger | None = None
        self.plan: LeanPlan | None = None
        self.at_trigger: tuple[float, float] | None = None  # (CoM, chest) along u [m]
        self.advance: tuple[float, float] = (NAN, NAN)  # their advance at the first contact

    def sense(self, i: int) -> None:
        """A frame every frame period; on the trigger, plan the lean; shift the CoM task."""
        t = float(self.world.data.time)
        fired = self.watch.step(i, released=not self.world.release.held(t))
        if fired is not None:
            self.trigger = fired
            speed = max(0.0, -float(self.direction @ fired.impact_velocity))
            self.plan = world_plan(
                self.world, self.ctrl, fired.time_s, fired.impact_time_s, self.direction,
                self.s.ball_mass_kg, speed,
            )  # fmt: skip
            self.at_trigger = self._along()
        if self.plan is not None:
            self.ctrl.com_shift = self.plan.shift(t)
            if math.isnan(self.advance[0]) and self.world.contact_forces_n()[1] > 0.0:
                now = self._along()
                self.advance = (now[0] - self.at_trigger[0], now[1] - self.at_trigger[1])

    def _along(self) -> tuple[float, float]:
        """The robot's CoM and the chest's face (where a horizontal ray at the ball rest
        centre's height, coming from u, meets the robot) along u now [m]."""
        data, u = self.world.data, self.direction
        origin = self.rest + CHEST_RAY_M * u
        geom = np.array([-1], dtype=np.int32)
        dist = mujoco.mj_ray(self.world.model, data, origin, -u, None, 0, self.ball_body, geom)
        return float(u @ data.subtree_com[self.world.ub]), CHEST_RAY_M - dist

    def metrics(self) -> dict[str, float]:
        """trigger_time_s, the predicted time to impact then, the t_res it used, and the
        lean planned (NaN without a trigger)."""
        tr, plan = self.trigger, self.plan
        return {
            "trigger_time_s": tr.time_s if tr else NAN,
            "trigger_t_b_s": tr.t_b_s if tr else NAN,
            "t_res_s": self.watch.t_res_s,
            "lean_planned_m": plan.distance_m if plan else NAN,
            "com_advance_at_impact_m": self.advance[0],
            "chest_advance_at_impact_m": self.advance[1],
            "frames_rendered": float(self.watch.front.frames),
        }

    def close(self) -> None:
        self.watch.close()


def reaction_for(
    scenario: WalkScenario, world: WalkWorld, ctrl: EfsmWalkingController
) -> NoReaction | VisionReaction:
    """The scenario's reaction: the vision one for a vision variant's ball run."""
    if scenario.controller in VISION_BASE and scenario.disturbance == "ball":
        return VisionReaction(scenario, world, ctrl)
    return NoReaction()
