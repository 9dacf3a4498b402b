"""Paper 001 scenarios (section VI) on the DYROS-RED-like biped: one run from a config.

`run_walk(WalkConfig(...)) -> WalkResult`; `WalkResult.summary()` is the flat row shape of
the common runner (robot, controller, scenario, scenario_hash, outcome, reason, metrics,
wall_time_s, sim_time_s).

Scenarios (the walking pattern and the scene):
- ``forward``: Experiment #1, 0.1 m steps, 11 footsteps, flat floor;
- ``obstacle``: Experiment #2, 0.1 m steps toward a heavy obstacle in front of the right foot;
- ``push``: Experiment #3, walking in place, 75 N on the upper body for 2 s;
- ``in_place``: walking in place (step length 0); ``stand``: double support, no steps.
Disturbances: ``none``, ``push`` (the Experiment #3 push), ``pendulum`` (the cross-robot
ball pendulum, DESIGN.md, scaled to body mass: scenes/biped_efsm/scene_pendulum.xml).
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any

import mujoco
import numpy as np

from optobal.controllers.biped_efsm.controller import EfsmWalkingController, FootstepPlan
from optobal.controllers.biped_efsm.efsm import WalkState
from optobal.controllers.biped_efsm.params import (
    FORWARD_STEPS,
    HOME_KEY,
    JOINTS,
    PENDULUM_JOINT,
    PUSH_DURATION_S,
    PUSH_FORCE_N,
    SCENE_XML,
    SIDES,
    STEP_LENGTH_M,
    UPPER_BODY,
    EfsmParams,
    WbcParams,
    sole_site,
)
from optobal.controllers.biped_efsm.wbc import cross3
from optobal.runs.identity import ScenarioIdentity
from optobal.runs.outcome import FALL_PELVIS_DROP_M, FALL_TORSO_TILT_RAD, Outcome
from optobal.runs.row import run_summary

ROBOT_NAME = "biped_efsm"
CONTROLLER_NAME = "efsm_oswbc"
SCENARIOS = ("forward", "obstacle", "push", "in_place", "stand")
DISTURBANCES = ("none", "push", "pendulum")
#: footsteps per scenario when `steps` is not given
DEFAULT_STEPS = {"forward": FORWARD_STEPS, "obstacle": 14, "push": 14, "in_place": 10, "stand": 0}
STEP_LENGTH = {"forward": STEP_LENGTH_M, "obstacle": STEP_LENGTH_M, "push": 0.0,
               "in_place": 0.0, "stand": 0.0}  # fmt: skip
#: Table I's r for this model [m] (paper: 0.08 m for DYROS RED)
R_MODEL_M = 0.06
#: a run ends this long after the machine stands [s] (STOP then STAND, ours: measured
#: to hold 10 s after 5 steps and 3 s after 2, 5, 11 steps forward, walking in place,
#: the obstacle and the push, docs)
SETTLE_AFTER_STAND_S = 3.0
#: how long a pendulum run is watched after the release [s]
PENDULUM_WATCH_S = 3.0
#: vertical force above which a foot counts as loaded for the measured CoP [N]
CONTACT_FORCE_N = 50.0
#: window around each E-FSM transition in which torque jumps are measured [s]
TRANSITION_WINDOW_S = 0.005
#: pendulum ball travel limit: the ball's release angle from the drop height needs
#: dh < rod length (1.0 m in scene_pendulum.xml)
PENDULUM_ROD_M = 1.0


@dataclasses.dataclass(frozen=True)
class WalkConfig(ScenarioIdentity):
    """One paper 001 run. Validated on construction; `hash()` is stable across runs.

    scenario: one of SCENARIOS; epsilon: use the state-transition parameter (False: the
    paper's "without epsilon" comparison); seed: draws the initial joint perturbation;
    steps: footsteps (None: DEFAULT_STEPS); disturbance: one of DISTURBANCES (None: push
    for the push scenario, else none); duration_s: simulated time cap [s].
    """

    scenario: str = "forward"
    epsilon: bool = True
    seed: int = 0
    steps: int | None = None
    disturbance: str | None = None
    duration_s: float = 30.0
    push_force_n: float = PUSH_FORCE_N
    push_start_s: float = 2.5
    push_duration_s: float = PUSH_DURATION_S
    pendulum_drop_m: float = 0.13  # DESIGN.md "moderate" level
    pendulum_release_s: float = 1.0
    initial_perturbation_rad: float = 0.002  # std of the seeded joint offsets at start
    # Margin r of Table I for this model (the paper's 0.08 m was found empirically for
    # DYROS RED; section III-B-2's rule "r too large: the CoM stops too early and the swing
    # foot motion cannot be completed" is what 0.08 m does here; see the docs).
    r_m: float = R_MODEL_M

    def __post_init__(self) -> None:
        if self.scenario not in SCENARIOS:
            raise ValueError(f"scenario must be one of {SCENARIOS}, got {self.scenario!r}")
        if self.disturbance is None:
            object.__setattr__(self, "disturbance", "push" if self.scenario == "push" else "none")
        if self.disturbance not in DISTURBANCES:
            raise ValueError(f"disturbance must be one of {DISTURBANCES}, got {self.disturbance!r}")
        if self.steps is None:
            object.__setattr__(self, "steps", DEFAULT_STEPS[self.scenario])
        if not (isinstance(self.steps, int) and 0 <= self.steps <= 200):
            raise ValueError(f"steps must be an integer in [0, 200], got {self.steps!r}")
        if not isinstance(self.seed, int) or self.seed < 0:
            raise ValueError(f"seed must be an integer >= 0, got {self.seed!r}")
        if not (math.isfinite(self.duration_s) and 0.0 < self.duration_s <= 600.0):
            raise ValueError(f"duration_s must be in (0, 600], got {self.duration_s!r}")
        if not (math.isfinite(self.push_force_n) and 0.0 <= self.push_force_n <= 500.0):
            raise ValueError(f"push_force_n must be in [0, 500], got {self.push_force_n!r}")
        for name in ("push_start_s", "push_duration_s", "pendulum_release_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be finite and >= 0, got {value!r}")
        if not (0.0 < self.pendulum_drop_m < PENDULUM_ROD_M):
            raise ValueError(
                f"pendulum_drop_m must be in (0, {PENDULUM_ROD_M}), got {self.pendulum_drop_m!r}"
            )
        if not (math.isfinite(self.r_m) and 0.0 < self.r_m <= 0.2):
            raise ValueError(f"r_m must be in (0, 0.2], got {self.r_m!r}")
        if not (0.0 <= self.initial_perturbation_rad <= 0.05):
            raise ValueError(
                "initial_perturbation_rad must be in [0, 0.05], "
                f"got {self.initial_perturbation_rad!r}"
            )

    @property
    def scene(self) -> str:
        if self.disturbance == "pendulum":
            return "pendulum"
        return "obstacle" if self.scenario == "obstacle" else "flat"


@dataclasses.dataclass
class WalkResult:
    """Outcome, metrics and the time series of one run."""

    config: WalkConfig
    outcome: Outcome
    reason: str
    metrics: dict[str, float]
    series: dict[str, np.ndarray]
    landings: list[dict[str, Any]]
    wall_time_s: float
    sim_time_s: float

    def summary(self) -> dict[str, Any]:
        return run_summary(
            ROBOT_NAME,
            CONTROLLER_NAME,
            self.config,
            self.outcome,
            self.reason,
            self.metrics,
            self.wall_time_s,
            self.sim_time_s,
        )


def _push_force(config: WalkConfig, t: float, onset_s: float | None) -> float:
    """Push magnitude [N]: 0.2 s ramp up, hold, 0.4 s ramp down (a hand easing off),
    from onset_s for config.push_duration_s; 0 before the onset."""
    dur, f = config.push_duration_s, config.push_force_n
    if onset_s is None or not (onset_s <= t < onset_s + dur) or dur <= 0.0:
        return 0.0
    up, down = min(0.2, dur / 2), min(0.4, dur / 2)
    return f * min(1.0, (t - onset_s) / up, (onset_s + dur - t) / down)


def run_walk(
    config: WalkConfig, wbc_params: WbcParams | None = None, efsm_params: EfsmParams | None = None
) -> WalkResult:
    """Simulate one scenario at 1 kHz (physics and control) and score it.

    wbc_params / efsm_params override the paper defaults (for studies; `config.epsilon`
    and `config.r_m` still decide epsilon and r)."""
    wall0 = time.perf_counter()
    model = mujoco.MjModel.from_xml_path(str(SCENE_XML[config.scene]))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(HOME_KEY).id)
    rng = np.random.default_rng(config.seed)
    jq = np.array([model.joint(n).qposadr[0] for n in JOINTS])
    data.qpos[jq] += rng.normal(scale=config.initial_perturbation_rad, size=jq.size)
    pend_q = pend_v = None
    theta0 = 0.0
    if config.disturbance == "pendulum":
        j = model.joint(PENDULUM_JOINT)
        pend_q, pend_v = j.qposadr[0], j.dofadr[0]
        # the ball hangs in front of the robot (+x); released from the +x side
        theta0 = -math.acos(1.0 - config.pendulum_drop_m / PENDULUM_ROD_M)
        data.qpos[pend_q] = theta0
    mujoco.mj_forward(model, data)

    plan = FootstepPlan(n_steps=config.steps, step_length_m=STEP_LENGTH[config.scenario])
    efsm = dataclasses.replace(
        efsm_params or EfsmParams(), use_epsilon=config.epsilon, r_m=config.r_m
    )
    ctrl = EfsmWalkingController(efsm, wbc_params or WbcParams(), plan)
    ctrl.reset(model, data)
    ub = model.body(UPPER_BODY).id
    root_q = model.joint(model.body(UPPER_BODY).jntadr[0]).qposadr[0]
    z_ref = float(data.qpos[root_q + 2])
    sole_ids = {s: model.site(sole_site(s)).id for s in SIDES}
    foot_geoms = {s: model.geom(f"{s}_foot_collision").id for s in SIDES}
    obstacle = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "obstacle")
    ball = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "ball")

    rec: dict[str, list] = {k: [] for k in (
        "t", "state", "support", "x_p_des", "x_cp", "x_m", "xd_m", "x_s", "epsilon", "com",
        "cop_expected", "cop_measured", "cop_desired", "torque", "torque_swing",
        "unloading_force_n", "sole_r", "sole_l", "tilt_r", "tilt_l",
        "swing_target", "swing_blocked", "balancing", "wbc_s", "push_n", "obstacle_force_n",
        "ball_force_n",
    )}  # fmt: skip
    landings: list[dict[str, Any]] = []
    verdict: tuple[Outcome, str] | None = None
    stand_since: float | None = None
    n = int(round(config.duration_s / model.opt.timestep))
    physics_s = 0.0
    contact_force = np.zeros(6)
    prev_state = None
    push_onset: float | None = None
    for _ in range(n):
        t = float(data.time)
        if pend_q is not None and t < config.pendulum_release_s:
            data.qpos[pend_q], data.qvel[pend_v] = theta0, 0.0
        # Experiment #3: the push starts at the first SSA on the right foot after
        # push_start_s, against the CoM's motion toward the left swing foot, i.e. along
        # -x of O_w (world -y: a hand on the robot's left side), and blocks it.
        if (
            config.disturbance == "push"
            and push_onset is None
            and t >= config.push_start_s
            and ctrl.telemetry is not None
            and ctrl.telemetry.state == "SSA"
            and ctrl.telemetry.support == "right"
        ):
            push_onset = t
        push = _push_force(config, t, push_onset) if config.disturbance == "push" else 0.0
        data.xfrc_applied[ub, :] = 0.0
        data.xfrc_applied[ub, 1] = -push
        p0 = time.perf_counter()
        mujoco.mj_step1(model, data)
        physics_s += time.perf_counter() - p0
        data.ctrl[:] = ctrl.step(model, data)
        p0 = time.perf_counter()
        mujoco.mj_step2(model, data)
        physics_s += time.perf_counter() - p0
        tl = ctrl.telemetry
        # --- measured CoP from the ankle F/T sensors (monitoring, Fig. 15)
        wr = ctrl.measured_foot_wrenches(model, data)
        loaded = [s for s in SIDES if wr[s][2] > CONTACT_FORCE_N]
        cop_meas = np.full(2, np.nan)
        if loaded:
            f_tot = sum(wr[s][:3] for s in loaded)
            m_tot = sum(cross3(data.site_xpos[sole_ids[s]], wr[s][:3]) + wr[s][3:] for s in loaded)
            cop_meas = np.array([-m_tot[1] / f_tot[2], m_tot[0] / f_tot[2]])
        obstacle_f = ball_f = 0.0
        for i in range(data.ncon):
            con = data.contact[i]
            pair = {con.geom1, con.geom2}
            if obstacle >= 0 and obstacle in pair and pair & set(foot_geoms.values()):
                mujoco.mj_contactForce(model, data, i, contact_force)
                obstacle_f += float(np.linalg.norm(contact_force[:3]))
            if ball >= 0 and ball in pair:
                mujoco.mj_contactForce(model, data, i, contact_force)
                ball_f += float(np.linalg.norm(contact_force[:3]))
        if prev_state == "SSA" and tl.state in ("DS", "STAND"):
            foot = [s for s in SIDES if s != tl.support][0]
            landings.append({
                "t": t, "foot": foot,
                "position": data.site_xpos[sole_ids[foot]].copy(),
                "target": rec["swing_target"][-1].copy() if rec["swing_target"] else None,
                "tilt_rad": _tilt(data, sole_ids[foot]),
            })  # fmt: skip
        prev_state = tl.state
        for key, val in (
            ("t", t), ("state", tl.state), ("support", tl.support), ("x_p_des", tl.x_p_des),
            ("x_cp", tl.x_cp), ("x_m", tl.x_m), ("xd_m", tl.xd_m), ("x_s", tl.x_s),
            ("epsilon", tl.epsilon), ("com", tl.com), ("cop_expected", tl.cop_expected),
            ("cop_measured", cop_meas), ("cop_desired", tl.cop_desired), ("torque", tl.torque),
            ("torque_swing", tl.torque_swing), ("unloading_force_n", tl.unloading_force_n),
            ("sole_r", data.site_xpos[sole_ids["right"]].copy()),
            ("sole_l", data.site_xpos[sole_ids["left"]].copy()),
            ("tilt_r", _tilt(data, sole_ids["right"])), ("tilt_l", _tilt(data, sole_ids["left"])),
            ("swing_target", tl.swing_target), ("swing_blocked", tl.swing_blocked),
            ("balancing", tl.balancing),
            ("wbc_s", tl.wbc_time_s), ("push_n", push), ("obstacle_force_n", obstacle_f),
            ("ball_force_n", ball_f),
        ):  # fmt: skip
            rec[key].append(val)
        # --- outcome (thresholds in optobal.runs.outcome)
        warnings = int(data.warning.number.sum())
        if not np.all(np.isfinite(data.qpos)) or warnings:
            verdict = (Outcome.DIVERGED, "non-finite state" if warnings == 0 else "MuJoCo warning")
            break
        drop = z_ref - float(data.qpos[root_q + 2])
        tilt = math.acos(float(np.clip(data.xmat[ub][8], -1.0, 1.0)))
        if drop > FALL_PELVIS_DROP_M:
            verdict = (Outcome.FELL, f"upper body dropped {drop:.3f} m > {FALL_PELVIS_DROP_M} m")
            break
        if tilt > FALL_TORSO_TILT_RAD:
            verdict = (Outcome.FELL, f"upper body tilted {tilt:.2f} rad > {FALL_TORSO_TILT_RAD}")
            break
        # --- end: standing for a while after the last step and after the disturbance
        if config.disturbance == "push":
            done_at = math.inf if push_onset is None else push_onset + config.push_duration_s
        elif config.disturbance == "pendulum":
            done_at = config.pendulum_release_s + PENDULUM_WATCH_S
        else:
            done_at = 0.0
        if tl.state == "STAND" and config.steps > 0:
            stand_since = t if stand_since is None else stand_since
            if t - stand_since >= SETTLE_AFTER_STAND_S and t >= done_at:
                break
    series = {k: np.array(v) for k, v in rec.items()}
    outcome, reason = verdict or (Outcome.SURVIVED, "standing at the end")
    metrics = _metrics(config, series, landings, physics_s)
    return WalkResult(
        config=config,
        outcome=outcome,
        reason=reason,
        metrics=metrics,
        series=series,
        landings=landings,
        wall_time_s=time.perf_counter() - wall0,
        sim_time_s=float(data.time),
    )


def _tilt(data: mujoco.MjData, site: int) -> float:
    """Angle between a sole's normal and the world vertical [rad] (0: the foot is flat)."""
    return math.acos(float(np.clip(data.site_xmat[site][8], -1.0, 1.0)))


def state_durations(t: np.ndarray, state: np.ndarray) -> list[tuple[str, float, float]]:
    """Consecutive runs of the E-FSM state: (state, start [s], duration [s])."""
    out: list[tuple[str, float, float]] = []
    if t.size == 0:
        return out
    dt = float(t[1] - t[0]) if t.size > 1 else 0.001
    start = 0
    for i in range(1, t.size + 1):
        if i == t.size or state[i] != state[start]:
            out.append((str(state[start]), float(t[start]), float(t[i - 1] - t[start] + dt)))
            start = i
    return out


def _metrics(
    config: WalkConfig, s: dict[str, np.ndarray], landings: list[dict], physics_s: float
) -> dict[str, float]:
    nan = float("nan")
    m: dict[str, float] = {}
    t = s["t"]
    runs = state_durations(t, s["state"])
    for name in (WalkState.SSD, WalkState.SSA, WalkState.DS):
        d = [r[2] for r in runs if r[0] == name]
        m[f"{name.lower()}_mean_s"] = float(np.mean(d)) if d else nan
        m[f"{name.lower()}_max_s"] = float(np.max(d)) if d else nan
    # how long the run stood at its end (STAND after STOP; the scenario stand: all of it)
    m["stand_s"] = runs[-1][2] if runs and runs[-1][0] == WalkState.STAND else 0.0
    m["ssd_omitted"] = float(sum(1 for r in runs if r[0] == "SSD" and r[2] <= 0.0015))
    m["steps_landed"] = float(len(landings))
    if landings:
        t_last = landings[-1]["t"]
        i_last = int(np.searchsorted(t, t_last))
        dist = float(s["com"][i_last, 0] - s["com"][0, 0])
        m["walk_distance_m"] = dist
        m["walk_time_s"] = float(t_last)
        m["walk_speed_m_s"] = dist / t_last if t_last > 0 else nan
        err = [
            float(np.linalg.norm(ld["position"][:2] - ld["target"][:2]))
            for ld in landings
            if ld["target"] is not None and np.all(np.isfinite(ld["target"]))
        ]
        m["landing_error_mean_m"] = float(np.mean(err)) if err else nan
        m["landing_tilt_max_rad"] = float(max(ld["tilt_rad"] for ld in landings))
    else:
        m["landing_tilt_max_rad"] = nan
        m["walk_distance_m"] = m["walk_time_s"] = m["walk_speed_m_s"] = nan
        m["landing_error_mean_m"] = nan
    # expected vs measured CoP (Fig. 15), while walking (not in STAND)
    ok = np.all(np.isfinite(s["cop_expected"]), axis=1) & np.all(
        np.isfinite(s["cop_measured"]), axis=1
    )
    err = np.linalg.norm(s["cop_expected"][ok] - s["cop_measured"][ok], axis=1)
    m["cop_error_median_m"] = float(np.median(err)) if err.size else nan
    m["cop_error_p90_m"] = float(np.percentile(err, 90)) if err.size else nan
    m["cop_error_within_0_02_fraction"] = float(np.mean(err <= 0.02)) if err.size else nan
    # torque continuity at transitions (Fig. 14)
    tau = s["torque"]
    if tau.shape[0] > 2:
        jumps = np.max(np.abs(np.diff(tau, axis=0)), axis=1)  # (T - 1,)
        change = np.flatnonzero(s["state"][1:] != s["state"][:-1]) + 1
        w = int(round(TRANSITION_WINDOW_S / (t[1] - t[0])))
        near = [jumps[max(0, c - w) : c + w].max() for c in change if c < jumps.size]
        m["transition_torque_jump_max_n_m"] = float(np.max(near)) if near else nan
        m["transition_torque_jump_median_n_m"] = float(np.median(near)) if near else nan
        # per kind of contact switch: the jump in the period of the switch
        for kind, (a, b) in (("ds_to_ssd", ("DS", "SSD")), ("ssa_to_ds", ("SSA", "DS"))):
            at = [jumps[c - 1] for c in change if s["state"][c - 1] == a and s["state"][c] == b]
            m[f"{kind}_torque_jump_max_n_m"] = float(np.max(at)) if at else nan
        m["torque_jump_max_n_m"] = float(jumps.max())
        m["peak_torque_n_m"] = float(np.abs(tau).max())
    # what epsilon removes (section IV-B, appendix C): the expected force on the foot that
    # is unloaded, in the last DS period before the contact switch
    ends = [
        s["unloading_force_n"][c - 1]
        for c in np.flatnonzero(s["state"][1:] != s["state"][:-1]) + 1
        if s["state"][c - 1] == "DS" and s["state"][c] in ("SSD", "STOP")
    ]
    m["unloading_force_at_switch_max_n"] = float(np.max(ends)) if ends else nan
    blocked = s["swing_blocked"].astype(bool)
    m["blocked_swings"] = float(
        np.count_nonzero(blocked[1:] & ~blocked[:-1]) + int(blocked[:1].sum())
    )
    m["balancing_fraction"] = float(np.mean(s["balancing"])) if t.size else nan
    m["wbc_step_ms_mean"] = float(np.mean(s["wbc_s"]) * 1e3) if t.size else nan
    m["physics_step_ms_mean"] = physics_s / max(t.size, 1) * 1e3
    m["obstacle_force_max_n"] = float(s["obstacle_force_n"].max()) if t.size else 0.0
    # what the paper reports (~32 N, Experiment #2) is the force on the blocked *swing*
    # foot: samples in single support with the foot touching; the max includes the
    # impact when the foot meets the face. In DS the landed foot can also rest against
    # the face (the WBC's internal force between the feet then loads it), reported apart.
    touching = s["obstacle_force_n"] > 1.0
    single = np.isin(s["state"], ["SSD", "SSA", "STOP"])
    for name, mask in (("swing", touching & single), ("ds", touching & ~single)):
        f = s["obstacle_force_n"][mask]
        m[f"obstacle_force_{name}_median_n"] = float(np.median(f)) if f.size else 0.0
        m[f"obstacle_force_{name}_max_n"] = float(f.max()) if f.size else 0.0
    m["ball_force_max_n"] = float(s["ball_force_n"].max()) if t.size else 0.0
    m["right_foot_max_x_m"] = float(s["sole_r"][:, 0].max()) if t.size else nan
    m["com_final_x_m"] = float(s["com"][-1, 0]) if t.size else nan
    if config.disturbance == "push":
        pushing = s["push_n"] > 0.5 * config.push_force_n
        if pushing.any():
            m["push_com_speed_min_m_s"] = float(np.min(np.abs(s["xd_m"][pushing])))
            m["push_ssa_max_s"] = max(
                (r[2] for r in runs if r[0] == "SSA" and r[1] < t[pushing][-1]
                 and r[1] + r[2] > t[pushing][0]),
                default=nan,
            )  # fmt: skip
    return m


# --- common runner ------------------------------------------------------------------------
#: Controller names for the common runner: the paper's E-FSM + OS-WBC with the
#: state-transition parameter epsilon (section IV-B) and without it (section VI-D-1).
CONTROLLERS = (CONTROLLER_NAME, f"{CONTROLLER_NAME}_no_epsilon")
_CONTROLLER_EPSILON = {CONTROLLERS[0]: True, CONTROLLERS[1]: False}


def _config_from_flat(flat: dict[str, Any]) -> tuple[str, WalkConfig]:
    d = dict(flat)
    controller = d.pop("controller", CONTROLLERS[0])
    if controller not in _CONTROLLER_EPSILON:
        raise ValueError(f"controller must be one of {CONTROLLERS}, got {controller!r}")
    epsilon = _CONTROLLER_EPSILON[controller]
    if "epsilon" in d and bool(d["epsilon"]) != epsilon:
        raise ValueError(
            f"epsilon={d['epsilon']!r} contradicts controller={controller!r} "
            f"(which sets epsilon={epsilon})"
        )
    d["epsilon"] = epsilon
    return controller, WalkConfig.from_dict(d)


def scenario_from_dict(partial: dict[str, Any]) -> dict[str, Any]:
    """A validated full flat scenario from a partial one: {"controller": one of
    CONTROLLERS, **WalkConfig fields}, defaults resolved (per-scenario steps, disturbance).
    Raises ValueError naming the offending field."""
    controller, config = _config_from_flat(partial)
    return {"controller": controller, **config.to_dict()}


def run_job(scenario: dict[str, Any]) -> dict[str, Any]:
    """Common-runner entry: a full flat scenario (see scenario_from_dict) ->
    run_walk(...).summary() with its "controller" set to the scenario's controller."""
    controller, config = _config_from_flat(scenario)
    summary = run_walk(config).summary()
    summary["controller"] = controller
    return summary
