"""The vision-triggered variant of paper 004's controller (ours, issue 20).

``force-distribution-vision`` is the paper's controller (posture control eq. 38-45,
distribution eq. 51-52, per-foot force control) plus paper 003's perception trigger:
the head camera (`facts.CAMERA`) watches the swing release, `BallWatch` predicts t_B and
fires eq. 17 with this robot's own t_res (`calibration.reaction_time_s`), and at the
trigger the controller leans toward the ball (`lean`): the CoM reference p_C^ref of
eq. 38-39, and with it the joint servo's reference posture, move along the approach to
eq. 14's clamped target; the attitude reference (eq. 41-43) is kept (the trunk leans
upright). After the predicted impact the references return to nominal.

Before the trigger it is the paper's controller, bit for bit: with no swinging ball to
see (no ball, a push, or a ball put in at the bottom of its swing) it never triggers.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from optobal.control.ball_watch import BallWatch, ImpactPlane, Trigger
from optobal.control.perception_frontend import FrontEndSettings
from optobal.robots import biped_force_distribution as facts
from optobal.robots import coman

from .controller import BiPedForceDistributionController, make_controller
from .lean import LeanPlan, lean_posture, lean_target, return_time_s
from .scenario import StandConfig
from .state import BipedState
from .swing import first_contact_time, seeded_streams
from .world import StandDisturbance

VISION_CONTROLLER = "force-distribution-vision"


class VisionForceDistributionController(BiPedForceDistributionController):
    """The paper's controller whose CoM and posture references follow a `LeanPlan`.

    `react(trigger, direction, ball_mass_kg)` hands it the trigger; its next `step`
    plans the lean from the state then (`lean_target`, `lean_posture`). `lean_to` starts
    a lean directly (the t_res calibration). ``plan`` is the lean under way (None: none).
    """

    def __init__(self) -> None:
        super().__init__(name=VISION_CONTROLLER)
        self.plan: LeanPlan | None = None
        self._pending: tuple[Trigger, np.ndarray, float] | None = None

    def reset(self, state: BipedState | None, model: mujoco.MjModel) -> None:
        super().reset(state, model)
        self._model = model
        self._q_nominal = self._q_home.copy()
        self._com_nominal = self._com_ref.copy()
        self.plan, self._pending = None, None

    def react(self, trigger: Trigger, direction: np.ndarray, ball_mass_kg: float) -> None:
        """The trigger fired: lean toward a ball coming from `direction` (unit, world)."""
        if self.plan is None:
            self._pending = (trigger, np.asarray(direction, dtype=float), ball_mass_kg)

    def lean_to(self, start_s: float, return_s: float, com_shift_m: np.ndarray) -> LeanPlan:
        """Lean the CoM by the horizontal `com_shift_m` (3,) from `start_s`, back to
        nominal from `return_s` (`LeanPlan`)."""
        q_lean, moved = lean_posture(self._model, self._q_nominal, com_shift_m)
        self.plan = LeanPlan(start_s, return_s, q_lean, moved)
        return self.plan

    def _plan_from(self, state: BipedState) -> None:
        assert self._pending is not None
        trigger, u, ball_mass_kg = self._pending
        self._pending = None
        com = state.com_m - state.support_origin_m
        cop = self.latest.zmp_measured_m if self.latest is not None else com[:2]
        if not np.all(np.isfinite(cop)):
            cop = com[:2]
        along = float(com[:2] @ u[:2])
        target = lean_target(
            along,
            float(cop @ u[:2]),
            float(com[2]),
            ball_mass_kg,
            -float(trigger.impact_velocity @ u),
            u,
        )
        shift = (target - along) * np.array([u[0], u[1], 0.0])
        self.lean_to(state.time_s, return_time_s(trigger.impact_time_s), shift)

    def step(self, state: BipedState) -> np.ndarray:
        if self._pending is not None:
            self._plan_from(state)
        if self.plan is not None:
            s = self.plan.fraction(state.time_s)
            self._q_home = self._q_nominal + s * (self.plan.q_lean - self._q_nominal)
            self._com_ref = self._com_nominal + s * self.plan.com_shift_m
        return super().step(state)


def make_stand_controller(name: str) -> BiPedForceDistributionController:
    """The controller `name` of `CONTROLLERS`: the vision variant, or the paper's."""
    return (
        VisionForceDistributionController() if name == VISION_CONTROLLER else make_controller(name)
    )


class VisionTrigger:
    """The head camera, perception and eq. 15-17 of one run (`BallWatch`), handing the
    trigger to the vision controller. `step(i)` every physics step; `close()` always."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        config: StandConfig,
        disturb: StandDisturbance,
        controller: VisionForceDistributionController,
        t_res_s: float,
    ) -> None:
        swing = disturb.swing
        assert swing is not None
        self.swing, self.controller, self.config = swing, controller, config
        self.direction = disturb.direction
        com = data.subtree_com[model.body(facts.TRUNK_BODY).id].copy()
        self.t_res_s = t_res_s
        self.watch = BallWatch(
            model,
            data,
            camera=facts.CAMERA,
            settings=FrontEndSettings(config.rod_length_m, config.ball_radius_m),
            plane=ImpactPlane.at_contact(com, swing.rest_centre_m, self.direction),
            t_res_s=t_res_s,
            frame_steps=coman.CAMERA_FRAME_STEPS,
            rng=seeded_streams(config.seed)[1],
        )

    def step(self, i: int) -> None:
        trigger = self.watch.step(i, self.swing.released(i))
        if trigger is not None:
            self.controller.react(trigger, self.direction, self.config.ball_mass_kg)

    @property
    def trigger_time_s(self) -> float:
        fired = self.watch.fired
        return fired.time_s if fired is not None else math.nan

    def close(self) -> None:
        self.watch.close()


def impact_metrics(
    trace: dict[str, np.ndarray], disturb: StandDisturbance, trigger: VisionTrigger | None
) -> dict[str, float]:
    """What every controller reports for the cross-robot comparison: the first ball
    contact (`impact_time_s`, NaN without) and the trigger (`trigger_time_s`, NaN
    without), and for a swing release its time and realised drop height, the ball's
    speed at the first contact, and the CoM's move toward the ball from the release to
    the impact (`com_toward_ball_at_impact_m`)."""
    nan = math.nan
    t = trace["time_s"]
    ball = disturb.ball is not None and len(t) > 0
    impact = first_contact_time(t, trace["disturbance_force_n"]) if ball else nan
    out = {
        "impact_time_s": impact,
        "trigger_time_s": trigger.trigger_time_s if trigger is not None else nan,
        "t_res_s": trigger.t_res_s if trigger is not None else nan,
    }
    swing = disturb.swing
    if swing is not None and len(t) > 0:
        out["release_time_s"] = swing.release_time_s
        out["release_drop_height_m"] = swing.drop_height_m
        out["impact_speed_measured_m_s"] = swing.contact_speed_m_s
        along = trace["com_m"][:, :2] @ disturb.direction[:2]
        k_release = min(int(np.searchsorted(t, swing.release_time_s)), len(t) - 1)
        k_impact = int(np.searchsorted(t, impact)) if math.isfinite(impact) else -1
        out["com_toward_ball_at_impact_m"] = (
            float(along[k_impact] - along[k_release]) if k_impact >= 0 else nan
        )
    return out
