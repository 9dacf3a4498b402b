"""The paper-000 trot as one run: the scene, the episode's hooks, the result.

`run_trot(TrotConfig(...))` simulates the Spotmini-like robot of Table I trotting at the
commanded speed from the ``trot_start`` keyframe (CMPG 0.03 m ahead of MP, sec. 4.1)
with `optobal.control.episode.run_episode`, and returns a `TrotResult` whose
``summary()`` is `optobal.runs.row.run_summary`'s shape.

Per physics step (1 ms), in the episode loop's order:

1. ``disturbance``: MuJoCo's first stage (``mj_step1``: positions, velocities,
   sensors), then the disturbance acts on that state: the push force set or cleared,
   the ball placed (then ``mj_forward``) or withdrawn;
2. ``tick``: the controller steps on the `TrotState` read there; ``record``: the trace
   row of its telemetry; ``verdict``: what the previous physics step ended in (below);
3. ``actuate``: the torques into ``data.ctrl``; ``physics``: ``mj_step2``, the row's
   trunk tilt as MuJoCo holds it then, and the outcome of the finished step
   (`optobal.runs.outcome`: a divergence, non-finite qpos/qvel or any MuJoCo warning; a
   fall, the trunk dropped or tilted).

The outcome is read *after* the physics step while the loop asks for it before one, so
the verdict hook reports at step i + 1 what the physics of step i ended in: a fall then
runs on for `AFTER_FALL_S` after that step as before, and a divergence stops the world
at once (the hooks of step i + 1 do nothing: a diverged state is not stepped again). An
outcome found after the very last step is taken after the loop.

Disturbance details of this robot (the vocabulary: `optobal.runs.disturbance`): a push
is a constant force on the trunk CoM for ``push_duration_s``, away from
``azimuth_deg``; the ball is put at the bottom of its swing beside the trunk box (world
axes: the trot holds the yaw within ~0.02 rad) at ``onset_s``, moving toward it at
sqrt(2 g dh), and withdrawn `optobal.sim.scene.BALL_WITHDRAW_S` later.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from optobal.control.episode import run_episode
from optobal.robots import quadruped_decoupling as facts
from optobal.runs.outcome import AFTER_FALL_S, Outcome, Verdict, divergence_reason, fall_reason
from optobal.runs.row import summary_of
from optobal.sim.disturbance import PendulumBall, configure_pendulum
from optobal.sim.scene import BALL_GEOM, BALL_SITE, CONTACT_GAP_M, ROD_GEOM

from .controller import DecouplingTrotController
from .metrics import trot_metrics
from .params import GaitParams
from .scenario import RIC_BY_CONTROLLER, TrotConfig
from .state import StateReader
from .swing import swing_release

#: Gap between ball and trunk when the ball is put in place at the bottom of its swing.
BALL_GAP_M = CONTACT_GAP_M
#: Outcome of a run that neither fell nor diverged.
SURVIVED_REASON = "trotting at the end"
#: The trace's arrays, one row per control period: the controller's `TrotTelemetry`
#: fields (the record hook), and after the physics step (the physics hook) the trunk tilt
#: and the four foot touch sensors [N] (paper leg order: when a swing foot touches down).
TELEMETRY_KEYS = (
    "time_s", "com_m", "com_velocity_m_s", "angles_rad", "angular_velocity_rad_s",
    "wrench_desired", "wrench_realised", "intervening", "stance", "torque_n_m",
)  # fmt: skip
TRACE_KEYS = (*TELEMETRY_KEYS, "tilt_rad", "foot_touch_n")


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
        """`optobal.runs.row.run_summary` of this run (its ``scenario``: the full dict)."""
        return summary_of(self, outcome_time_s=float(self.outcome_time_s))


def load_model(config: TrotConfig) -> mujoco.MjModel:
    """The scene for ``config``: the flat floor, or the pendulum scene with the ball's
    mass, swing plane and (when not the scene's) rod and radius of the scenario."""
    if config.disturbance != "ball":
        return mujoco.MjModel.from_xml_path(str(facts.SCENE_XML))
    spec = mujoco.MjSpec.from_file(str(facts.SCENE_PENDULUM_XML))
    configure_pendulum(spec, config.ball_mass_kg, config.source_direction)
    length, radius = config.rod_length_m, config.ball_radius_m
    if (length, radius) != (facts.SCENE_ROD_LENGTH_M, facts.SCENE_BALL_RADIUS_M):
        spec.geom(BALL_GEOM).pos = [0.0, 0.0, -length]
        spec.geom(BALL_GEOM).size = [radius, 0.0, 0.0]
        spec.geom(ROD_GEOM).fromto = [0.0, 0.0, 0.0, 0.0, 0.0, -(length - radius)]
        spec.site(BALL_SITE).pos = [0.0, 0.0, -length]
    return spec.compile()


def trunk_surface_distance(direction: np.ndarray) -> float:
    """Distance [m] from the trunk CoM along the horizontal unit vector `direction` to
    the side of the trunk box it crosses (world axes)."""
    half_x, half_y, _ = facts.TRUNK_HALF_EXTENTS_M
    dx, dy = abs(float(direction[0])), abs(float(direction[1]))
    return min(half_x / dx if dx > 0.0 else math.inf, half_y / dy if dy > 0.0 else math.inf)


def push_force(config: TrotConfig) -> np.ndarray:
    """The push's constant force on the trunk CoM (3,) [N]: away from where it comes
    from (``0.0 - direction``: an exact axis, without negative zeros)."""
    return (0.0 - config.source_direction) * config.push_force_profile_n


def _warnings(data: mujoco.MjData) -> dict[str, int]:
    return {
        mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number
    }


def _tilt(rotation: np.ndarray) -> float:
    """Trunk tilt from upright [rad], from its orientation matrix (z axis against z)."""
    return float(np.arccos(np.clip(rotation[2, 2], -1.0, 1.0)))


class TrotRun:
    """One run's world, controller and trace, and the episode's hooks (module docstring)."""

    def __init__(
        self, config: TrotConfig, controller_options: dict[str, Any] | None = None
    ) -> None:
        self.config = config
        model = self.model = load_model(config)
        data = self.data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, model.key(facts.START_KEY).id)
        rng = np.random.default_rng(config.seed)
        legs = np.array([model.joint(n).qposadr[0] for n in facts.JOINT_NAMES])
        data.qpos[legs] += config.joint_noise_rad * rng.standard_normal(legs.size)
        mujoco.mj_forward(model, data)
        self.reader = StateReader(model)
        ric = RIC_BY_CONTROLLER[config.controller]
        self.controller = DecouplingTrotController(
            config.speed_m_s, ric=ric, **(controller_options or {})
        )
        self.controller.reset(self.reader.read(data), self.reader.home_joint_angles(model))
        self.trunk = self.reader.trunk
        self.z0 = float(data.xpos[self.trunk, 2])
        self.ball = (
            PendulumBall(model, config.drop_height_m, config.source_direction,
                         rod_length_m=config.rod_length_m, radius_m=config.ball_radius_m,
                         gap_m=BALL_GAP_M)
            if config.disturbance == "ball" else None
        )  # fmt: skip
        self.push = push_force(config) if config.disturbance == "push" else None
        self.swing = swing_release(model, config, self.trunk,
                                   trunk_surface_distance(config.source_direction),
                                   GaitParams().period_s)  # fmt: skip
        if self.swing is not None:
            self.ball = self.swing.ball
        #: The ball's first contact with the robot [s], and its speed then [m/s] (NaN: none).
        self.impact_time_s = self.impact_speed_m_s = math.nan
        self.touch = np.array([model.sensor(facts.touch_sensor_name(leg)).adr[0]
                               for leg in range(4)])  # fmt: skip
        self.rows: dict[str, list] = {k: [] for k in TRACE_KEYS}
        self.torques = np.zeros(len(facts.JOINT_NAMES))
        #: The first outcome a physics step ended in (None: none yet).
        self.outcome: Verdict | None = None
        self.halted = False  # diverged: nothing is stepped any more

    # ---- the hooks, in the loop's order ------------------------------------------------

    def disturbance(self, i: int) -> None:
        if self.halted:
            return
        model, data, config = self.model, self.data, self.config
        mujoco.mj_step1(model, data)
        since_onset = float(data.time) - config.onset_s
        if self.push is not None:
            on = 0.0 <= since_onset < config.push_duration_s
            data.xfrc_applied[self.trunk, :3] = self.push if on else 0.0
        elif self.swing is not None:
            self.swing.step(model, data, float(data.time))
        elif self.ball is not None and since_onset >= 0.0 and not self.ball.placed:
            centre = data.xpos[self.trunk] + self.ball.direction * trunk_surface_distance(
                self.ball.direction
            )
            self.ball.place(data, self.ball.rest_centre(centre))
            mujoco.mj_forward(model, data)
        elif self.ball is not None and self.ball.due_for_withdrawal(since_onset):
            self.ball.withdraw(data)
        ball = self.ball
        if ball is not None and ball.placed and math.isnan(self.impact_time_s):
            if ball.touched_bodies(model, data) - {0}:  # the robot (body 0: the floor)
                self.impact_time_s = float(data.time)
                self.impact_speed_m_s = abs(float(data.qvel[ball.v_adr])) * ball.rod_length_m

    def tick(self, i: int) -> None:
        if self.halted:
            return
        self.torques = self.controller.step(self.reader.read(self.data))

    def record(self, i: int) -> None:
        if self.halted:
            return
        tl = self.controller.last
        assert tl is not None
        for key in TELEMETRY_KEYS:
            self.rows[key].append(getattr(tl, key))

    def verdict(self, i: int) -> Verdict | None:
        return self.outcome  # found by the physics of step i - 1

    def actuate(self, i: int) -> None:
        if self.halted:
            return
        ctrl = np.zeros(self.model.nu)
        ctrl[self.reader.actuators.reshape(-1)] = self.torques
        self.data.ctrl[:] = ctrl

    def physics(self) -> None:
        if self.halted:
            return
        mujoco.mj_step2(self.model, self.data)
        # The row's tilt as MuJoCo holds it after the step: the tick state's, unless the
        # step reset a bad acceleration (then the reset state's, as the run always had).
        self.rows["tilt_rad"].append(_tilt(self.data.xmat[self.trunk].reshape(3, 3)))
        self.rows["foot_touch_n"].append(self.data.sensordata[self.touch].copy())
        if self.outcome is None:
            self.outcome = self._outcome()
            self.halted = self.outcome is not None and self.outcome.outcome is Outcome.DIVERGED

    def _outcome(self) -> Verdict | None:
        """Diverged or fell after this physics step, or None. The trunk's position and
        orientation are those of the step's first stage (mj_step2 integrates qpos but
        does not recompute the kinematics): the state the controller saw."""
        data = self.data
        finite = bool(np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel)))
        reason = divergence_reason(_warnings(data), finite)
        if reason is not None:
            return Verdict(Outcome.DIVERGED, reason, float(data.time))
        drop = self.z0 - float(data.xpos[self.trunk, 2])
        tilt = _tilt(data.xmat[self.trunk].reshape(3, 3))
        reason = fall_reason(drop, tilt, drop_body="trunk", tilt_body="trunk")
        if reason is not None:
            return Verdict(Outcome.FELL, reason, float(data.time))
        return None

    def trace(self) -> dict[str, np.ndarray]:
        return {k: np.asarray(v) for k, v in self.rows.items()}

    def ball_metrics(self) -> dict[str, float]:
        """What every controller reports of the ball (NaN where none): its first contact,
        its speed then, and when a perception trigger fired (none here: blind)."""
        swing = self.swing
        return {
            "impact_time_s": self.impact_time_s,
            "impact_ball_speed_m_s": self.impact_speed_m_s,
            "trigger_time_s": math.nan,
            "release_time_s": swing.release_time_s if swing else math.nan,
            "release_drop_height_m": swing.drop_height_m if swing else math.nan,
        }

    def close(self) -> None:
        """Free what the run holds beyond its arrays (nothing here; a camera: vision)."""


#: Controller name -> its run, where not `TrotRun` (`vision` registers
#: ``decoupling-ric-vision``: it subclasses the run, so this module cannot import it).
RUN_CLASSES: dict[str, type[TrotRun]] = {}


def run_trot(
    config: TrotConfig,
    controller_options: dict[str, Any] | None = None,
    run_class: type[TrotRun] = TrotRun,
) -> TrotResult:
    """Simulate ``config`` to its end (or shortly after a fall). Deterministic per seed.

    ``controller_options`` (keywords of `DecouplingTrotController`) and ``run_class`` (a
    subclass of the run whose hooks add to the world) serve the ablations of
    scripts/reproduce_paper000.py only; the job and the command never pass them.
    """
    wall0 = time.perf_counter()
    registered = RUN_CLASSES.get(config.controller)
    run = registered(config) if registered else run_class(config, controller_options)
    try:
        end = run_episode(
            run,
            dt=run.model.opt.timestep,
            duration_s=config.duration_s,
            after_fall_s=AFTER_FALL_S,
        )
    finally:
        run.close()
    verdict = end.verdict or run.outcome  # or found by the physics of the last step
    if verdict is None:
        verdict = Verdict(Outcome.SURVIVED, SURVIVED_REASON, config.duration_s)
    trace = run.trace()
    survived = verdict.outcome is Outcome.SURVIVED
    return TrotResult(
        config=config,
        outcome=str(verdict.outcome),
        reason=verdict.reason,
        outcome_time_s=verdict.time_s,
        trace=trace,
        metrics={
            **trot_metrics(trace, config, None if survived else verdict.time_s),
            **run.ball_metrics(),
        },
        wall_time_s=time.perf_counter() - wall0,
    )
