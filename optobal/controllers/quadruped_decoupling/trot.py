"""The paper-000 trot as one run: config, simulation, disturbance, outcome, metrics.

`run_trot(TrotConfig(...))` simulates the Spotmini-like robot of Table I trotting at the
commanded speed from the ``trot_start`` keyframe (CMPG 0.03 m ahead of MP, sec. 4.1)
and returns a `TrotResult` whose ``summary()`` is the flat row shape of
``optobal.experiments.jobs`` (robot, controller, scenario, scenario_hash, outcome,
reason, metrics, wall_time_s, sim_time_s).

Every threshold and default of this robot's runs lives in this module's constants.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from optobal.errors import invalid
from optobal.paths import SCENES_DIR
from optobal.runs.identity import ScenarioIdentity
from optobal.runs.row import run_summary
from optobal.sim.disturbance import PendulumBall, ball_direction, configure_pendulum
from optobal.sim.scene import (
    CONTACT_GAP_M,
    DEFAULT_BALL_RADIUS_M,
    DEFAULT_ROD_LENGTH_M,
    ball_mass_scaled_to,
)

from .controller import DecouplingTrotController
from .params import JOINT_NAMES, START_KEY, TRUNK_BODY, RobotGeometry

ROBOT = "quadruped_decoupling"
CONTROLLER = "decoupling-ric"  # with region intervention; "decoupling" without
#: Controller name -> RIC on: the names ``optobal.experiments.jobs`` registers.
CONTROLLERS: dict[str, bool] = {CONTROLLER: True, "decoupling": False}
ROBOTS = (ROBOT,)
SCENE_DIR = SCENES_DIR / ROBOT
SCENE_XML = SCENE_DIR / "scene.xml"
SCENE_PENDULUM_XML = SCENE_DIR / "scene_pendulum.xml"

# ---- outcome thresholds (the one place for this robot) --------------------------------
#: Trunk drop below its start height [m]: the trot keeps it within ~1 cm; 0.15 m needs
#: the knees folded far past the stance posture (CoM 0.6 m): the robot is collapsing.
FALL_HEIGHT_DROP_M = 0.15
#: Trunk tilt from upright [rad]: at 0.5 rad (29 deg) a diagonal stance has lost its
#: support line; the trot's attitude stays within ~0.02 rad.
FALL_TILT_RAD = 0.5
#: After a fall the run goes on this long so the traces show it [s].
AFTER_FALL_S = 0.2

# ---- metrics --------------------------------------------------------------------------
#: Start of the steady-state window [s] (paper sec. 4.2: "only the steady condition is
#: studied"; our start-up transient from rest settles within ~3 s). Runs shorter than
#: twice this use their second half.
STEADY_START_S = 5.0

# ---- disturbances ---------------------------------------------------------------------
DISTURBANCES = ("none", "lateral", "frontal", "ball_lateral", "ball_frontal")
#: Impulses are a constant force on the trunk CoM over this long [s] (a shove).
IMPULSE_DURATION_S = 0.1
#: Default impulse [N s]: 15 N s changes the 45 kg robot's speed by 0.33 m/s, scaled
#: from the humanoid's ~9 N s backward limit for 31 kg by mass and a margin.
DEFAULT_IMPULSE_N_S = 15.0
#: Pendulum of the humanoid scene (DESIGN.md "The pendulum"): 1.0 m rod, 0.1 m ball,
#: 6 kg against the 31.2 kg humanoid, here scaled to body mass: 6 x 45 / 31.2 = 8.65 kg.
BALL_MASS_KG = ball_mass_scaled_to(RobotGeometry().total_mass_kg)
BALL_ROD_M = DEFAULT_ROD_LENGTH_M
BALL_RADIUS_M = DEFAULT_BALL_RADIUS_M
#: Default drop height [m]: the humanoid's "moderate" level (impact at 1.6 m/s).
DEFAULT_DROP_HEIGHT_M = 0.13
#: Gap between ball and trunk when the ball is put in place at the bottom of its swing.
BALL_GAP_M = CONTACT_GAP_M
#: Trunk half-extents [m] (robot.xml box 0.80 x 0.20 x 0.15): where the ball touches.
TRUNK_HALF_LENGTH_M = 0.40
TRUNK_HALF_WIDTH_M = 0.10

# ---- ranges ---------------------------------------------------------------------------
MAX_SPEED_M_S = 1.0  # the Table III S values were tuned around 0.5 m/s
MAX_DURATION_S = 120.0
MAX_JOINT_NOISE_RAD = 0.05
#: Seeded set-up error of every leg joint at the start [rad]: a robot put down by hand
#: or by a homing routine is not placed more precisely than about a milliradian.
DEFAULT_JOINT_NOISE_RAD = 0.001


@dataclass(frozen=True)
class TrotConfig(ScenarioIdentity):
    """One trot run (SI units). Frozen and validated; ``hash()`` is stable.

    speed_m_s: commanded average speed V_exp, [0, 1] m/s (paper: 0.5).
    duration_s: simulated time, (0, 120] s.
    ric: region intervention control on (paper sec. 3.4) or off.
    seed: seeds the start posture's joint noise (numpy Generator), integer >= 0.
    disturbance: "none", "lateral" / "frontal" impulse (magnitude in N s; lateral
        pushes toward +y, frontal toward -x as a hit from the front would), or
        "ball_lateral" / "ball_frontal" (the pendulum ball from +y / +x; magnitude is the
        drop height in m, at most the rod length).
    disturbance_magnitude: None takes the kind's default.
    disturbance_time_s: when the disturbance starts, within [0, duration_s).
    joint_noise_rad: standard deviation of the seeded start-posture error.
    """

    speed_m_s: float = 0.5
    duration_s: float = 20.0
    ric: bool = True
    seed: int = 0
    disturbance: str = "none"
    disturbance_magnitude: float | None = None
    disturbance_time_s: float = 10.0
    joint_noise_rad: float = DEFAULT_JOINT_NOISE_RAD
    robot: str = field(default=ROBOT)

    def __post_init__(self) -> None:
        if self.robot not in ROBOTS:
            raise invalid("robot", self.robot, f"allowed values are {', '.join(ROBOTS)}")
        if not (isinstance(self.speed_m_s, (int, float)) and math.isfinite(self.speed_m_s)):
            raise invalid("speed_m_s", self.speed_m_s, f"allowed range [0, {MAX_SPEED_M_S}] m/s")
        if not 0.0 <= self.speed_m_s <= MAX_SPEED_M_S:
            raise invalid("speed_m_s", self.speed_m_s, f"allowed range [0, {MAX_SPEED_M_S}] m/s")
        if not (math.isfinite(self.duration_s) and 0.0 < self.duration_s <= MAX_DURATION_S):
            raise invalid("duration_s", self.duration_s, f"allowed range (0, {MAX_DURATION_S}] s")
        if not isinstance(self.ric, bool):
            raise invalid("ric", self.ric, "must be True or False")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise invalid("seed", self.seed, "must be an integer >= 0")
        if self.disturbance not in DISTURBANCES:
            raise invalid("disturbance", self.disturbance, f"allowed values are {DISTURBANCES}")
        if not (math.isfinite(self.joint_noise_rad) and 0 <= self.joint_noise_rad):
            raise invalid("joint_noise_rad", self.joint_noise_rad, "allowed range [0, 0.05] rad")
        if self.joint_noise_rad > MAX_JOINT_NOISE_RAD:
            raise invalid("joint_noise_rad", self.joint_noise_rad, "allowed range [0, 0.05] rad")
        magnitude = self.disturbance_magnitude
        if magnitude is None:
            magnitude = self._default_magnitude()
            object.__setattr__(self, "disturbance_magnitude", float(magnitude))
        if not (math.isfinite(magnitude) and magnitude >= 0.0):
            raise invalid("disturbance_magnitude", magnitude, "must be finite and >= 0")
        if self.disturbance.startswith("ball") and magnitude > BALL_ROD_M:
            raise invalid(
                "disturbance_magnitude",
                magnitude,
                f"a ball's drop height must be in [0, {BALL_ROD_M}] m (the rod length)",
            )
        t = self.disturbance_time_s
        if not (math.isfinite(t) and 0.0 <= t):
            raise invalid(
                "disturbance_time_s", t, f"allowed range [0, duration_s={self.duration_s})"
            )
        if self.disturbance != "none" and t >= self.duration_s:
            raise invalid(
                "disturbance_time_s", t, f"allowed range [0, duration_s={self.duration_s})"
            )

    def _default_magnitude(self) -> float:
        if self.disturbance in ("lateral", "frontal"):
            return DEFAULT_IMPULSE_N_S
        if self.disturbance.startswith("ball"):
            return DEFAULT_DROP_HEIGHT_M
        return 0.0

    @property
    def controller(self) -> str:
        return CONTROLLER if self.ric else "decoupling"


PARAMETERS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(TrotConfig))


# --------------------------------------------------------------------------------------
# Metrics (pure functions of the trace)


def evaluation_index(
    average_speed_m_s: float,
    max_lateral_m: float,
    expected_speed_m_s: float,
    expected_lateral_m: float = 0.0,
) -> float:
    """Eq. 33: E = 1 - sqrt((V_ave - V_exp)^2 + (P_Ymax - P_Yexp)^2) / sqrt(|V_exp| + |P_Yexp|).

    Raises:
        ValueError: V_exp = P_Yexp = 0 (the index is undefined).
    """
    denom = math.sqrt(abs(expected_speed_m_s) + abs(expected_lateral_m))
    if denom == 0.0:
        raise ValueError("eq. 33 needs |V_exp| + |P_Yexp| > 0, got both 0")
    num = math.hypot(average_speed_m_s - expected_speed_m_s, max_lateral_m - expected_lateral_m)
    return 1.0 - num / denom


def steady_window(duration_s: float) -> tuple[float, float]:
    """The steady-state window [start, end] of a run of ``duration_s`` [s]."""
    start = STEADY_START_S if duration_s >= 2 * STEADY_START_S else duration_s / 2.0
    return start, duration_s


def trot_metrics(trace: dict[str, np.ndarray], config: TrotConfig) -> dict[str, float]:
    """Paper 000 sec. 4 quantities over the steady window, plus run-wide peaks.

    Ranges are max - min over the window. ``lateral_max_m`` is max |y - y_0| (P_Ymax of
    eq. 33, y_0 the start). For a disturbed run the steady window is taken before the
    disturbance when it ends there; the disturbance metrics are run-wide after it.
    """
    t = trace["time_s"]
    nan = float("nan")
    out: dict[str, float] = {}
    start, end = steady_window(config.duration_s)
    if config.disturbance != "none" and config.disturbance_time_s > start:
        end = config.disturbance_time_s
    w = (t >= start) & (t <= end)
    com, vel = trace["com_m"], trace["com_velocity_m_s"]
    ang, omega = trace["angles_rad"], trace["angular_velocity_rad_s"]
    wrench = trace["wrench_realised"]
    y0 = float(com[0, 1]) if len(t) else 0.0
    if w.sum() >= 2:
        tw = t[w]
        span = float(tw[-1] - tw[0])
        v_ave = float((com[w][-1, 0] - com[w][0, 0]) / span) if span > 0 else nan
        lat = np.abs(com[w, 1] - y0)
        out.update(
            average_speed_m_s=v_ave,
            speed_range_m_s=float(np.ptp(vel[w, 0])),
            lateral_range_m=float(np.ptp(com[w, 1])),
            lateral_max_m=float(lat.max()),
            height_range_m=float(np.ptp(com[w, 2])),
            vertical_speed_range_m_s=float(np.ptp(vel[w, 2])),
            roll_range_rad=float(np.ptp(ang[w, 0])),
            pitch_range_rad=float(np.ptp(ang[w, 1])),
            yaw_range_rad=float(np.ptp(ang[w, 2])),
            roll_rate_range_rad_s=float(np.ptp(omega[w, 0])),
            pitch_rate_range_rad_s=float(np.ptp(omega[w, 1])),
            yaw_rate_range_rad_s=float(np.ptp(omega[w, 2])),
            force_x_range_n=float(np.ptp(wrench[w, 0])),
            force_y_range_n=float(np.ptp(wrench[w, 1])),
            force_z_range_n=float(np.ptp(wrench[w, 2])),
            intervention_fraction=float(np.mean(trace["intervening"][w])),
            steady_window_s=span,
        )
        if config.speed_m_s > 0:
            out["evaluation_index"] = evaluation_index(v_ave, float(lat.max()), config.speed_m_s)
        else:
            out["evaluation_index"] = nan
    torque = trace["torque_n_m"]
    out["peak_torque_n_m"] = float(np.abs(torque).max()) if len(t) else nan
    out["distance_m"] = float(com[-1, 0] - com[0, 0]) if len(t) else nan
    if config.disturbance != "none" and len(t):
        after = t >= config.disturbance_time_s
        if after.any():
            i0 = int(np.argmax(after))
            out["peak_tilt_after_disturbance_rad"] = float(trace["tilt_rad"][after].max())
            out["peak_lateral_deviation_m"] = float(np.abs(com[after, 1] - com[i0, 1]).max())
            out["peak_height_drop_m"] = float((com[0, 2] - com[after, 2]).max())
    return out


# --------------------------------------------------------------------------------------
# The run


@dataclass
class TrotResult:
    """What one trot run did. ``trace`` holds (N, ...) arrays keyed by name."""

    config: TrotConfig
    outcome: str  # survived | fell | diverged
    reason: str
    outcome_time_s: float
    trace: dict[str, np.ndarray]
    metrics: dict[str, float]
    wall_time_s: float

    @property
    def sim_time_s(self) -> float:
        t = self.trace["time_s"]
        return float(t[-1]) if len(t) else 0.0

    def summary(self) -> dict[str, Any]:
        """The row shape of ``optobal.experiments.jobs``."""
        return run_summary(
            ROBOT,
            self.config.controller,
            self.config,
            self.outcome,
            self.reason,
            self.metrics,
            self.wall_time_s,
            self.sim_time_s,
            outcome_time_s=float(self.outcome_time_s),
        )


def load_model(config: TrotConfig) -> mujoco.MjModel:
    """The scene for ``config``: flat floor, or the pendulum scene set up for the ball."""
    if not config.disturbance.startswith("ball"):
        return mujoco.MjModel.from_xml_path(str(SCENE_XML))
    spec = mujoco.MjSpec.from_file(str(SCENE_PENDULUM_XML))
    configure_pendulum(spec, BALL_MASS_KG, ball_direction(config.disturbance))
    return spec.compile()


def _impulse_force(kind: str, magnitude_n_s: float) -> np.ndarray:
    direction = np.array([0.0, 1.0, 0.0]) if kind == "lateral" else np.array([-1.0, 0.0, 0.0])
    return direction * magnitude_n_s / IMPULSE_DURATION_S


def _tilt(data: mujoco.MjData, trunk: int) -> float:
    return float(np.arccos(np.clip(data.xmat[trunk][8], -1.0, 1.0)))


def _warnings(data: mujoco.MjData) -> dict[str, int]:
    return {
        mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number
    }


def run_trot(config: TrotConfig) -> TrotResult:
    """Simulate ``config`` to its end (or shortly after a fall). Deterministic per seed."""
    wall0 = time.perf_counter()
    model = load_model(config)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(START_KEY).id)
    rng = np.random.default_rng(config.seed)
    legs = np.array([model.joint(n).qposadr[0] for n in JOINT_NAMES])
    data.qpos[legs] += config.joint_noise_rad * rng.standard_normal(legs.size)
    mujoco.mj_forward(model, data)
    controller = DecouplingTrotController(config.speed_m_s, ric=config.ric)
    controller.reset(model, data)
    trunk = model.body(TRUNK_BODY).id
    z0 = float(data.xpos[trunk, 2])

    ball = (
        PendulumBall(
            model,
            config.disturbance_magnitude,
            ball_direction(config.disturbance),
            rod_length_m=BALL_ROD_M,
            radius_m=BALL_RADIUS_M,
            gap_m=BALL_GAP_M,
        )
        if config.disturbance.startswith("ball")
        else None
    )
    impulse = (
        _impulse_force(config.disturbance, config.disturbance_magnitude)
        if config.disturbance in ("lateral", "frontal")
        else np.zeros(3)
    )

    n_steps = int(round(config.duration_s / model.opt.timestep))
    rows: dict[str, list] = {k: [] for k in (
        "time_s", "com_m", "com_velocity_m_s", "angles_rad", "angular_velocity_rad_s",
        "wrench_desired", "wrench_realised", "intervening", "stance", "torque_n_m", "tilt_rad",
    )}  # fmt: skip
    outcome, reason, outcome_time = "survived", "trotting at the end", config.duration_s
    stop_at = n_steps
    for i in range(n_steps):
        mujoco.mj_step1(model, data)
        t = float(data.time)
        td = t - config.disturbance_time_s
        if config.disturbance in ("lateral", "frontal"):
            data.xfrc_applied[trunk, :3] = impulse if 0.0 <= td < IMPULSE_DURATION_S else 0.0
        elif ball is not None and td >= 0.0 and not ball.placed:
            _place_ball(config, data, trunk, ball)
            mujoco.mj_forward(model, data)
        elif ball is not None and ball.due_for_withdrawal(td):
            ball.withdraw(data)
        data.ctrl[:] = controller.step(model, data)
        mujoco.mj_step2(model, data)
        tl = controller.telemetry
        assert tl is not None
        rows["time_s"].append(tl.time_s)
        rows["com_m"].append(tl.com_m)
        rows["com_velocity_m_s"].append(tl.com_velocity_m_s)
        rows["angles_rad"].append(tl.angles_rad)
        rows["angular_velocity_rad_s"].append(tl.angular_velocity_rad_s)
        rows["wrench_desired"].append(tl.wrench_desired)
        rows["wrench_realised"].append(tl.wrench_realised)
        rows["intervening"].append(tl.intervening)
        rows["stance"].append(tl.stance)
        rows["torque_n_m"].append(tl.torque_n_m)
        rows["tilt_rad"].append(_tilt(data, trunk))
        if stop_at == n_steps:
            verdict = _verdict(data, trunk, z0)
            if verdict is not None:
                outcome, reason = verdict
                outcome_time = float(data.time)
                stop_at = i + 1 if outcome == "diverged" else i + 1 + int(AFTER_FALL_S / 0.001)
        if i + 1 >= stop_at:
            break
    trace = {k: np.asarray(v) for k, v in rows.items()}
    return TrotResult(
        config=config,
        outcome=outcome,
        reason=reason,
        outcome_time_s=outcome_time,
        trace=trace,
        metrics=trot_metrics(trace, config),
        wall_time_s=time.perf_counter() - wall0,
    )


def _place_ball(config: TrotConfig, data: mujoco.MjData, trunk: int, ball: PendulumBall) -> None:
    """Put the ball at the bottom of its swing beside the trunk, moving at sqrt(2 g dh)
    toward it: the state a pendulum released from dh reaches at its lowest point."""
    half = TRUNK_HALF_WIDTH_M if config.disturbance == "ball_lateral" else TRUNK_HALF_LENGTH_M
    ball.place(data, ball.rest_centre(data.xpos[trunk] + ball.direction * half))


def _verdict(data: mujoco.MjData, trunk: int, z0: float) -> tuple[str, str] | None:
    """diverged (non-finite state or a MuJoCo warning), fell (thresholds above), or None."""
    if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
        return "diverged", "non-finite state"
    warnings = _warnings(data)
    if warnings:
        return "diverged", "MuJoCo warning: " + ", ".join(f"{k} x{v}" for k, v in warnings.items())
    drop = z0 - float(data.xpos[trunk, 2])
    if drop > FALL_HEIGHT_DROP_M:
        return "fell", f"trunk dropped {drop:.3f} m > {FALL_HEIGHT_DROP_M} m"
    tilt = _tilt(data, trunk)
    if tilt > FALL_TILT_RAD:
        return "fell", f"trunk tilted {tilt:.2f} rad > {FALL_TILT_RAD} rad"
    return None


def run_job(scenario: dict[str, Any]) -> dict[str, Any]:
    """For ``optobal.experiments.jobs``: flat scenario dict -> summary dict."""
    return run_trot(TrotConfig.from_dict(scenario)).summary()


def scenario_from_dict(values: dict[str, Any]) -> dict[str, Any]:
    """For ``optobal.experiments.jobs``: partial flat dict -> full validated flat dict."""
    return TrotConfig.from_dict(values).to_dict()
