"""The paper-004 biped standing under a disturbance, as one run of the common runner.

`run_stand(StandConfig(...))` starts the 14-axis biped of ``scenes/biped_force_distribution``
in its ``home`` keyframe (with seeded joint noise), runs the posture controller with
optimal force distribution (``optobal.controllers.biped_force_distribution``) every 1 ms
physics step, applies the disturbance, and returns a `StandResult` whose ``summary()`` is
the row shape of ``optobal.experiments.jobs`` (robot, controller, scenario, scenario_hash,
outcome, reason, metrics, wall_time_s, sim_time_s).

Disturbances (paper sec. 4, Fig. 7-8: "imposed on the front ... on the back", Fig. 8(b)
"on the side"; the paper gives no magnitude). ``disturbance`` names where it comes from:
``front`` (+x, pushes toward -x), ``back`` (-x, pushes toward +x), ``side`` (+y, the
robot's left, pushes toward -y). ``kind``:

- ``impulse``: a constant force of ``magnitude / push_duration_s`` [N] for
  ``push_duration_s``; ``magnitude`` is the impulse [N s].
- ``ball``: the humanoid's pendulum ball scaled to body mass; ``magnitude`` is the drop
  height dh [m]. At ``disturbance_time_s`` the ball is at the bottom of its swing, centre
  at the CoM height, just touching the robot, moving toward it at sqrt(2 g dh) (the
  state a pendulum released from dh reaches at its lowest point).

Both act at the same point: where a ray at the CoM height along the approach direction
meets the robot's collision geoms (``optobal.sim.scene`` places the humanoid's pendulum
this way). Every threshold and default of this robot's runs lives in this module's
constants; the fall thresholds are the common ones of ``optobal.runs.outcome``.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from optobal.errors import ConfigError, invalid
from optobal.paths import SCENES_DIR
from optobal.runs.identity import ScenarioIdentity
from optobal.runs.outcome import (
    FALL_FOOT_TILT_RAD,
    FALL_PELVIS_DROP_M,
    FALL_TORSO_TILT_RAD,
    Outcome,
)
from optobal.runs.row import run_summary
from optobal.sim.disturbance import PendulumBall, configure_pendulum
from optobal.sim.scene import (
    BALL_GEOM,
    BALL_WITHDRAW_S,
    CONTACT_GAP_M,
    DEFAULT_BALL_RADIUS_M,
    DEFAULT_ROD_LENGTH_M,
    ball_mass_scaled_to,
)
from optobal.viz.style import legend_outside, multi_panel_size, plt, save

from . import controller as bfd

ROBOT = "biped_force_distribution"
ROBOTS = (ROBOT,)
SCENE_DIR = SCENES_DIR / ROBOT
SCENE_XML = SCENE_DIR / "scene.xml"
SCENE_PENDULUM_XML = SCENE_DIR / "scene_pendulum.xml"

#: Controller names: the paper's hierarchy (Fig. 4 simplified), and the same without
#: the per-foot force layer (admittance off: distributed wrench fed forward over the
#: bare joint servo), to show what the force control adds.
CONTROLLERS: dict[str, str] = {
    "force-distribution": "paper 004: posture control (eq. 38-45), optimal force "
    "distribution (eq. 51-52) and per-foot force control",
    "force-distribution-no-admittance": "the same without the foot force control layer",
}
DEFAULT_CONTROLLER = "force-distribution"

DISTURBANCES = ("none", "front", "back", "side")
KINDS = ("impulse", "ball")
#: Unit vector from the robot toward where each disturbance comes from (world frame).
APPROACH: dict[str, tuple[float, float, float]] = {
    "front": (1.0, 0.0, 0.0),
    "back": (-1.0, 0.0, 0.0),
    "side": (0.0, 1.0, 0.0),
}

# ---- disturbances ---------------------------------------------------------------------
#: Default impulse [N s]: 25 N for 0.1 s, the push the controller's own stand test takes
#: within the paper's bounds; about 1/6 of the CoM momentum m sqrt(g h) of a 21.4 kg
#: robot with its CoM 0.55 m high.
DEFAULT_IMPULSE_N_S = 2.5
#: Duration of an impulse's constant force [s] (a shove by hand).
DEFAULT_PUSH_DURATION_S = 0.1
#: The humanoid's pendulum (DESIGN.md "The pendulum"), the ball scaled to body mass:
#: 6 x 21.446 / 31.2 = 4.124 kg; rod 1.0 m, radius 0.1 m.
BALL_MASS_KG = ball_mass_scaled_to(bfd.ForceDistributionParams().mass_kg)
BALL_RADIUS_M = DEFAULT_BALL_RADIUS_M
BALL_ROD_M = DEFAULT_ROD_LENGTH_M
#: Default drop height [m]: the humanoid's "low" level (impact at 0.99 m/s).
DEFAULT_DROP_HEIGHT_M = 0.05
#: Gap between ball and robot when the ball is put at the bottom of its swing [m]
#: (positive, so the ball does not preload the robot).
BALL_GAP_M = CONTACT_GAP_M
ROBOT_COLLISION_GROUP = 3  # robot.xml class "collision"
RAY_START_M = 3.0  # the ray starts this far outside the robot [m]

# ---- runs and metrics -----------------------------------------------------------------
#: Paper Fig. 5-7 span 8 s; the disturbances came at 4 s (back) and 5 s (front).
DEFAULT_DURATION_S = 8.0
DEFAULT_DISTURBANCE_TIME_S = 4.0
MAX_DURATION_S = 120.0
#: Seeded start-posture error of every leg joint [rad] (std): a robot put down by hand
#: or a homing routine is not placed better than a few milliradians (1 mm at the hip).
DEFAULT_JOINT_NOISE_RAD = 0.002
MAX_JOINT_NOISE_RAD = 0.05
#: After a fall the run goes on this long so the traces show it [s].
AFTER_FALL_S = 0.2
#: Paper sec. 4: "CoM ... within +-0.03 m and the attitude of the body within +-0.04 rad".
PAPER_COM_BOUND_M = 0.03
PAPER_ANGLE_BOUND_RAD = 0.04
#: Settled: the horizontal CoM error back within a tenth of the paper's bound [m].
SETTLE_BAND_M = 0.1 * PAPER_COM_BOUND_M


_PARAMS = bfd.ForceDistributionParams()  # Table 1 (the controller's defaults)


def _finite_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


@dataclass(frozen=True)
class StandConfig(ScenarioIdentity):
    """One standing run of the paper-004 biped (SI units). Frozen, validated; ``hash()``
    is stable.

    controller: one of `CONTROLLERS`.
    disturbance: where it comes from, one of `DISTURBANCES` ("none" for quiet standing).
    kind: "impulse" (magnitude in N s) or "ball" (magnitude = drop height in m).
    magnitude: None takes the kind's default (2.5 N s, 0.05 m); >= 0; a drop height at
        most the rod length (1 m). Set to 0 for disturbance "none".
    disturbance_time_s: onset, in [0, duration_s) (any t >= 0 for "none").
    duration_s: simulated time, (0, 120] s.
    push_duration_s: how long an impulse's constant force lasts, (0, 1] s.
    seed: seeds the start posture's joint noise (numpy Generator), integer >= 0.
    joint_noise_rad: standard deviation of that noise on the 12 leg joints, [0, 0.05] rad.
    ball_mass_kg: the ball (default: the humanoid's 6 kg scaled to body mass), > 0.
    """

    controller: str = DEFAULT_CONTROLLER
    disturbance: str = "none"
    kind: str = "impulse"
    magnitude: float | None = None
    disturbance_time_s: float = DEFAULT_DISTURBANCE_TIME_S
    duration_s: float = DEFAULT_DURATION_S
    push_duration_s: float = DEFAULT_PUSH_DURATION_S
    seed: int = 0
    joint_noise_rad: float = DEFAULT_JOINT_NOISE_RAD
    ball_mass_kg: float = BALL_MASS_KG
    robot: str = ROBOT

    def __post_init__(self) -> None:
        if self.robot not in ROBOTS:
            raise invalid("robot", self.robot, f"allowed values are {', '.join(ROBOTS)}")
        if self.controller not in CONTROLLERS:
            raise invalid(
                "controller", self.controller, f"allowed values are {', '.join(CONTROLLERS)}"
            )
        if self.disturbance not in DISTURBANCES:
            raise invalid(
                "disturbance", self.disturbance, f"allowed values are {', '.join(DISTURBANCES)}"
            )
        if self.kind not in KINDS:
            raise invalid("kind", self.kind, f"allowed values are {', '.join(KINDS)}")
        if not (_finite_number(self.duration_s) and 0.0 < self.duration_s <= MAX_DURATION_S):
            raise invalid("duration_s", self.duration_s, f"allowed range (0, {MAX_DURATION_S}] s")
        if not (_finite_number(self.push_duration_s) and 0.0 < self.push_duration_s <= 1.0):
            raise invalid("push_duration_s", self.push_duration_s, "allowed range (0, 1] s")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise invalid("seed", self.seed, "must be an integer >= 0")
        noise = self.joint_noise_rad
        if not (_finite_number(noise) and 0.0 <= noise <= MAX_JOINT_NOISE_RAD):
            raise invalid("joint_noise_rad", noise, f"allowed range [0, {MAX_JOINT_NOISE_RAD}] rad")
        if not (_finite_number(self.ball_mass_kg) and self.ball_mass_kg > 0.0):
            raise invalid("ball_mass_kg", self.ball_mass_kg, "must be finite and > 0 kg")
        t = self.disturbance_time_s
        if not (_finite_number(t) and t >= 0.0) or (
            self.disturbance != "none" and t >= self.duration_s
        ):
            raise invalid(
                "disturbance_time_s", t, f"allowed range [0, duration_s={self.duration_s:g}) s"
            )
        magnitude = self.magnitude
        if self.disturbance == "none":
            magnitude = 0.0 if magnitude is None else magnitude
        elif magnitude is None:
            magnitude = DEFAULT_IMPULSE_N_S if self.kind == "impulse" else DEFAULT_DROP_HEIGHT_M
        if not (_finite_number(magnitude) and magnitude >= 0.0):
            raise invalid("magnitude", magnitude, "must be finite and >= 0 (N s, or m for a ball)")
        if self.kind == "ball" and magnitude > BALL_ROD_M:
            raise invalid(
                "magnitude",
                magnitude,
                f"a ball's drop height must be in [0, {BALL_ROD_M}] m (the rod length)",
            )
        object.__setattr__(self, "magnitude", float(magnitude))
        for name in ("disturbance_time_s", "duration_s", "push_duration_s", "joint_noise_rad",
                     "ball_mass_kg"):  # fmt: skip
            object.__setattr__(self, name, float(getattr(self, name)))

    @property
    def approach(self) -> np.ndarray:
        """Unit vector toward where the disturbance comes from (3,); zero for "none"."""
        return np.array(APPROACH.get(self.disturbance, (0.0, 0.0, 0.0)))

    @property
    def impact_speed_m_s(self) -> float:
        """Ball speed at the bottom of its swing, sqrt(2 g dh) [m/s] (0 unless a ball)."""
        if self.kind != "ball" or self.disturbance == "none":
            return 0.0
        return math.sqrt(2.0 * bfd.GRAVITY_M_S2 * float(self.magnitude))

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> StandConfig:
        """A config from a (partial) flat dict; unknown keys are refused by name, and
        numbers given as text (a sweep file) are read as numbers."""
        names = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(values) - set(names))
        if unknown:
            raise ConfigError(
                f"unknown parameter(s) {unknown} for robot {ROBOT!r}: allowed are "
                f"{', '.join(names)}"
            )
        d = dict(values)
        for name in ("magnitude", "disturbance_time_s", "duration_s", "push_duration_s",
                     "joint_noise_rad", "ball_mass_kg"):  # fmt: skip
            if isinstance(d.get(name), str):
                try:
                    d[name] = float(d[name])
                except ValueError:
                    raise invalid(name, d[name], "must be a number") from None
        if isinstance(d.get("seed"), str) and d["seed"].strip().isdigit():
            d["seed"] = int(d["seed"])
        if isinstance(d.get("seed"), float) and d["seed"].is_integer():
            d["seed"] = int(d["seed"])
        return cls(**d)


PARAMETERS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(StandConfig))


# --------------------------------------------------------------------------------------
# Model and disturbance set-up


def load_model(config: StandConfig) -> mujoco.MjModel:
    """The flat-floor scene, or the pendulum scene with the ball's mass and swing plane
    set for ``config`` (positive hinge rotation swings the ball away from the robot)."""
    if config.kind != "ball" or config.disturbance == "none":
        return mujoco.MjModel.from_xml_path(str(SCENE_XML))
    spec = mujoco.MjSpec.from_file(str(SCENE_PENDULUM_XML))
    configure_pendulum(spec, config.ball_mass_kg, config.approach)
    spec.geom(BALL_GEOM).size = [BALL_RADIUS_M, 0.0, 0.0]
    return spec.compile()


def strike_point(
    model: mujoco.MjModel, data: mujoco.MjData, com_m: np.ndarray, approach: np.ndarray
) -> tuple[int, np.ndarray]:
    """Where a ray at the CoM height along -approach meets the robot's collision geoms.

    Returns the body hit and the point in the world [m]. Raises ConfigError when the ray
    misses the robot (it cannot: the trunk spans the CoM height).
    """
    origin = np.asarray(com_m, dtype=float) + RAY_START_M * approach
    groups = np.zeros(6, dtype=np.uint8)
    groups[ROBOT_COLLISION_GROUP] = 1
    geomid = np.array([-1], dtype=np.int32)
    dist = mujoco.mj_ray(model, data, origin, -approach, groups, 0, -1, geomid)
    if dist < 0 or geomid[0] < 0:
        raise ConfigError("the disturbance ray misses the robot: no surface to strike")
    return int(model.geom_bodyid[geomid[0]]), origin - dist * approach


# --------------------------------------------------------------------------------------
# Metrics (pure functions of the trace)


def support_rectangle(half_length_m: float, half_width_m: float, sole_y_m: float) -> np.ndarray:
    """The double-support domain in the support frame, [[x_lo, x_hi], [y_lo, y_hi]] [m].

    Parallel feet side by side: the convex hull of the two soles is the rectangle
    x in +-half_length, y in +-(sole_y + half_width) (paper Fig. 6: +-0.09, +-0.155 m).
    """
    y = abs(sole_y_m) + half_width_m
    return np.array([[-half_length_m, half_length_m], [-y, y]])


def zmp_metrics(zmp_m: np.ndarray, domain_m: np.ndarray) -> dict[str, float]:
    """Fraction of samples with the ZMP inside ``domain_m`` (NaN, airborne, counts as
    outside) and the peak excursion from the domain's centre per axis [m] and as a
    fraction of its half-size (1 = on the edge)."""
    zmp = np.asarray(zmp_m, dtype=float)  # (N, 2)
    lo, hi = domain_m[:, 0], domain_m[:, 1]
    centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    finite = np.all(np.isfinite(zmp), axis=1)
    inside = finite & np.all((zmp >= lo) & (zmp <= hi), axis=1)
    dev = np.abs(zmp[finite] - centre)
    nan = float("nan")
    return {
        "zmp_inside_fraction": float(inside.mean()) if len(zmp) else nan,
        "zmp_peak_x_m": float(dev[:, 0].max()) if len(dev) else nan,
        "zmp_peak_y_m": float(dev[:, 1].max()) if len(dev) else nan,
        "zmp_peak_excursion_fraction": float((dev / half).max()) if len(dev) else nan,
    }


def settling_time(time_s: np.ndarray, error_m: np.ndarray, onset_s: float, band_m: float) -> float:
    """Time from ``onset_s`` until ``|error|`` stays within ``band_m`` to the end [s];
    0 if it never left the band, NaN if it is outside at the end."""
    after = time_s >= onset_s
    outside = after & (np.abs(error_m) > band_m)
    if not outside.any():
        return 0.0
    last = int(np.flatnonzero(outside)[-1])
    if last == len(time_s) - 1:
        return float("nan")
    return float(time_s[last + 1] - onset_s)


def stand_metrics(
    trace: dict[str, np.ndarray],
    config: StandConfig,
    domain_m: np.ndarray,
    torque_limit: np.ndarray,
) -> dict[str, float]:
    """Paper 004 sec. 4 quantities over the whole run: CoM error and body-angle error
    (peak |.| and range per axis, Fig. 5), the measured ZMP against the support domain
    (Fig. 6-7), the commanded ZMP at its eq. 44-45 limits, settling, torques, and the
    disturbance's delivered impulse."""
    t = trace["time_s"]
    nan = float("nan")
    out: dict[str, float] = {}
    if len(t) == 0:
        return out
    com_err, ang_err = trace["com_error_m"], trace["angle_error_rad"]
    for k, axis in enumerate("xyz"):
        out[f"com_error_max_{axis}_m"] = float(np.abs(com_err[:, k]).max())
        out[f"com_range_{axis}_m"] = float(np.ptp(com_err[:, k]))
    for k, axis in enumerate(("roll", "pitch", "yaw")):
        out[f"{axis}_error_max_rad"] = float(np.abs(ang_err[:, k]).max())
        out[f"{axis}_range_rad"] = float(np.ptp(ang_err[:, k]))
    out["com_error_max_m"] = float(np.abs(com_err).max())
    out["angle_error_max_rad"] = float(np.abs(ang_err).max())
    out["within_paper_bounds"] = float(
        out["com_error_max_m"] <= PAPER_COM_BOUND_M
        and out["angle_error_max_rad"] <= PAPER_ANGLE_BOUND_RAD
    )
    out.update(zmp_metrics(trace["zmp_measured_m"], domain_m))
    cmd = trace["zmp_command_m"]  # (N, 2), clipped by eq. 44-45
    limits = np.array([_PARAMS.zmp_x_limits_m, _PARAMS.zmp_y_limits_m])  # (2, 2)
    at_limit = (np.abs(cmd - limits[:, 0]) < 1e-9) | (np.abs(cmd - limits[:, 1]) < 1e-9)
    out["zmp_command_saturated_fraction"] = float(at_limit.any(axis=1).mean())
    horizontal = np.linalg.norm(com_err[:, :2], axis=1)
    out["final_com_error_m"] = float(horizontal[-1])
    onset = config.disturbance_time_s if config.disturbance != "none" else 0.0
    out["settling_time_s"] = (
        settling_time(t, horizontal, onset, SETTLE_BAND_M) if config.disturbance != "none" else nan
    )
    torque = trace["torque_n_m"]
    out["peak_torque_n_m"] = float(np.abs(torque).max())
    out["torque_saturated_fraction"] = float(
        (np.abs(torque) >= torque_limit - 1e-9).any(axis=1).mean()
    )
    force = trace["disturbance_force_n"]
    dt = float(t[1] - t[0]) if len(t) > 1 else 0.0
    out["delivered_impulse_n_s"] = float(np.linalg.norm(force.sum(axis=0)) * dt)
    out["peak_disturbance_force_n"] = float(np.linalg.norm(force, axis=1).max())
    out["impact_speed_m_s"] = config.impact_speed_m_s
    out["peak_trunk_drop_m"] = float(trace["trunk_drop_m"].max())
    out["peak_foot_tilt_rad"] = float(trace["foot_tilt_rad"].max())
    return out


# --------------------------------------------------------------------------------------
# The run


@dataclass
class StandResult:
    """What one standing run did. ``trace`` holds (N, ...) arrays keyed by name."""

    config: StandConfig
    outcome: str  # survived | fell | diverged
    reason: str
    outcome_time_s: float
    trace: dict[str, np.ndarray]
    metrics: dict[str, float]
    wall_time_s: float
    support_domain_m: np.ndarray  # [[x_lo, x_hi], [y_lo, y_hi]] support frame [m]
    sim_time_s: float  # simulated time at the end [s]

    def summary(self) -> dict[str, Any]:
        """The row shape of ``optobal.experiments.jobs`` (the outcome time is a metric)."""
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


def _gains(controller: str) -> bfd.ServoGains:
    if controller == "force-distribution-no-admittance":
        return bfd.ServoGains(force_compliance_m_per_n_s=0.0, moment_compliance_rad_per_n_m_s=0.0)
    return bfd.ServoGains()


def _warnings(data: mujoco.MjData) -> dict[str, int]:
    return {
        mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number
    }


def _tilt(xmat: np.ndarray) -> float:
    """Angle of a frame's z axis from vertical [rad]."""
    return float(np.arccos(np.clip(xmat[8], -1.0, 1.0)))


def run_stand(config: StandConfig) -> StandResult:
    """Simulate ``config`` to its end (or shortly after a fall). Deterministic per seed."""
    wall0 = time.perf_counter()
    model = load_model(config)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(bfd.HOME_KEY).id)
    rng = np.random.default_rng(config.seed)
    legs = np.array([model.joint(f"{s}_{j}").qposadr[0] for s in bfd.FEET for j in bfd.LEG_JOINTS])
    data.qpos[legs] += config.joint_noise_rad * rng.standard_normal(legs.size)
    mujoco.mj_forward(model, data)
    controller = bfd.BiPedForceDistributionController(gains=_gains(config.controller))
    controller.reset(model, data)

    trunk = model.body(bfd.TRUNK_BODY).id
    soles = [model.site(f"{s}_sole").id for s in bfd.FEET]
    sole_geom = model.geom(f"{bfd.FEET[0]}_sole")
    domain = support_rectangle(
        float(sole_geom.size[0]),
        float(sole_geom.size[1]),
        0.5 * float(data.site_xpos[soles[1], 1] - data.site_xpos[soles[0], 1]),
    )
    torque_limit = model.actuator_ctrlrange[:, 1].copy()
    z0 = float(data.xpos[trunk, 2])
    ball = None
    if config.kind == "ball" and config.disturbance != "none":
        ball = PendulumBall(
            model, float(config.magnitude), config.approach, BALL_ROD_M, BALL_RADIUS_M, BALL_GAP_M
        )
    push_force = -config.approach * (config.magnitude / config.push_duration_s)
    push_body, push_local = -1, np.zeros(3)

    dt = float(model.opt.timestep)
    n_steps = int(round(config.duration_s / dt))
    onset_step = int(round(config.disturbance_time_s / dt))
    push_steps = max(1, int(round(config.push_duration_s / dt)))
    withdraw_steps = int(round(BALL_WITHDRAW_S / dt))
    keys = ("time_s", "com_m", "com_error_m", "angle_error_rad", "com_support_m",
            "zmp_command_m", "zmp_measured_m", "torque_n_m", "disturbance_force_n",
            "trunk_drop_m", "foot_tilt_rad")  # fmt: skip
    rows: dict[str, list] = {k: [] for k in keys}
    outcome, reason, outcome_time = Outcome.SURVIVED, "standing at the end", config.duration_s
    stop_at = n_steps
    impulse_on = config.kind == "impulse" and config.disturbance != "none"
    for i in range(n_steps):
        mujoco.mj_step1(model, data)
        k = i - onset_step  # steps since the onset (integer: no clock round-off)
        applied = np.zeros(3)
        if impulse_on:
            data.xfrc_applied[:] = 0.0
            if 0 <= k < push_steps:
                if push_body < 0:  # fix the strike point on the body at the onset
                    push_body, point = strike_point(
                        model, data, data.subtree_com[trunk], config.approach
                    )
                    rot = data.xmat[push_body].reshape(3, 3)
                    push_local = rot.T @ (point - data.xpos[push_body])
                rot = data.xmat[push_body].reshape(3, 3)
                point = data.xpos[push_body] + rot @ push_local
                data.xfrc_applied[push_body, :3] = push_force
                data.xfrc_applied[push_body, 3:] = np.cross(
                    point - data.xipos[push_body], push_force
                )
                applied = push_force
        elif ball is not None:
            if k >= 0 and not ball.placed:
                com = data.subtree_com[trunk].copy()
                _, surface = strike_point(model, data, com, config.approach)
                rest = ball.rest_centre(surface)
                rest[2] = com[2]  # the ball's centre at the CoM height
                ball.place(data, rest)
                mujoco.mj_forward(model, data)
            elif k >= withdraw_steps and not ball.withdrawn:
                ball.withdraw(data)
                mujoco.mj_forward(model, data)
            if ball.placed and not ball.withdrawn:
                applied = ball.force_on_robot(model, data)
        data.ctrl[:] = controller.step(model, data)
        mujoco.mj_step2(model, data)
        tl = controller.telemetry
        assert tl is not None
        rows["time_s"].append(tl.time_s)
        rows["com_m"].append(tl.com_m)
        rows["com_error_m"].append(tl.com_error_m)
        rows["angle_error_rad"].append(tl.body_angle_error_rad)
        rows["com_support_m"].append(tl.com_support_m)
        rows["zmp_command_m"].append(tl.zmp_command_m)
        rows["zmp_measured_m"].append(tl.zmp_measured_m)
        rows["torque_n_m"].append(data.ctrl.copy())
        rows["disturbance_force_n"].append(applied)
        rows["trunk_drop_m"].append(z0 - float(data.xpos[trunk, 2]))
        rows["foot_tilt_rad"].append(max(_tilt(data.site_xmat[s]) for s in soles))
        if stop_at == n_steps:
            verdict = _verdict(data, trunk, soles, z0)
            if verdict is not None:
                outcome, reason = verdict
                outcome_time = float(data.time)
                stop_at = i + 1 if outcome == Outcome.DIVERGED else i + 1 + round(AFTER_FALL_S / dt)
        if i + 1 >= stop_at:
            break
    trace = {k: np.asarray(v, dtype=float) for k, v in rows.items()}
    metrics = stand_metrics(trace, config, domain, torque_limit)
    metrics["outcome_time_s"] = float(outcome_time)
    return StandResult(
        config=config,
        outcome=str(outcome),
        reason=reason,
        outcome_time_s=float(outcome_time),
        trace=trace,
        metrics=metrics,
        wall_time_s=time.perf_counter() - wall0,
        support_domain_m=domain,
        sim_time_s=float(data.time),
    )


def _verdict(
    data: mujoco.MjData, trunk: int, soles: list[int], z0: float
) -> tuple[Outcome, str] | None:
    """diverged (non-finite state or a MuJoCo warning), fell (the common thresholds of
    optobal.runs.outcome, on the trunk and the soles), or None."""
    if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
        return Outcome.DIVERGED, "non-finite state"
    warnings = _warnings(data)
    if warnings:
        names = ", ".join(f"{k} x{v}" for k, v in warnings.items())
        return Outcome.DIVERGED, f"MuJoCo warning: {names}"
    drop = z0 - float(data.xpos[trunk, 2])
    if drop > FALL_PELVIS_DROP_M:
        return Outcome.FELL, f"trunk dropped {drop:.3f} m > {FALL_PELVIS_DROP_M} m"
    tilt = _tilt(data.xmat[trunk])
    if tilt > FALL_TORSO_TILT_RAD:
        return Outcome.FELL, f"trunk tilted {tilt:.2f} rad > {FALL_TORSO_TILT_RAD} rad"
    for side, site in zip(bfd.FEET, soles, strict=True):
        foot = _tilt(data.site_xmat[site])
        if foot > FALL_FOOT_TILT_RAD:
            return Outcome.FELL, f"{side} foot tipped {foot:.2f} rad > {FALL_FOOT_TILT_RAD} rad"
    return None


def run_job(scenario: dict[str, Any]) -> dict[str, Any]:
    """For ``optobal.experiments.jobs``: flat scenario dict -> summary dict."""
    return run_stand(StandConfig.from_dict(scenario)).summary()


def scenario_from_dict(partial: dict[str, Any]) -> dict[str, Any]:
    """For ``optobal.experiments.jobs``: partial flat dict -> full validated flat dict."""
    return StandConfig.from_dict(partial).to_dict()


# --------------------------------------------------------------------------------------
# Figures (matplotlib, PNG) in the layout of paper 004 Fig. 5-7

FIGURE_PALETTE = 64  # colours kept in the PNG: a quarter of the size, same look
FIGURE_EVERY = 10  # plot every 10th sample (10 ms): the figures stay small


def plot_stand(result: StandResult, path: Path, title: str | None = None) -> Path:
    """Four panels: CoM error (Fig. 5a), body-angle error (Fig. 5b), ZMP and CoM in the
    sagittal (Fig. 6a, 7) and the lateral plane (Fig. 6b), with the support domain and the
    paper's +-0.03 m / +-0.04 rad bounds dashed; the disturbance's onset marked."""
    tr = {k: v[::FIGURE_EVERY] for k, v in result.trace.items()}
    t = tr["time_s"]
    cfg = result.config
    fig, axes = plt.subplots(2, 2, figsize=multi_panel_size(12.0, 5.6), sharex=True,
                             layout="constrained")
    fig.suptitle(title or _label(cfg) + f": {result.outcome}", fontsize=9)
    (a, b), (c, d) = axes
    for k, name in enumerate("xyz"):
        a.plot(t, tr["com_error_m"][:, k], lw=0.7, label=name)
    a.set_ylabel("CoM error [m]", fontsize=7)
    for k, name in enumerate(("roll", "pitch", "yaw")):
        b.plot(t, tr["angle_error_rad"][:, k], lw=0.7, label=name)
    b.set_ylabel("body angle error [rad]", fontsize=7)
    for ax, bound in ((a, PAPER_COM_BOUND_M), (b, PAPER_ANGLE_BOUND_RAD)):
        for sign in (-1, 1):
            ax.axhline(sign * bound, color="0.5", ls="--", lw=0.5)
        legend_outside(ax)
    dom = result.support_domain_m
    for ax, k, plane in ((c, 0, "sagittal"), (d, 1, "lateral")):
        ax.plot(t, tr["zmp_measured_m"][:, k], lw=0.6, label="ZMP (F/T sensors)")
        ax.plot(t, tr["zmp_command_m"][:, k], lw=0.6, ls=":", label="ZMP command (eq. 44-45)")
        ax.plot(t, tr["com_support_m"][:, k], lw=0.9, label="CoM")
        for edge in dom[k]:
            ax.axhline(edge, color="k", lw=0.6)
        ax.set_ylabel(f"{plane} [m]", fontsize=7)
        ax.set_xlabel("t [s]", fontsize=7)
        legend_outside(ax)
    for ax in axes.flat:
        if cfg.disturbance != "none":
            ax.axvline(cfg.disturbance_time_s, color="r", lw=0.5)
        ax.tick_params(labelsize=7)
        ax.grid(True, lw=0.3)
    return save(fig, Path(path), palette=FIGURE_PALETTE)


def _label(config: StandConfig) -> str:
    if config.disturbance == "none":
        return f"{config.controller}, quiet standing, seed {config.seed}"
    unit = "N s" if config.kind == "impulse" else "m drop"
    return (
        f"{config.controller}, {config.disturbance} {config.kind} {config.magnitude:g} {unit} "
        f"at {config.disturbance_time_s:g} s, seed {config.seed}"
    )


# --------------------------------------------------------------------------------------
# The ``run_experiment stand`` subcommand

RESULT_METRICS = ("com_error_max_x_m", "com_error_max_y_m", "angle_error_max_rad",
                  "zmp_peak_excursion_fraction", "zmp_inside_fraction")  # fmt: skip


def add_stand_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``stand`` on the run_experiment subparsers."""
    p = sub.add_parser("stand", help="a biped standing under a disturbance (paper 004)")
    p.add_argument("--robot", choices=list(ROBOTS), default=ROBOT)
    p.add_argument("--controller", choices=list(CONTROLLERS), default=DEFAULT_CONTROLLER)
    p.add_argument(
        "--disturbance",
        choices=list(DISTURBANCES),
        default="none",
        help="where it comes from (front: +x, back: -x, side: +y)",
    )
    p.add_argument(
        "--kind",
        choices=list(KINDS),
        default="impulse",
        help="a push on the trunk, or the pendulum ball scaled to body mass",
    )
    p.add_argument(
        "--magnitude",
        type=float,
        default=None,
        help=f"impulse [N s] (default {DEFAULT_IMPULSE_N_S:g}) or ball drop height "
        f"[m] (default {DEFAULT_DROP_HEIGHT_M:g})",
    )
    p.add_argument(
        "--time",
        type=float,
        default=DEFAULT_DISTURBANCE_TIME_S,
        metavar="S",
        help=f"disturbance onset [s] (default {DEFAULT_DISTURBANCE_TIME_S:g})",
    )
    p.add_argument(
        "--duration",
        type=float,
        default=DEFAULT_DURATION_S,
        metavar="S",
        help=f"simulated time [s] (default {DEFAULT_DURATION_S:g})",
    )
    p.add_argument(
        "--push-duration",
        type=float,
        default=DEFAULT_PUSH_DURATION_S,
        metavar="S",
        help="how long an impulse's force lasts [s]",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, help="output folder (default runs/stand-...)")
    p.add_argument("--force", action="store_true", help="overwrite results already in --out")
    p.set_defaults(func=cmd_stand)
    return p


def cmd_stand(args: argparse.Namespace) -> int:
    """Run one `StandConfig` from the command line; write result.json and stand.png."""
    from optobal.runs.output import prepare_out_dir, write_json_atomic

    config = StandConfig(
        robot=args.robot,
        controller=args.controller,
        disturbance=args.disturbance,
        kind=args.kind,
        magnitude=args.magnitude,
        disturbance_time_s=args.time,
        duration_s=args.duration,
        push_duration_s=args.push_duration,
        seed=args.seed,
    )
    what = (
        "none"
        if config.disturbance == "none"
        else (f"{config.disturbance}-{config.kind}-{config.magnitude:g}")
    )
    out = args.out or Path("runs") / f"stand-{config.controller}-{what}-seed{config.seed}"
    out = prepare_out_dir(Path(out), args.force)
    result = run_stand(config)
    plot_stand(result, out / "stand.png")
    summary = result.summary()
    summary["files"] = {"figure": "stand.png"}
    write_json_atomic(out / "result.json", summary)
    m = {k: result.metrics.get(k, float("nan")) for k in RESULT_METRICS}
    print(
        f"{_label(config)}: {result.outcome} [{result.reason}] | CoM error x "
        f"{m['com_error_max_x_m']:.4f} y {m['com_error_max_y_m']:.4f} m, body angle "
        f"{m['angle_error_max_rad']:.4f} rad (paper +-{PAPER_COM_BOUND_M} m, "
        f"+-{PAPER_ANGLE_BOUND_RAD} rad), ZMP peak {m['zmp_peak_excursion_fraction']:.2f} of "
        f"the support half-size, inside {100 * m['zmp_inside_fraction']:.1f} % | wall "
        f"{result.wall_time_s:.1f} s for {result.sim_time_s:.1f} s simulated -> {out}"
    )
    return 0
