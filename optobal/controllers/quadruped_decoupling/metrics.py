"""Paper 000's quantities of a trot, as pure functions of its trace (sec. 4, eq. 33).

Ranges are max - min over the steady window; the disturbance metrics are run-wide after
the onset. Every metric is a float (NaN where undefined).
"""

from __future__ import annotations

import math

import numpy as np

from .params import DIAGONALS
from .scenario import TrotConfig

#: Start of the steady-state window [s] (paper sec. 4.2: "only the steady condition is
#: studied"; our start-up transient from rest settles within ~3 s). Runs shorter than
#: twice this use their second half.
STEADY_START_S = 5.0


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


#: A foot counts as down when its touch sensor reads more than this [N] (its lower leg
#: weighs 1.3 N; a loaded stance foot carries ~220 N).
TOUCH_THRESHOLD_N = 1.0
#: A swing foot's touch-down is looked for after this much of its swing [s]: the lift-off
#: itself (a foot still unloading) is not a touch-down.
TOUCHDOWN_SEARCH_FROM_S = 0.1


def gait_metrics(trace: dict[str, np.ndarray], w: np.ndarray) -> dict[str, float]:
    """What sets the speed, per half period (one diagonal's stance) starting in window `w`:

    - ``touchdown_phase_s``: mean time into the half period at which a swing foot first
      touches down (eq. 27 puts it at Q T_fly = 0.47 s);
    - ``switch_speed_m_s`` and ``switch_speed_spread_m_s``: mean and standard deviation
      of the x speed at the switches (a steady trot repeats it; a step-to-step
      oscillation does not);
    - ``switch_lateral_speed_m_s``: mean |y speed| at the switches;
    - ``ric_lateral_ratio``: realised sum |F_y| over sum |F_x| while RIC acts (eq. 31 with
      a passive y: the horizontal force of a diagonal stance with no moment about the CoM
      lies along the support line, whose slope here is ~0.5); NaN without RIC;
    - ``ric_speed_m_s``: mean x speed while RIC acts (what eq. 3's B_px (V_d - V) acts
      on: the mid-stance speed); NaN without RIC.
    """
    t, stance = trace["time_s"], trace["stance"]
    vel, touch = trace["com_velocity_m_s"], trace["foot_touch_n"]
    starts = np.flatnonzero(w & np.r_[False, np.diff(stance) != 0])
    ends = np.r_[starts[1:], len(t)] if len(starts) else starts
    phases = []
    for a, b in zip(starts, ends, strict=True):
        swing = list(DIAGONALS[1 - int(stance[a])])
        late = (t[a:b] - t[a]) > TOUCHDOWN_SEARCH_FROM_S
        down = np.flatnonzero(late & (touch[a:b, swing] > TOUCH_THRESHOLD_N).any(axis=1))
        if len(down):
            phases.append(t[a + down[0]] - t[a])
    ric = w & trace["intervening"].astype(bool)
    wrench = trace["wrench_realised"]
    # Unsigned: the lateral pushes of the two diagonals point opposite ways.
    jx, jy = float(np.abs(wrench[ric, 0]).sum()), float(np.abs(wrench[ric, 1]).sum())
    nan = float("nan")
    return {
        "touchdown_phase_s": float(np.mean(phases)) if phases else nan,
        "switch_speed_m_s": float(np.mean(vel[starts, 0])) if len(starts) else nan,
        "switch_speed_spread_m_s": float(np.std(vel[starts, 0])) if len(starts) else nan,
        "switch_lateral_speed_m_s": float(np.mean(np.abs(vel[starts, 1]))) if len(starts) else nan,
        "ric_lateral_ratio": jy / jx if ric.any() and jx != 0.0 else nan,
        "ric_speed_m_s": float(vel[ric, 0].mean()) if ric.any() else nan,
    }


def steady_window(duration_s: float) -> tuple[float, float]:
    """The steady-state window [start, end] of a run of ``duration_s`` [s]."""
    start = STEADY_START_S if duration_s >= 2 * STEADY_START_S else duration_s / 2.0
    return start, duration_s


def trot_metrics(
    trace: dict[str, np.ndarray], config: TrotConfig, fell_at_s: float | None = None
) -> dict[str, float]:
    """Paper 000 sec. 4 quantities over the steady window, plus run-wide peaks.

    Ranges are max - min over the window. ``lateral_max_m`` is max |y - y_0| (P_Ymax of
    eq. 33, y_0 the start). For a disturbed run the steady window is taken before the
    disturbance when it ends there; the disturbance metrics are run-wide after it. For a
    run that fell or diverged (``fell_at_s``) the window ends there: it describes the trot,
    not the fall.
    """
    t = trace["time_s"]
    nan = float("nan")
    out: dict[str, float] = {}
    start, end = steady_window(config.duration_s)
    if config.disturbance != "none" and config.onset_s > start:
        end = config.onset_s
    if fell_at_s is not None:
        end = min(end, fell_at_s)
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
        e_index = (
            evaluation_index(v_ave, float(lat.max()), config.speed_m_s)
            if config.speed_m_s > 0
            else nan
        )
        out.update(  # the headline and E first: the run's summary block shows the first few
            average_speed_m_s=v_ave,
            evaluation_index=e_index,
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
        out.update(gait_metrics(trace, w))
    torque = trace["torque_n_m"]
    out["peak_torque_n_m"] = float(np.abs(torque).max()) if len(t) else nan
    out["distance_m"] = float(com[-1, 0] - com[0, 0]) if len(t) else nan
    if config.disturbance != "none" and len(t):
        after = t >= config.onset_s
        if after.any():
            i0 = int(np.argmax(after))
            out["peak_tilt_after_disturbance_rad"] = float(trace["tilt_rad"][after].max())
            out["peak_lateral_deviation_m"] = float(np.abs(com[after, 1] - com[i0, 1]).max())
            out["peak_height_drop_m"] = float((com[0, 2] - com[after, 2]).max())
    return out
