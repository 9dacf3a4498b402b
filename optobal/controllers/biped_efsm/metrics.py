"""What a paper 001 run reports, from its trace (`walk.SERIES`) and its landings.

Every metric is a float (NaN where undefined). Wall-clock metrics have "wall" in their
name (`optobal.runs.row.is_volatile`): they differ between two executions of a run.
"""

from __future__ import annotations

import numpy as np

from optobal.controllers.biped_efsm.efsm import WalkState
from optobal.controllers.biped_efsm.scenario import WalkScenario
from optobal.robots.biped_efsm import ROBOT_MASS_KG
from optobal.runs.units import GRAVITY_M_S2

#: The metric `compare` and `report` show first: the largest joint-torque jump within
#: `TRANSITION_WINDOW_S` of an E-FSM transition, the continuity the state-transition
#: parameter epsilon is for (paper 001 sec. IV-B, Fig. 14; NaN without a transition).
HEADLINE_METRIC = "transition_torque_jump_max_n_m"
#: Window around each E-FSM transition in which torque jumps are measured [s].
TRANSITION_WINDOW_S = 0.005
NAN = float("nan")

Series = dict[str, np.ndarray]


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


def _states(runs: list[tuple[str, float, float]], landings: list[dict]) -> dict[str, float]:
    m: dict[str, float] = {}
    for name in (WalkState.SSD, WalkState.SSA, WalkState.DS):
        d = [r[2] for r in runs if r[0] == name]
        m[f"{name.lower()}_mean_s"] = float(np.mean(d)) if d else NAN
        m[f"{name.lower()}_max_s"] = float(np.max(d)) if d else NAN
    # how long the run stood at its end (STAND after STOP; the task stand: all of it)
    m["stand_s"] = runs[-1][2] if runs and runs[-1][0] == WalkState.STAND else 0.0
    m["ssd_omitted"] = float(sum(1 for r in runs if r[0] == "SSD" and r[2] <= 0.0015))
    m["steps_landed"] = float(len(landings))
    return m


def _landings(s: Series, landings: list[dict]) -> dict[str, float]:
    """Distance, speed, landing error and tilt of the footsteps (Experiment #1)."""
    m: dict[str, float] = {}
    t = s["t"]
    if not landings:
        m["landing_tilt_max_rad"] = NAN
        m["walk_distance_m"] = m["walk_time_s"] = m["walk_speed_m_s"] = NAN
        m["landing_error_mean_m"] = NAN
        return m
    t_last = landings[-1]["t"]
    i_last = int(np.searchsorted(t, t_last))
    dist = float(s["com"][i_last, 0] - s["com"][0, 0])
    m["walk_distance_m"] = dist
    m["walk_time_s"] = float(t_last)
    m["walk_speed_m_s"] = dist / t_last if t_last > 0 else NAN
    err = [
        float(np.linalg.norm(ld["position"][:2] - ld["target"][:2]))
        for ld in landings
        if ld["target"] is not None and np.all(np.isfinite(ld["target"]))
    ]
    m["landing_error_mean_m"] = float(np.mean(err)) if err else NAN
    m["landing_tilt_max_rad"] = float(max(ld["tilt_rad"] for ld in landings))
    return m


def _cop(s: Series) -> dict[str, float]:
    """Expected (eq. 18, 22) vs measured (ankle F/T) CoP, Fig. 15, where both exist."""
    ok = np.all(np.isfinite(s["cop_expected"]), axis=1) & np.all(
        np.isfinite(s["cop_measured"]), axis=1
    )
    err = np.linalg.norm(s["cop_expected"][ok] - s["cop_measured"][ok], axis=1)
    return {
        "cop_error_median_m": float(np.median(err)) if err.size else NAN,
        "cop_error_p90_m": float(np.percentile(err, 90)) if err.size else NAN,
        "cop_error_within_0_02_fraction": float(np.mean(err <= 0.02)) if err.size else NAN,
    }


def _torques(s: Series) -> dict[str, float]:
    """Torque continuity at the E-FSM transitions (Fig. 14) and the peak torque."""
    m: dict[str, float] = {}
    t, tau, state = s["t"], s["torque"], s["state"]
    if tau.shape[0] <= 2:
        return m
    jumps = np.max(np.abs(np.diff(tau, axis=0)), axis=1)  # (T - 1,)
    change = np.flatnonzero(state[1:] != state[:-1]) + 1
    w = int(round(TRANSITION_WINDOW_S / (t[1] - t[0])))
    near = [jumps[max(0, c - w) : c + w].max() for c in change if c < jumps.size]
    m["transition_torque_jump_max_n_m"] = float(np.max(near)) if near else NAN
    m["transition_torque_jump_median_n_m"] = float(np.median(near)) if near else NAN
    # per kind of contact switch: the jump in the period of the switch
    for kind, (a, b) in (("ds_to_ssd", ("DS", "SSD")), ("ssa_to_ds", ("SSA", "DS"))):
        at = [jumps[c - 1] for c in change if state[c - 1] == a and state[c] == b]
        m[f"{kind}_torque_jump_max_n_m"] = float(np.max(at)) if at else NAN
    m["torque_jump_max_n_m"] = float(jumps.max())
    m["peak_torque_n_m"] = float(np.abs(tau).max())
    return m


def _switches(s: Series, physics_s: float) -> dict[str, float]:
    """What epsilon removes, blocked swings, balancing, and the cost per step."""
    m: dict[str, float] = {}
    t, state = s["t"], s["state"]
    # what epsilon removes (section IV-B, appendix C): the expected force on the foot that
    # is unloaded, in the last DS period before the contact switch
    ends = [
        s["unloading_force_n"][c - 1]
        for c in np.flatnonzero(state[1:] != state[:-1]) + 1
        if state[c - 1] == "DS" and state[c] in ("SSD", "STOP")
    ]
    m["unloading_force_at_switch_max_n"] = float(np.max(ends)) if ends else NAN
    blocked = s["swing_blocked"].astype(bool)
    m["blocked_swings"] = float(
        np.count_nonzero(blocked[1:] & ~blocked[:-1]) + int(blocked[:1].sum())
    )
    m["balancing_fraction"] = float(np.mean(s["balancing"])) if t.size else NAN
    m["wbc_wall_ms_per_step"] = float(np.mean(s["wbc_s"]) * 1e3) if t.size else NAN
    m["physics_wall_ms_per_step"] = physics_s / max(t.size, 1) * 1e3
    return m


def _contacts(s: Series) -> dict[str, float]:
    """Forces on the obstacle (Experiment #2) and of the ball, feet and CoM at the end."""
    m: dict[str, float] = {}
    t, state, force = s["t"], s["state"], s["obstacle_force_n"]
    m["obstacle_force_max_n"] = float(force.max()) if t.size else 0.0
    # what the paper reports (~32 N, Experiment #2) is the force on the blocked *swing*
    # foot: samples in single support with the foot touching; the max includes the
    # impact when the foot meets the face. In DS the landed foot can also rest against
    # the face (the WBC's internal force between the feet then loads it), reported apart.
    touching = force > 1.0
    single = np.isin(state, ["SSD", "SSA", "STOP"])
    for name, mask in (("swing", touching & single), ("ds", touching & ~single)):
        f = force[mask]
        m[f"obstacle_force_{name}_median_n"] = float(np.median(f)) if f.size else 0.0
        m[f"obstacle_force_{name}_max_n"] = float(f.max()) if f.size else 0.0
    m["ball_force_max_n"] = float(s["ball_force_n"].max()) if t.size else 0.0
    # the first ball-robot contact (issue 20): the period whose physics step made it
    hit = np.flatnonzero(s["ball_force_n"] > 0.0)
    m["impact_time_s"] = float(t[hit[0]]) if hit.size else NAN
    m["right_foot_max_x_m"] = float(s["sole_r"][:, 0].max()) if t.size else NAN
    m["com_final_x_m"] = float(s["com"][-1, 0]) if t.size else NAN
    return m


def _push(s: Series, runs: list) -> dict[str, float]:
    """Experiment #3 (push or hand): the CoM's slowest speed and the longest SSA while
    the push or the hand is at least half on."""
    m: dict[str, float] = {}
    t = s["t"]
    pushing = s["hold"] >= 0.5
    if pushing.any():
        m["push_com_speed_min_m_s"] = float(np.min(np.abs(s["xd_m"][pushing])))
        m["push_ssa_max_s"] = max(
            (r[2] for r in runs if r[0] == "SSA" and r[1] < t[pushing][-1]
             and r[1] + r[2] > t[pushing][0]),
            default=NAN,
        )  # fmt: skip
    return m


def _block(s: Series, landings: list[dict], gravity_m_s2: float) -> dict[str, float]:
    """Experiment #3 with the hand: the blocking force against the CoM's motion along
    x of O_w while fully engaged (the paper's ~75 N), its LIPM equilibrium
    m g (x_m - x_p^des) / z (eq. 1 with the CoM at rest), whether the SSA held, the
    CoM's speed, whether the hand ever pulled, and the steps after the release."""
    m: dict[str, float] = {}
    t, hold = s["t"], s["hold"]
    full = hold >= 1.0
    if not full.any():
        return m
    against = -s["hand_force_x_w"][full]  # > 0: against the CoM's motion to the swing foot
    m["block_force_median_n"] = float(np.median(against))
    m["block_force_max_n"] = float(np.max(against))
    m["block_pull_max_n"] = float(max(0.0, -np.min(against)))
    sole_z = np.where(s["support"] == "right", s["sole_r"][:, 2], s["sole_l"][:, 2])
    height = (s["com"][:, 2] - sole_z)[full]
    lipm = ROBOT_MASS_KG * gravity_m_s2 * (s["x_m"][full] - s["x_p_des"][full]) / height
    m["block_force_lipm_median_n"] = float(np.median(lipm))
    m["block_ssa_fraction"] = float(np.mean(s["state"][full] == "SSA"))
    m["block_com_speed_max_m_s"] = float(np.max(np.abs(s["xd_m"][full])))
    m["block_engaged_s"] = float(t[hold > 0.0][-1] - t[hold > 0.0][0])
    release = float(t[hold > 0.0][-1])
    m["steps_after_release"] = float(sum(1 for ld in landings if ld["t"] > release))
    return m


def walk_metrics(
    scenario: WalkScenario, s: Series, landings: list[dict], physics_s: float
) -> dict[str, float]:
    """Every metric of a run (the paper's quantities, section VI)."""
    runs = state_durations(s["t"], s["state"])
    m = _states(runs, landings)
    m.update(_landings(s, landings))
    m.update(_cop(s))
    m.update(_torques(s))
    m.update(_switches(s, physics_s))
    m.update(_contacts(s))
    if scenario.held:
        m.update(_push(s, runs))
    if scenario.disturbance == "block":
        m.update(_block(s, landings, GRAVITY_M_S2))
    return m
