"""Metrics of one run, computed from its trace (pure functions of arrays)."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass
class Trace:
    """Time series of one run, one row per supervisor tick (5 ms, 200 Hz)."""

    time_s: NDArray[np.float64]  # (T,)
    cop: NDArray[np.float64]  # (T, 3) combined CoP, world [m] (NaN when airborne)
    com: NDArray[np.float64]  # (T, 3)
    ball: NDArray[np.float64]  # (T, 3) ball centre, world [m]
    ball_speed: NDArray[np.float64]  # (T,) [m/s]
    ball_contact: NDArray[np.bool_]  # (T,)
    motor_torque: NDArray[np.float64]  # (T, 12) [N m]
    saturated: NDArray[np.bool_]  # (T,) any motor at its limit
    k_p_mean: NDArray[np.float64]  # (T,) mean motor stiffness [N m/rad]
    sole_tilt: NDArray[np.float64]  # (T,) the larger of the two soles' tilts [rad]


@dataclass(frozen=True)
class Metrics:
    impact_time_s: float  # first ball-robot contact (NaN: none)
    impact_speed_mps: float  # ball speed just before first contact
    peak_cop_excursion: float  # max |CoP - polygon centre| along the approach / half-length
    peak_com_displacement_m: float  # max horizontal CoM distance from its value at release
    settling_time_s: float  # after impact, until the CoM speed stays below 2 cm/s (NaN: never)
    peak_motor_torque_nm: float
    saturation_time_s: float  # time with at least one motor saturated
    peak_sole_tilt_rad: float  # max sole tilt from horizontal after release [rad]

    def to_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}


#: A peak CoP excursion at or above this fraction of the polygon's half-length counts as
#: the CoP at the polygon's edge (paper 003 Fig. 6-7: the feet rotate about it). Below 1:
#: the measured CoP of a sole about to rotate stays a few mm inside its edge (contact
#: patches, the ankle F/T).
COP_EDGE_FRACTION = 0.95
#: CoM speed under which the robot counts as settled [m/s]: sway of a quietly standing
#: compliant robot stays below it.
SETTLED_COM_SPEED_MPS = 0.02


def compute_metrics(
    trace: Trace,
    release_time_s: float,
    polygon_center: NDArray[np.float64],
    polygon_half_length_m: float,
    approach_direction: NDArray[np.float64],
    dt: float,
) -> Metrics:
    t = trace.time_s
    after = t >= release_time_s
    contact_idx = np.flatnonzero(trace.ball_contact)
    impact_time = float(t[contact_idx[0]]) if contact_idx.size else float("nan")
    # the last sample before the first contact: the trace is sampled at 200 Hz and the
    # contact decelerates the ball within a few ms (at the bottom of the swing the speed
    # is at its maximum, so the sample before is within 0.1 % of the impact speed)
    impact_speed = (
        float(trace.ball_speed[max(contact_idx[0] - 1, 0)]) if contact_idx.size else float("nan")
    )
    d = np.asarray(approach_direction[:2], dtype=np.float64)
    along = (trace.cop[:, :2] - polygon_center[:2]) @ d
    valid = after & np.isfinite(along)
    peak_cop = float(np.max(np.abs(along[valid])) / polygon_half_length_m) if valid.any() else 1.0
    i0 = int(np.argmax(after)) if after.any() else 0
    disp = np.linalg.norm(trace.com[:, :2] - trace.com[i0, :2], axis=1)
    peak_com = float(np.max(disp[after])) if after.any() else 0.0
    settling = float("nan")
    if contact_idx.size:
        speed = np.linalg.norm(np.gradient(trace.com[:, :2], dt, axis=0), axis=1)
        post = np.flatnonzero(t >= impact_time)
        moving = post[speed[post] > SETTLED_COM_SPEED_MPS]
        if moving.size == 0:
            settling = 0.0
        elif moving[-1] < len(t) - 1:
            settling = float(t[moving[-1] + 1] - impact_time)
    return Metrics(
        impact_time_s=impact_time,
        impact_speed_mps=impact_speed,
        peak_cop_excursion=peak_cop,
        peak_com_displacement_m=peak_com,
        settling_time_s=settling,
        peak_motor_torque_nm=float(np.max(np.abs(trace.motor_torque))) if len(t) else 0.0,
        saturation_time_s=float(np.count_nonzero(trace.saturated) * dt),
        peak_sole_tilt_rad=float(np.max(trace.sole_tilt[after])) if after.any() else 0.0,
    )
