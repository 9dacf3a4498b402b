"""One paper-002 trot as a scenario: terrain, controller (the CoG method), gait options,
the disturbance (`optobal.runs.disturbance` vocabulary), and the plan it makes.

A controller is one scenario axis: ``zmp3d`` (the paper's 3D ZMP) or ``zmp-ground`` (the
ZMP on z = 0, the method the paper compares with). A Table 2 reduction (``reduction``) is
a variant of the paper's plan, not another controller: it stays a field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

from optobal.errors import invalid
from optobal.robots import quadruped_zmp3d as facts
from optobal.runs.disturbance import Disturbance
from optobal.runs.identity import ScenarioIdentity

from .climb import plan_climb_footholds
from .footholds import FootstepPlan, plan_trot_footholds
from .moments import plan_with_roll_adjustment
from .params import GaitParams, RobotGeometry
from .terrain import Terrain, make_terrain
from .trot import TrotPlan, plan_trot

ROBOT = facts.ROBOT
#: Controller names (= CoG methods, `trot.METHODS`) of this robot's job.
CONTROLLERS: dict[str, str] = {
    "zmp3d": "3D ZMP on the supporting diagonal (paper 002, eq. 12-28)",
    "zmp-ground": "ZMP on the ground plane z = 0, prescribed CoG height (Kalakrishnan et al.)",
    "zmp3d-vision": "zmp3d with paper 003's camera trigger shifting the ZMP reference (ours)",
}
#: Vision-triggered variants (`vision`, issue 20) -> the paper controller whose plan they play.
VISION_OF: dict[str, str] = {"zmp3d-vision": "zmp3d"}
#: Scenario terrain names -> (terrain module name, its parameters): "profile" = eq. 35
#: (Fig. 6(a)); "profile-scaled" = eq. 35 with its heights scaled by PROFILE_SCALE (the
#: contact extension, beyond the paper).
TERRAIN_NAMES: dict[str, tuple[str, dict[str, float]]] = {
    "profile": ("eq35", {}),
    "profile-scaled": ("eq35", {"height_scale": facts.PROFILE_SCALE}),
    "rough": ("rough", {}),
    "step": ("step", {}),
    "flat": ("flat", {}),
}
#: Terrains planned by the foothold search (``climb.plan_climb_footholds``: the paper's
#: "expert user") instead of the regular pattern.
CLIMBS = ("profile", "profile-scaled")
#: Table 2's tumbling-moment reductions ("none": the main method).
REDUCTIONS = ("none", "double_step_time", "constant_velocity_swing", "roll_adjustment")
MAX_STEPS = 40
#: Default trot steps: the profile's whole climb (the paper's Fig. 8a runs 18 s: 40
#: steps of 0.4 s and two 1 s dwells, the CoG from x = -0.1 m to 3.0 m, over the top of
#: the hill at x = 3 m); 16 elsewhere.
DEFAULT_STEPS: dict[str, int] = {"profile": 40, "profile-scaled": 40, "default": 16}
#: Foothold rule per terrain (ours): edge margin [m], steepest admissible ground within
#: it [deg], how far a foothold may be moved [m], start of the body centre [m]. Default:
#: 6 cm off edges (more than the ~3.5 mm/step open-loop lag accumulates over the step
#: scenario), no slope rule. The climbs use no edge or slope rule (footholds may sit
#: on the risers: the paper assumes sufficient friction) and start with the front feet at
#: x = 0.3 m, off the sqrt cusp at x = 0.4 m where the slope is vertical.
FOOTHOLD_RULES: dict[str, tuple[float, float, float, float]] = {
    "default": (0.06, 90.0, 0.12, 0.0),
    "profile": (0.0, 90.0, 0.0, -0.1),
    "profile-scaled": (0.0, 90.0, 0.0, -0.1),
}


def scenario_terrain(name: str) -> Terrain:
    """The terrain of a scenario terrain name (``TERRAIN_NAMES``)."""
    module_name, kwargs = TERRAIN_NAMES[name]
    return make_terrain(module_name, **kwargs)


@dataclass(frozen=True)
class TrotConfig(Disturbance, ScenarioIdentity):
    """One paper-002 trot (SI units). Frozen and validated; ``hash()`` is stable.

    controller: "zmp3d" or "zmp-ground" (``CONTROLLERS``).
    terrain: "profile" (eq. 35), "profile-scaled" (eq. 35 x PROFILE_SCALE in height),
        "rough", "step" or "flat".
    n_steps: trot steps, [2, 40] (None: ``DEFAULT_STEPS``). step_time_s: (0.1, 2] s
        (paper 0.4).
    reduction: Table 2 method ("none", "double_step_time", "constant_velocity_swing",
        "roll_adjustment").
    edge_margin_m: footholds kept this far off edges, [0, 0.2] m (ours; None: the
        terrain's ``FOOTHOLD_RULES`` value).
    max_foothold_slope_deg: footholds kept off ground steeper than this within the edge
        margin, (0, 90] deg (90: no slope rule; None: ``FOOTHOLD_RULES``).
    vertical_landing: last swing waypoint above the foothold (ours; None: off on
        "profile", the paper's own evaluation with its swing of eq. 29-34, on elsewhere).
    sag_compensation: servo pre-deflection by the planned load (ours; default off: it
        removes the early touch-downs that also steady the diagonal stance, see docs).
    body_feedback_gain: beyond the paper, [0, 1]; 0 = the paper's feed-forward.
    seed: kept for the sweeps' repeats; the trot itself draws nothing at random (the
        swing release and the vision variant's camera do, `ball_release.run_streams`).
    dwell_s: the four-support phases before and after the trot, (0, 10] s in 0.01 s
        (None: `GaitParams`' 1 s; the paper does not state them; the cross-robot protocol
        stands in the first one, `job.CROSS_ROBOT`).

    Disturbances (`optobal.runs.disturbance.Disturbance`): "none" (default), "push" (a
    constant force on the base for push_duration_s, pushing away from azimuth_deg; an
    impulse push_impulse_n_s or a force push_force_n, default `DEFAULT_PUSH_IMPULSE_N_S`
    when neither is given) or "ball" (the scaled pendulum ball from azimuth_deg, placed at
    the bottom of its swing beside the base at onset_s, `disturbances.BallDisturbance`;
    with ball_release="swing" hung there at onset_s and released at rest from its drop
    height `BALL_HOLD_S` later, `ball_release.SwingBallDisturbance`, release_jitter allowed).
    The old kinds: "lateral" = push from azimuth -90 (toward +y), "ball_lateral" = ball
    from 90 (+y), "ball_frontal" = ball from 0 (+x, head-on). onset_s: >= 0 and, with a
    disturbance, before the end of the plan (dwells + n_steps x step time).
    """

    DISTURBANCES: ClassVar[tuple[str, ...]] = ("none", "push", "ball")
    #: How its world puts the ball in (`optobal.runs.disturbance`).
    BALL_RELEASES: ClassVar[tuple[str, ...]] = ("bottom", "swing")

    controller: str = "zmp3d"
    robot: str = ROBOT
    terrain: str = "step"
    n_steps: int | None = None
    step_time_s: float = 0.4
    reduction: str = "none"
    edge_margin_m: float | None = None
    max_foothold_slope_deg: float | None = None
    vertical_landing: bool | None = None
    sag_compensation: bool = False
    body_feedback_gain: float = 0.0
    seed: int = 0
    dwell_s: float | None = None
    disturbance: str = field(default="none", kw_only=True)
    onset_s: float = field(default=3.0, kw_only=True)
    drop_height_m: float = field(default=facts.DEFAULT_DROP_HEIGHT_M, kw_only=True)
    ball_mass_kg: float = field(default=facts.BALL_MASS_KG, kw_only=True)

    def __post_init__(self) -> None:
        unsized = self.push_impulse_n_s is None and self.push_force_n is None
        if self.disturbance == "push" and unsized:  # the robot's default push
            object.__setattr__(self, "push_impulse_n_s", facts.DEFAULT_PUSH_IMPULSE_N_S)
        self.validate_disturbance()
        if self.robot != ROBOT:
            raise invalid("robot", self.robot, f"this scenario is robot {ROBOT!r}'s")
        if self.controller not in CONTROLLERS:
            allowed = f"allowed values are {', '.join(CONTROLLERS)}"
            raise invalid("controller", self.controller, allowed)
        if self.terrain not in TERRAIN_NAMES:
            allowed = f"allowed values are {', '.join(TERRAIN_NAMES)}"
            raise invalid("terrain", self.terrain, allowed)
        if self.n_steps is None:
            object.__setattr__(
                self, "n_steps", DEFAULT_STEPS.get(self.terrain, DEFAULT_STEPS["default"])
            )
        if isinstance(self.n_steps, bool) or not isinstance(self.n_steps, int):
            raise invalid("n_steps", self.n_steps, f"an integer in [2, {MAX_STEPS}]")
        if not 2 <= self.n_steps <= MAX_STEPS:
            raise invalid("n_steps", self.n_steps, f"an integer in [2, {MAX_STEPS}]")
        if not (math.isfinite(self.step_time_s) and 0.1 < self.step_time_s <= 2.0):
            raise invalid("step_time_s", self.step_time_s, "allowed range (0.1, 2] s")
        if self.reduction not in REDUCTIONS:
            raise invalid(
                "reduction", self.reduction, f"allowed values are {', '.join(REDUCTIONS)}"
            )
        self._resolve_foothold_rule()
        if self.dwell_s is None:
            object.__setattr__(self, "dwell_s", GaitParams.dwell_s)
        d = self.dwell_s
        if not (math.isfinite(d) and 0.0 < d <= 10.0 and abs(d * 100.0 - round(d * 100.0)) < 1e-9):
            raise invalid("dwell_s", d, "allowed range (0, 10] s, a multiple of 0.01 s")
        if self.vertical_landing is None:
            object.__setattr__(self, "vertical_landing", self.terrain != "profile")
        for name in ("vertical_landing", "sag_compensation"):
            if not isinstance(getattr(self, name), bool):
                raise invalid(name, getattr(self, name), "must be True or False")
        g = self.body_feedback_gain
        if not (math.isfinite(g) and 0.0 <= g <= 1.0):
            raise invalid("body_feedback_gain", g, "allowed range [0, 1]")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise invalid("seed", self.seed, "must be an integer >= 0")
        self._check_disturbance()

    def _resolve_foothold_rule(self) -> None:
        rule = FOOTHOLD_RULES.get(self.terrain, FOOTHOLD_RULES["default"])
        if self.edge_margin_m is None:
            object.__setattr__(self, "edge_margin_m", rule[0])
        if self.max_foothold_slope_deg is None:
            object.__setattr__(self, "max_foothold_slope_deg", rule[1])
        slope = self.max_foothold_slope_deg
        if not (math.isfinite(slope) and 0.0 < slope <= 90.0):
            raise invalid("max_foothold_slope_deg", slope, "allowed range (0, 90] deg")
        if not (math.isfinite(self.edge_margin_m) and 0.0 <= self.edge_margin_m <= 0.2):
            raise invalid("edge_margin_m", self.edge_margin_m, "allowed range [0, 0.2] m")

    def _check_disturbance(self) -> None:
        """This robot's own limits on the disturbance (after `validate_disturbance`)."""
        if self.release_jitter and self.ball_release != "swing":
            raise invalid(
                "release_jitter",
                self.release_jitter,
                "must be false with ball_release='bottom': the ball is placed at the bottom "
                "of its swing, not released by hand",
            )
        if self.disturbance != "none":
            gait = self.gait()
            end = 2.0 * gait.dwell_s + self.n_steps * gait.step_time_s
            if self.onset_s >= end:
                raise invalid("onset_s", self.onset_s, f"must be before the plan ends ({end:g} s)")

    def gait(self) -> GaitParams:
        step = self.step_time_s * (2.0 if self.reduction == "double_step_time" else 1.0)
        return GaitParams(
            step_time_s=step,
            dwell_s=self.dwell_s,
            n_steps=self.n_steps,
            edge_margin_m=self.edge_margin_m,
            max_foothold_slope_deg=self.max_foothold_slope_deg,
            foothold_search_m=FOOTHOLD_RULES.get(self.terrain, FOOTHOLD_RULES["default"])[2],
            vertical_landing=self.vertical_landing,
            swing_profile=(
                "constant_velocity" if self.reduction == "constant_velocity_swing" else "spline"
            ),
        )


def scenario_footholds(config: TrotConfig, gait: GaitParams) -> FootstepPlan | None:
    """Footholds for terrains whose footholds are not the regular plan from x = 0 (None:
    that plan): the climbs' foothold search, from ``FOOTHOLD_RULES``' start x."""
    start_x = FOOTHOLD_RULES.get(config.terrain, FOOTHOLD_RULES["default"])[3]
    terrain = scenario_terrain(config.terrain)
    if config.terrain in CLIMBS:
        return plan_climb_footholds(terrain, RobotGeometry(), gait, start_x)
    if start_x == 0.0:
        return None
    return plan_trot_footholds(terrain, RobotGeometry(), gait, start_xy_m=(start_x, 0.0))


def make_plan(config: TrotConfig, footsteps: FootstepPlan | None = None) -> TrotPlan:
    """The trot plan of ``config`` (raises ValueError if infeasible). footsteps: given
    footholds (Table 2's variants keep the main plan's), else ``scenario_footholds``."""
    terrain = scenario_terrain(config.terrain)
    gait = config.gait()
    if footsteps is None:
        footsteps = scenario_footholds(config, gait)
    method = VISION_OF.get(config.controller, config.controller)
    plan = plan_trot(terrain, gait=gait, footsteps=footsteps, method=method)
    if config.reduction == "roll_adjustment":
        plan = plan_with_roll_adjustment(plan)
    return plan
