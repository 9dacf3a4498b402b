"""Paper 004 sec. 4's quantities of one standing run, as pure functions of its trace."""

from __future__ import annotations

import numpy as np

from .params import ForceDistributionParams
from .scenario import StandConfig

#: Paper sec. 4: "CoM ... within +-0.03 m and the attitude of the body within +-0.04 rad".
PAPER_COM_BOUND_M = 0.03
PAPER_ANGLE_BOUND_RAD = 0.04
#: Settled: the horizontal CoM error back within a tenth of the paper's bound [m].
SETTLE_BAND_M = 0.1 * PAPER_COM_BOUND_M

_PARAMS = ForceDistributionParams()  # Table 1 (the controller's defaults)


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
    out["com_error_max_horizontal_m"] = float(horizontal.max())
    out["final_com_error_m"] = float(horizontal[-1])
    onset = config.onset_s if config.disturbed else 0.0
    out["settling_time_s"] = (
        settling_time(t, horizontal, onset, SETTLE_BAND_M) if config.disturbed else nan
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
    # sqrt(2 g dh) of a ball; 0 for a push or none
    out["impact_speed_m_s"] = config.impact_speed_m_s if config.disturbance == "ball" else 0.0
    out["peak_trunk_drop_m"] = float(trace["trunk_drop_m"].max())
    out["peak_foot_tilt_rad"] = float(trace["foot_tilt_rad"].max())
    return out
