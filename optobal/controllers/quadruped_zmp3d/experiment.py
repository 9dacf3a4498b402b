"""The paper-002 trot as one run: config, plan, feed-forward simulation, outcome, metrics.

``run_experiment(TrotConfig(...))`` plans a trot over the chosen terrain with the
chosen CoG method, simulates it in MuJoCo and returns a ``TrotResult`` whose
``summary()`` is the flat row of ``optobal.experiments.jobs`` (robot, controller,
scenario, scenario_hash, outcome, reason, metrics, wall_time_s, sim_time_s).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from optobal.errors import invalid
from optobal.experiments.scenario import LEVELS
from optobal.runs.identity import ScenarioIdentity
from optobal.runs.row import run_summary
from optobal.sim.disturbance import BALL_DIRECTIONS, PendulumBall, add_pendulum, ball_direction
from optobal.sim.scene import DEFAULT_ROD_LENGTH_M, ball_mass_scaled_to

from .gait import FootstepPlan, plan_trot_footholds
from .moments import multibody_moments, plan_with_roll_adjustment, point_mass_moments
from .params import BASE_BODY, GaitParams, RobotGeometry
from .scene import SCENE_FLAT_XML, build_terrain_spec
from .simulate import TrotRun, run_trot
from .terrain import Terrain, make_terrain
from .trot import METHODS, TrotPlan, plan_trot

ROBOT = "quadruped_zmp3d"
#: Controller names (= CoG methods) of this robot's job.
CONTROLLERS: dict[str, str] = {
    "zmp3d": "3D ZMP on the supporting diagonal (paper 002, eq. 12-28)",
    "zmp-ground": "ZMP on the ground plane z = 0, prescribed CoG height (Kalakrishnan et al.)",
}
#: Command-line terrain names -> terrain module names ("profile" = eq. 35, Fig. 6(a)).
TERRAIN_NAMES: dict[str, str] = {
    "profile": "eq35",
    "rough": "rough",
    "step": "step",
    "flat": "flat",
}
REDUCTIONS = ("none", "double_step_time", "constant_velocity_swing", "roll_adjustment")
DISTURBANCES = ("none", "lateral", *BALL_DIRECTIONS)
#: A lateral impulse is a constant force on the base over this long [s].
IMPULSE_DURATION_S = 0.1
#: Default lateral impulse [N s]: the humanoid's ~9 N s limit scaled by mass
#: (10.8 / 31.2) -> 3 N s, i.e. 0.28 m/s for the 10.8 kg robot.
DEFAULT_IMPULSE_N_S = 3.0
#: The pendulum ball (optobal.sim.disturbance): the humanoid's 6 kg ball scaled to the
#: 10.8 kg robot (2.08 kg) on the 1 m rod; default drop height the humanoid's
#: "moderate" level (0.13 m, impact at 1.6 m/s), as for the other comparison robots.
BALL_MASS_KG = ball_mass_scaled_to(RobotGeometry().total_mass_kg)
DEFAULT_DROP_HEIGHT_M = LEVELS["moderate"]
#: Where the ball meets the base box (robot.xml, 0.8 x 0.3 x 0.15 m): half its width
#: (lateral) or length (frontal) from the base centre, at the base centre's height [m].
BASE_HALF_EXTENT_M = {"ball_lateral": 0.15, "ball_frontal": 0.4}
MAX_STEPS = 40
#: Foothold rule per terrain (ours; the paper's footholds for eq. 35 were chosen "by an
#: expert user"): edge margin [m], steepest admissible ground within it [deg], how far
#: a foothold may be moved [m], start of the body centre [m]. Default: 6 cm off edges
#: (more than the ~3.5 mm/step open-loop lag accumulates over the step scenario), no
#: slope rule. Profile (eq. 35): its flat-ish patches between the cosine ripples'
#: 40-86 degree flanks are only 5-9 cm long, so the margin is the 2 cm foot radius;
#: 25 degrees keeps the planned vertical load well inside the 1.2 friction cone
#: (50 degrees) on ground sloping along x; they lie up to 0.3 m apart; and the front
#: feet start at x = 0.3 m, off the sqrt cusp at x = 0.4 m where the slope is vertical.
FOOTHOLD_RULES: dict[str, tuple[float, float, float, float]] = {
    "default": (0.06, 90.0, 0.12, 0.0),
    "profile": (0.02, 25.0, 0.30, -0.1),
}


@dataclass(frozen=True)
class TrotConfig(ScenarioIdentity):
    """One paper-002 trot (SI units). Frozen and validated; ``hash()`` is stable.

    terrain: "profile" (eq. 35), "rough", "step" or "flat".
    method: "zmp3d" or "zmp-ground" (``CONTROLLERS``).
    n_steps: trot steps, [2, 40]. step_time_s: (0.1, 2] s (paper 0.4).
    reduction: Table 2 method ("none", "double_step_time", "constant_velocity_swing",
        "roll_adjustment").
    edge_margin_m: footholds kept this far off edges, [0, 0.2] m (ours; None: the
        terrain's ``FOOTHOLD_RULES`` value).
    max_foothold_slope_deg: footholds kept off ground steeper than this within the edge
        margin, (0, 90] deg (90: no slope rule; None: ``FOOTHOLD_RULES``).
    vertical_landing: last swing waypoint above the foothold (ours).
    sag_compensation: servo pre-deflection by the planned load (ours; default off: it
        removes the early touch-downs that also steady the diagonal stance, see docs).
    body_feedback_gain: beyond the paper, [0, 1]; 0 = the paper's feed-forward.
    disturbance: "none", "lateral" (impulse toward +y on the base), "ball_lateral" or
        "ball_frontal" (the scaled pendulum ball from +y / from +x, i.e. head-on).
    disturbance_magnitude: impulse [N s] (None: DEFAULT_IMPULSE_N_S) or, for a ball,
        its drop height [m] in [0, rod length 1 m] (None: DEFAULT_DROP_HEIGHT_M).
    disturbance_time_s: start of the disturbance [s], >= 0 and, when there is one,
        before the end of the plan (dwells + n_steps x step time).
    """

    terrain: str = "step"
    method: str = "zmp3d"
    n_steps: int = 16
    step_time_s: float = 0.4
    reduction: str = "none"
    edge_margin_m: float | None = None
    max_foothold_slope_deg: float | None = None
    vertical_landing: bool = True
    sag_compensation: bool = False
    body_feedback_gain: float = 0.0
    disturbance: str = "none"
    disturbance_magnitude: float | None = None
    disturbance_time_s: float = 3.0
    seed: int = 0

    def __post_init__(self) -> None:
        if self.terrain not in TERRAIN_NAMES:
            raise invalid("terrain", self.terrain, f"allowed values are {', '.join(TERRAIN_NAMES)}")
        if self.method not in METHODS:
            raise invalid("method", self.method, f"allowed values are {', '.join(METHODS)}")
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
        for name in ("vertical_landing", "sag_compensation"):
            if not isinstance(getattr(self, name), bool):
                raise invalid(name, getattr(self, name), "must be True or False")
        g = self.body_feedback_gain
        if not (math.isfinite(g) and 0.0 <= g <= 1.0):
            raise invalid("body_feedback_gain", g, "allowed range [0, 1]")
        if self.disturbance not in DISTURBANCES:
            raise invalid("disturbance", self.disturbance, f"allowed values are {DISTURBANCES}")
        mag = self.disturbance_magnitude
        if mag is None:
            mag = {"lateral": DEFAULT_IMPULSE_N_S, "none": 0.0}.get(
                self.disturbance, DEFAULT_DROP_HEIGHT_M
            )
            object.__setattr__(self, "disturbance_magnitude", float(mag))
        if not (math.isfinite(mag) and mag >= 0.0):
            raise invalid("disturbance_magnitude", mag, "must be finite and >= 0")
        if self.disturbance in BALL_DIRECTIONS and mag > DEFAULT_ROD_LENGTH_M:
            raise invalid(
                "disturbance_magnitude",
                mag,
                f"a ball's drop height must be in [0, {DEFAULT_ROD_LENGTH_M}] m (the rod length)",
            )
        t_d = self.disturbance_time_s
        if not (math.isfinite(t_d) and t_d >= 0.0):
            raise invalid("disturbance_time_s", t_d, "must be >= 0")
        if self.disturbance != "none":
            gait = self.gait()
            end = 2.0 * gait.dwell_s + self.n_steps * gait.step_time_s
            if t_d >= end:
                raise invalid(
                    "disturbance_time_s", t_d, f"must be before the plan ends ({end:g} s)"
                )
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise invalid("seed", self.seed, "must be an integer >= 0")

    @property
    def controller(self) -> str:
        return self.method

    def gait(self) -> GaitParams:
        step = self.step_time_s * (2.0 if self.reduction == "double_step_time" else 1.0)
        return GaitParams(
            step_time_s=step,
            n_steps=self.n_steps,
            edge_margin_m=self.edge_margin_m,
            max_foothold_slope_deg=self.max_foothold_slope_deg,
            foothold_search_m=FOOTHOLD_RULES.get(self.terrain, FOOTHOLD_RULES["default"])[2],
            vertical_landing=self.vertical_landing,
            swing_profile=(
                "constant_velocity" if self.reduction == "constant_velocity_swing" else "spline"
            ),
        )


def hand_footholds(config: TrotConfig, gait: GaitParams) -> FootstepPlan | None:
    """Footholds for terrains whose start differs from the regular plan's (None: the
    regular plan from x = 0): the profile starts at ``FOOTHOLD_RULES``' x."""
    start_x = FOOTHOLD_RULES.get(config.terrain, FOOTHOLD_RULES["default"])[3]
    if start_x == 0.0:
        return None
    terrain = make_terrain(TERRAIN_NAMES[config.terrain])
    return plan_trot_footholds(terrain, RobotGeometry(), gait, start_xy_m=(start_x, 0.0))


def make_plan(config: TrotConfig) -> TrotPlan:
    """The trot plan of ``config`` (raises ValueError if infeasible)."""
    terrain = make_terrain(TERRAIN_NAMES[config.terrain])
    gait = config.gait()
    plan = plan_trot(
        terrain, gait=gait, footsteps=hand_footholds(config, gait), method=config.method
    )
    if config.reduction == "roll_adjustment":
        plan = plan_with_roll_adjustment(plan)
    return plan


@dataclass
class TrotResult:
    config: TrotConfig
    plan: TrotPlan
    run: TrotRun
    outcome: str
    reason: str
    metrics: dict[str, float]
    wall_time_s: float

    @property
    def sim_time_s(self) -> float:
        return float(self.run.t_s[-1]) if self.run.t_s.size else 0.0

    def summary(self) -> dict[str, Any]:
        return run_summary(
            ROBOT,
            self.config.controller,
            self.config,
            self.outcome,
            self.reason,
            self.metrics,
            self.wall_time_s,
            self.sim_time_s,
        )


def load_model(config: TrotConfig, terrain: Terrain) -> mujoco.MjModel | None:
    """The scene of ``config`` with the pendulum added for a ball disturbance (None:
    ``run_trot`` loads the plain scene)."""
    if config.disturbance not in BALL_DIRECTIONS:
        return None
    if terrain.name == "flat":
        spec = mujoco.MjSpec.from_file(str(SCENE_FLAT_XML))
    else:
        spec = build_terrain_spec(terrain)
    add_pendulum(spec, BALL_MASS_KG, ball_direction(config.disturbance))
    return spec.compile()


class BallHook:
    """The pendulum ball as a ``run_trot`` hook: placed at ``disturbance_time_s`` at the
    bottom of its swing beside the base, withdrawn after BALL_WITHDRAW_S; records the
    contact force it exerts (on the robot: the ball only touches contype-1 geoms and
    hangs at base height, far above the terrain)."""

    def __init__(self, config: TrotConfig, model: mujoco.MjModel) -> None:
        self.config = config
        self.ball = PendulumBall(
            model, config.disturbance_magnitude, ball_direction(config.disturbance)
        )
        self.base = model.body(BASE_BODY).id
        self.timestep_s = float(model.opt.timestep)
        self.half = BASE_HALF_EXTENT_M[config.disturbance]
        self.peak_force_n = 0.0
        self.impulse_n_s = np.zeros(3)
        self.contact_steps = 0
        self.touched: set[int] = set()

    def __call__(self, model: mujoco.MjModel, data: mujoco.MjData, t: float) -> None:
        td = t - self.config.disturbance_time_s
        if td >= 0.0 and not self.ball.placed:
            surface = data.xpos[self.base] + self.half * self.ball.direction
            self.ball.place(data, self.ball.rest_centre(surface))
        elif self.ball.due_for_withdrawal(td):
            self.ball.withdraw(data)
        if self.ball.placed and not self.ball.withdrawn:
            f = self.ball.force_on_robot(model, data)  # contacts of the last step
            norm = float(np.linalg.norm(f))
            if norm > 0.0:
                self.touched |= self.ball.touched_bodies(model, data)
                self.contact_steps += 1
                self.peak_force_n = max(self.peak_force_n, norm)
                self.impulse_n_s += f * self.timestep_s

    def metrics(self) -> dict[str, float]:
        return {
            "ball_hit_base": float(self.base in self.touched),
            "ball_contact_time_s": self.contact_steps * self.timestep_s,
            "ball_peak_force_n": self.peak_force_n,
            "ball_impulse_n_s": float(np.linalg.norm(self.impulse_n_s)),
            "ball_impact_speed_m_s": self.ball.speed_m_s,
        }


def _impulse_hook(config: TrotConfig):
    if config.disturbance != "lateral":
        return None
    force = np.array([0.0, config.disturbance_magnitude / IMPULSE_DURATION_S, 0.0])
    state: dict[str, int] = {}

    def hook(model: mujoco.MjModel, data: mujoco.MjData, t: float) -> None:
        base = state.setdefault("base", model.body(BASE_BODY).id)
        on = 0.0 <= t - config.disturbance_time_s < IMPULSE_DURATION_S
        data.xfrc_applied[base, :3] = force if on else 0.0

    return hook


def run_experiment(config: TrotConfig) -> TrotResult:
    """Plan and simulate ``config``; deterministic."""
    wall0 = time.perf_counter()
    plan = make_plan(config)
    model = load_model(config, plan.terrain)
    hook = BallHook(config, model) if model is not None else _impulse_hook(config)
    run = run_trot(
        plan,
        model=model,
        record_every=10,
        sag_compensation=config.sag_compensation,
        body_feedback_gain=config.body_feedback_gain,
        hook=hook,
    )
    if run.warnings or not np.all(np.isfinite(run.base_pos_m)):
        outcome, reason = "diverged", f"MuJoCo warnings x{run.warnings} or non-finite state"
    elif run.fell:
        outcome, reason = "fell", run.reason
    else:
        outcome, reason = "survived", "trotting to the end of the plan"
    metrics = trot_metrics(plan, run)
    if isinstance(hook, BallHook):
        metrics.update(hook.metrics())
    return TrotResult(config, plan, run, outcome, reason, metrics, time.perf_counter() - wall0)


def trot_metrics(plan: TrotPlan, run: TrotRun) -> dict[str, float]:
    """The issue's metrics: point-mass ZMP tracking error, planned point-mass and
    multibody |M13|, |M24| (peak, RMS), simulated moments, body height over terrain,
    distance travelled against planned."""
    cog = plan.cog
    err = np.linalg.norm(cog.zmp_m - cog.zmp_reference_m, axis=1)
    out: dict[str, float] = {
        "zmp_tracking_error_rms_m": float(np.sqrt(np.mean(err**2))),
        "zmp_tracking_error_max_m": float(err.max()),
    }
    for prefix, mom in (("pm", point_mass_moments(plan)), ("mb", multibody_moments(plan))):
        st = mom.stats()
        for key in ("m13_max_abs_nm", "m24_max_abs_nm", "m13_rms_nm", "m24_rms_nm",
                    "m13_std_nm", "m24_std_nm", "m13_mean_nm", "m24_mean_nm"):  # fmt: skip
            out[f"{prefix}_{key}"] = st[key]
    for d in (13, 24):
        m = run.moment_nm[run.moment_diagonal == d] if run.moment_diagonal.size else np.zeros(0)
        m = m if m.size else np.zeros(1)
        out[f"sim_m{d}_max_abs_nm"] = float(np.max(np.abs(m)))
        out[f"sim_m{d}_rms_nm"] = float(np.sqrt(np.mean(m * m)))
    if run.t_s.size:
        h = run.base_pos_m[:, 2] - run.terrain_under_base_m
        out["body_height_over_terrain_min_m"] = float(h.min())
        out["body_height_over_terrain_max_m"] = float(h.max())
        out["travelled_x_m"] = float(run.base_pos_m[-1, 0] - run.base_pos_m[0, 0])
        out["planned_x_m"] = float(plan.cog.position_m[-1, 0] - plan.cog.position_m[0, 0])
        out["climbed_z_m"] = float(run.base_pos_m[-1, 2] - run.base_pos_m[0, 2])
        out["max_tilt_rad"] = float(run.tilt_rad.max())
        out["lateral_offset_max_m"] = float(
            np.abs(run.base_pos_m[:, 1] - run.planned_base_pos_m[:, 1]).max()
        )
    if run.touchdown_error_m.size:
        out["touchdown_error_rms_m"] = float(
            np.sqrt(np.mean(np.sum(run.touchdown_error_m**2, axis=1)))
        )
    return out


def run_job(scenario: dict[str, Any]) -> dict[str, Any]:
    """For ``optobal.experiments.jobs``: flat scenario dict -> summary dict."""
    return run_experiment(TrotConfig.from_dict(scenario)).summary()


def scenario_from_dict(values: dict[str, Any]) -> dict[str, Any]:
    """For ``optobal.experiments.jobs``: partial flat dict -> full validated flat dict."""
    return TrotConfig.from_dict(values).to_dict()
