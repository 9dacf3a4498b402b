"""The paper-002 results document states only numbers that come from its run, and its
"reproduced" verdicts follow the numbers by the script's stated tolerances.

The script (scripts/reproduce_paper002.py) measures, summarises and renders with
`optobal.experiments.paper002`; these tests render synthetic measurements (the real run
takes half an hour): the literal text of the script and of the package holds no number
except references (to the paper, its equations, figures and diagonals, and the figure
files), every number in a rendered document is a value of the
summary, the checker fails on a hand-typed number, and the verdicts flip when the
numbers cross their tolerances. The committed document links only figures that exist.
"""

from __future__ import annotations

import copy
import re
from pathlib import Path

import document_checks
import numpy as np
import pytest
from document_checks import literal_text

from optobal.controllers.quadruped_zmp3d.paper_eval import PAPER_TABLE2, TABLE2_KEYS
from optobal.experiments import paper002
from optobal.experiments.paper002.document import render
from optobal.experiments.paper002.runs import CONTACT_RUNS
from optobal.experiments.paper002.summary import TOL_MEAN_NM, summarise

ROOT = Path(__file__).resolve().parents[2]
#: The script and its package's modules (runs, summary, document, figure).
TEMPLATES = [ROOT / "scripts" / "reproduce_paper002.py",
             *sorted(Path(paper002.__file__).parent.glob("*.py"))]  # fmt: skip
#: The only digits literal text may hold: the paper, its sections' references, the
#: diagonals' names, the controller's name and the figure files.
REFERENCE = re.compile(
    r"Khorram & Moosavian 2015|seeds/002_|(?:results_|reproduce_)?(?i:paper) ?002|zmp3d|\b3D\b|"
    r"(?<![A-Za-z0-9])[Mm](?:13|24)(?!\d)|Fig\. \d+[a-d]?(?:\([a-d]\))?(?:(?:, | and )\d+[a-d]?)*|"
    r"[Ee]q\. \d+(?:-\d+)?|[Tt]able ?2|\bfig\w*(?:\.png)?|18-DoF"
)



def _moments(rng) -> dict:
    return {d: {"min": float(rng.uniform(-1.9, -0.5)), "max": float(rng.uniform(0.5, 1.9)),
                "mean": float(rng.uniform(-0.05, 0.05))} for d in ("m13", "m24")}  # fmt: skip


def _plan(rng) -> dict:
    return {
        "n_steps": 40, "step_time_s": 0.4, "duration_s": 18.0, "cog_x_m": [-0.1, 3.01],
        "cog_z_m": [0.7, 2.87], "cog_climb_m": 2.17, "front_feet_end_z_m": 2.17,
        "hind_feet_end_z_m": 2.17,
        "hip_foot_m": [0.55, 0.9], "reach_m": [0.4475, 0.95], "margin_min_mm": 31.2,
        "margin_required_mm": 30.0, "knee_rad": [-2.1, -0.7], "roll_max_abs_rad": 0.021,
        "joint_jump_max_rad": 0.0123, "sample_ms": 5.0, "zmp_error_rms_mm": 1.37,
        "zmp_error_max_mm": [2.1, 1.2, 14.7],
        "moments": {"total": _moments(rng), "no_leg_gravity": _moments(rng),
                    "leg_gravity": _moments(rng)},
    }  # fmt: skip


def _table2(rng) -> dict:
    """Ours = the paper's times a factor near 1 (rest: the means near the paper's)."""
    out = {}
    for red, paper in PAPER_TABLE2.items():
        row = {}
        for part, shift in (("total", 0.45), ("no_leg_gravity", 0.0)):
            for i, key in enumerate(TABLE2_KEYS):
                v = paper[i] * float(rng.uniform(0.97, 1.03))
                row[f"{part}.{key}"] = v + shift if "mean" in key else v
        out[red] = row
    return out


def _trot(rng, terrain: str, outcome: str) -> dict:
    keys = ("travelled_x_m", "planned_x_m", "climbed_z_m", "planned_climb_m",
            "body_height_over_terrain_min_m", "body_height_over_terrain_max_m", "max_tilt_rad",
            "touchdown_error_rms_m", "pm_m13_max_abs_nm", "pm_m24_max_abs_nm", "pm_m13_rms_nm",
            "pm_m24_rms_nm", "mb_m13_max_abs_nm", "mb_m24_max_abs_nm", "sim_m13_max_abs_nm",
            "sim_m24_max_abs_nm", "lateral_offset_max_m", "touchdown_error_mean_x_m",
            "touchdown_error_mean_z_m")  # fmt: skip
    reason = "" if outcome == "survived" else "base tilted 0.51 rad > 0.5 rad at t = 4.070 s"
    return {
        "terrain": terrain,
        "n_steps": 16,
        "feedback": 0.0,
        "outcome": outcome,
        "reason": reason,
        "metrics": {k: float(rng.uniform(0.01, 3.0)) for k in keys},
    }


def synthetic_measurements(seed: int = 0) -> dict:
    rng = np.random.default_rng(seed)
    contact = {k: _trot(rng, f["terrain"], "survived" if rng.random() < 0.5 else "fell")
               for k, f in CONTACT_RUNS.items()}  # fmt: skip
    methods = {k: _trot(rng, "step", "fell") for k in ("zmp3d", "zmp3d+fb", "zmp-ground",
                                                       "zmp-ground+fb")}  # fmt: skip
    dist = [{"kind": kind, "size": size, **_trot(rng, "flat", out)}
            for kind, size, out in (("lateral", 0.5, "survived"), ("lateral", 1.0, "fell"),
                                    ("ball_lateral", 0.01, "fell"),
                                    ("ball_frontal", 0.01, "survived"))]  # fmt: skip
    return {"plan": _plan(rng), "table2": _table2(rng),
            "figures": {"fig8a": "fig8a.png", "fig9": "fig9.png", "fig12": "fig12.png"},
            "contact": contact, "methods": methods, "disturbances": dist,
            "profile_scale": {"scale": 0.2113, "slope_deg": 10.0, "paper_slope_deg": 39.85},
            "feedback_gain": 0.5, "disturbance_time_s": 3.2, "ball_mass_kg": 2.08}  # fmt: skip


META = {"command": "python scripts/reproduce_paper002.py", "date": "2031-07-19",
        "machine": "x86_64", "cores": 2, "python": "3.11.7", "mujoco": "4.1.0",
        "minutes": 27.25, "figures": "figures/paper002"}  # fmt: skip


def _verdicts(summary: dict) -> dict[str, bool]:
    return {r["what"]: r["reproduced"] for r in summary["side_by_side"]}


@pytest.mark.parametrize("template", TEMPLATES, ids=lambda p: p.name)
def test_the_script_types_in_no_number_of_its_own(template):
    for text in literal_text(template):
        assert not re.search(r"\d", REFERENCE.sub("", text)), text


def test_every_number_in_the_document_is_a_value_of_the_results():
    summary = summarise(synthetic_measurements(), META)
    doc = render(summary)
    assert document_checks.stray_numbers(doc, summary, REFERENCE) == []
    assert "2031-07-19" in doc and "27.2 min" in doc


def test_the_check_fails_on_a_number_typed_into_the_document():
    summary = summarise(synthetic_measurements(), META)
    doc = render(summary) + "\nThe mean moment is about 0.487 N m.\n"
    assert document_checks.stray_numbers(doc, summary, REFERENCE) == ["0.487"]


def test_a_paper_like_run_is_reproduced_except_the_mean_with_leg_gravity():
    summary = summarise(synthetic_measurements(), META)
    verdicts = _verdicts(summary)
    failed = [w for w, ok in verdicts.items() if not ok]
    assert failed == ["Table 2: mean of every variant, eq. 37 in full"]
    doc = render(summary)
    assert doc.count("**not reproduced**") == 1
    assert f"{len(verdicts) - 1} of {len(verdicts)} rows reproduced" in doc


@pytest.mark.parametrize("field, value, row", [
    ("cog_climb_m", 1.9, "CoG climb (Fig. 8a, z)"),
    ("duration_s", 16.4, "duration of the climb (Fig. 8a, 9, 12)"),
    ("zmp_error_rms_mm", 12.0, "resultant ZMP on the reference (Fig. 8a)"),
    ("hip_foot_m", [0.44, 0.9], "eq. 35 trotted end to end (Fig. 9): every hip-foot distance "
                                "inside the leg's workspace"),
])  # fmt: skip
def test_a_plan_number_outside_its_tolerance_is_not_reproduced(field, value, row):
    m = synthetic_measurements()
    assert _verdicts(summarise(m, META))[row] is True
    m["plan"][field] = value
    assert _verdicts(summarise(m, META))[row] is False


def test_a_moment_outside_fig12s_axes_is_not_reproduced():
    m = synthetic_measurements()
    m["plan"]["moments"]["no_leg_gravity"]["m24"]["max"] = 2.05  # Fig. 12's M24 axis: 2
    v = _verdicts(summarise(m, META))
    assert v["Fig. 12 range, eq. 37 less the static leg-gravity moment"] is False
    assert v["Fig. 12 range, eq. 37 in full"] is True


def test_the_table2_ordering_verdicts_follow_the_variants():
    m = synthetic_measurements()
    rows = m["table2"]
    rows["double_step_time"]["total.m13_std_nm"] = 2 * rows["none"]["total.m13_std_nm"]
    rows["constant_velocity_swing"]["total.m24_std_nm"] = 0.5 * rows["none"]["total.m24_std_nm"]
    v = _verdicts(summarise(m, META))
    assert v["Table 2: doubling the step time gives the lowest std and peaks"] is False
    assert v["Table 2: the constant-velocity swing raises the std"] is False
    assert v["Table 2: the roll adjustment lowers the larger peak"] is True
    assert v["Table 2: std of every variant"] is False  # doubled: 5 x the paper's


def test_a_mean_off_the_papers_by_more_than_the_tolerance_is_not_reproduced():
    m = synthetic_measurements()
    v = _verdicts(summarise(m, META))
    assert v["Table 2: mean of every variant, less the static leg-gravity moment"] is True
    m2 = copy.deepcopy(m)
    m2["table2"]["roll_adjustment"]["no_leg_gravity.m24_mean_nm"] += TOL_MEAN_NM + 0.01
    v = _verdicts(summarise(m2, META))
    assert v["Table 2: mean of every variant, less the static leg-gravity moment"] is False


def test_the_committed_document_links_only_figures_that_exist_and_all_of_them():
    doc = ROOT / "docs" / "results_paper002.md"
    linked = set(re.findall(r"\]\((figures/paper002/[^)]+)\)", doc.read_text()))
    assert linked, "the document links no figure"
    for rel in linked:
        assert (doc.parent / rel).is_file(), rel
    on_disk = {
        f"figures/paper002/{p.name}" for p in (doc.parent / "figures" / "paper002").iterdir()
    }
    assert on_disk == linked
