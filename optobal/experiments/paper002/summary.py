"""Measurements of the paper-002 reproduction -> the summary its document is rendered from.

The paper's values (PAPER_*, and Table 2's `PAPER_TABLE2` in `paper_eval`) and the
tolerances of the verdicts (TOL_*) live here; `side_by_side` computes each row of the
paper-against-ours table with its verdict. `optobal.experiments.paper002.document` only
formats what `summarise` returns.
"""

from __future__ import annotations

from optobal.controllers.quadruped_zmp3d.paper_eval import PAPER_TABLE2, TABLE2_KEYS

#: The paper's numbers the side-by-side table compares with. Fig. 8a, 9 and 12 run 0 to
#: 18 s; Fig. 8a's CoG climbs about 2.2 m (eq. 35 rises 2.17 m); Fig. 12's axes (the
#: moments stay inside them): M13 in [-4, 2], M24 in [-2, 2] N m.
PAPER_DURATION_S = 18.0
PAPER_CLIMB_M = 2.2
PAPER_FIG12_NM = {"m13": (-4.0, 2.0), "m24": (-2.0, 2.0)}
#: Tolerances of the verdicts. Duration and climb: a second and 0.2 m, what Fig. 8a's
#: axes can be read to. ZMP tracking ("very small", Fig. 8a): RMS within 1 cm, a tenth of
#: the foot-to-diagonal distances the trot works with. Table 2's std and peaks: within a
#: factor of 2 of the paper's (our robot is Table 1's, our footholds and body attitude
#: our own); its means within 0.1 N m of the paper's (the paper's largest is 0.08).
TOL_DURATION_S = 1.0
TOL_CLIMB_M = 0.2
TOL_ZMP_RMS_MM = 10.0
TOL_RATIO = 2.0
TOL_MEAN_NM = 0.1


def _t2(rows: dict, part: str | None) -> dict[str, tuple[float, ...]]:
    """Table 2 as reduction -> the paper's six columns: the paper's (part None) or ours."""
    if part is None:
        return {r: tuple(v) for r, v in PAPER_TABLE2.items()}
    return {r: tuple(rows[r][f"{part}.{k}"] for k in TABLE2_KEYS) for r in rows}


def _doubling_best(t: dict) -> bool:
    """Doubling the step time gives the lowest std and peak of the four, both diagonals."""
    return all(t["double_step_time"][i] == min(v[i] for v in t.values()) for i in (0, 1, 4, 5))


def _cv_swing_raises_std(t: dict) -> bool:
    return all(t["constant_velocity_swing"][i] > t["none"][i] for i in (0, 1))


def _roll_lowers_peak(t: dict) -> bool:
    return max(t["roll_adjustment"][4:]) < max(t["none"][4:])


def _worst_ratio(ours: dict, paper: dict, cols: tuple[int, ...]) -> float:
    """The largest factor between ours and the paper's over the columns and variants."""
    return max(max(ours[r][i] / paper[r][i], paper[r][i] / ours[r][i]) for r in paper
               for i in cols)  # fmt: skip


def _worst_difference(ours: dict, paper: dict, cols: tuple[int, ...]) -> float:
    return max(abs(ours[r][i] - paper[r][i]) for r in paper for i in cols)


def _yes(flag: bool) -> str:
    return "yes" if flag else "no"


def side_by_side(m: dict) -> list[dict]:
    """The rows of the paper-against-ours table, each with its verdict."""
    p = m["plan"]
    rows = [_plan_row(p)]
    rows.append(
        {
            "what": "duration of the climb (Fig. 8a, 9, 12)",
            "paper": f"{PAPER_DURATION_S:g} s",
            "ours": f"{p['duration_s']:g} s",
            "tolerance": f"within {TOL_DURATION_S:g} s",
            "reproduced": abs(p["duration_s"] - PAPER_DURATION_S) <= TOL_DURATION_S,
        }
    )
    rows.append(
        {
            "what": "CoG climb (Fig. 8a, z)",
            "paper": f"about {PAPER_CLIMB_M:g} m",
            "ours": f"{p['cog_climb_m']:.2f} m",
            "tolerance": f"within {TOL_CLIMB_M:g} m",
            "reproduced": abs(p["cog_climb_m"] - PAPER_CLIMB_M) <= TOL_CLIMB_M,
        }
    )
    rows.append(
        {
            "what": "resultant ZMP on the reference (Fig. 8a)",
            "paper": "very small",
            "ours": f"RMS {p['zmp_error_rms_mm']:.2f} mm",
            "tolerance": f"RMS within {TOL_ZMP_RMS_MM:g} mm",
            "reproduced": p["zmp_error_rms_mm"] <= TOL_ZMP_RMS_MM,
        }
    )
    for part, label in (
        ("total", "eq. 37 in full"),
        ("no_leg_gravity", "eq. 37 less the static leg-gravity moment"),
    ):
        rows.append(_fig12_row(p["moments"][part], label))
    rows += _table2_rows(m["table2"])
    return rows


def _plan_row(p: dict) -> dict:
    (lo, hi), (rmin, rmax) = p["hip_foot_m"], p["reach_m"]
    return {
        "what": "eq. 35 trotted end to end (Fig. 9): every hip-foot distance inside the "
        "leg's workspace",
        "paper": "traversed",
        "ours": f"{p['n_steps']} steps, hip-foot {lo:.3f}-{hi:.3f} m",
        "tolerance": f"inside {rmin:.3f}-{rmax:.3f} m",
        "reproduced": rmin <= lo and hi <= rmax,
    }


def _fig12_row(mom: dict, label: str) -> dict:
    inside = all(PAPER_FIG12_NM[d][0] <= mom[d]["min"] and mom[d]["max"] <= PAPER_FIG12_NM[d][1]
                 for d in ("m13", "m24"))  # fmt: skip
    paper = ", ".join(f"{d.upper()} in [{a:g}, {b:g}] N m" for d, (a, b) in PAPER_FIG12_NM.items())
    ours = ", ".join(f"{d.upper()} {mom[d]['min']:.2f} to {mom[d]['max']:.2f} N m"
                     for d in ("m13", "m24"))  # fmt: skip
    return {
        "what": f"Fig. 12 range, {label}",
        "paper": paper,
        "ours": ours,
        "tolerance": "inside Fig. 12's axes",
        "reproduced": inside,
    }


def _table2_rows(rows: dict) -> list[dict]:
    paper, total, rest = _t2(rows, None), _t2(rows, "total"), _t2(rows, "no_leg_gravity")
    out = []
    for what, test in (("Table 2: doubling the step time gives the lowest std and peaks",
                        _doubling_best),
                       ("Table 2: the constant-velocity swing raises the std",
                        _cv_swing_raises_std),
                       ("Table 2: the roll adjustment lowers the larger peak",
                        _roll_lowers_peak)):  # fmt: skip
        out.append(
            {
                "what": what,
                "paper": _yes(test(paper)),
                "ours": _yes(test(total)),
                "tolerance": "the same answer",
                "reproduced": test(paper) == test(total),
            }
        )
    for what, cols in (
        ("Table 2: std of every variant", (0, 1)),
        ("Table 2: peak of every variant", (4, 5)),
    ):
        worst = _worst_ratio(total, paper, cols)
        out.append(
            {
                "what": what,
                "paper": "Table 2",
                "ours": f"worst factor {worst:.2f}",
                "tolerance": f"within a factor {TOL_RATIO:g}",
                "reproduced": worst <= TOL_RATIO,
            }
        )
    for what, ours in (("Table 2: mean of every variant, eq. 37 in full", total),
                       ("Table 2: mean of every variant, less the static leg-gravity moment",
                        rest)):  # fmt: skip
        worst = _worst_difference(ours, paper, (2, 3))
        out.append(
            {
                "what": what,
                "paper": "Table 2",
                "ours": f"worst difference {worst:.3f} N m",
                "tolerance": f"within {TOL_MEAN_NM:g} N m",
                "reproduced": worst <= TOL_MEAN_NM,
            }
        )
    return out


def summarise(measurements: dict, meta: dict) -> dict:
    """The measurements, the run's facts and the side-by-side verdicts."""
    rows = side_by_side(measurements)
    return {**measurements, "meta": meta, "side_by_side": rows,
            "verdicts": {"reproduced": sum(r["reproduced"] for r in rows), "rows": len(rows)},
            "paper_table2": {r: list(v) for r, v in PAPER_TABLE2.items()},
            "paper_values": {"duration_s": PAPER_DURATION_S, "climb_m": PAPER_CLIMB_M,
                             "fig12_nm": {d: list(v) for d, v in PAPER_FIG12_NM.items()}},
            "tolerances": {"duration_s": TOL_DURATION_S, "climb_m": TOL_CLIMB_M,
                           "zmp_rms_mm": TOL_ZMP_RMS_MM, "ratio": TOL_RATIO,
                           "mean_nm": TOL_MEAN_NM}}  # fmt: skip
