"""Paper 002 on eq. 35 as the paper evaluated it: the searched footholds give a plan up
the whole profile that keeps every foot inside its leg's workspace, the roll-first IK
stays on one branch along it, and eq. 37 on the 18-DoF model stays in Fig. 12's range
once the static leg-gravity moment (explained, not in the paper's robot) is taken out.
"""

from __future__ import annotations

import numpy as np
import pytest

from optobal.controllers.quadruped_zmp3d import leg_forward_kinematics, leg_inverse_kinematics
from optobal.controllers.quadruped_zmp3d.moments import leg_gravity_moments, multibody_moments
from optobal.controllers.quadruped_zmp3d.params import RobotGeometry
from optobal.controllers.quadruped_zmp3d.scenario import TrotConfig, make_plan

GEOMETRY = RobotGeometry()
#: Fig. 12's axes: M13 from -4 to 2 N m, M24 from -2 to 2 N m.
FIG12_M13_NM = (-4.0, 2.0)
FIG12_M24_NM = (-2.0, 2.0)


@pytest.fixture(scope="module")
def plan():
    return make_plan(TrotConfig(terrain="profile"))


@pytest.fixture(scope="module")
def times(plan):
    return np.arange(0.0, plan.timeline.duration_s, 0.005)


def test_the_plan_climbs_the_whole_profile_in_40_steps(plan):
    # Fig. 8a: about 18 s; the CoG over the top of the hill (x = 3 m), 2.17 m up.
    assert plan.footsteps.n_steps == 40 and plan.timeline.duration_s == pytest.approx(18.0)
    assert plan.cog.position_m[-1, 0] > 2.9
    f = plan.footsteps.footholds[-1]
    assert f[[0, 3], 2].min() == pytest.approx(2.17)  # both front feet on the top
    assert plan.cog.position_m[-1, 2] - plan.cog.position_m[0, 2] > 1.8


def test_every_hip_foot_distance_stays_in_the_leg_workspace_in_every_phase(plan, times):
    d = np.array([np.linalg.norm(plan.feet_in_hips_m(float(t)), axis=1) for t in times])
    assert d.min() >= GEOMETRY.reach_min_m  # the knee's full fold (2.3 rad): 0.45 m
    assert d.max() <= GEOMETRY.reach_max_m  # 0.95 of the straight 1 m leg
    assert GEOMETRY.reach_min_m == pytest.approx(0.4475, abs=1e-4)


def test_the_ik_stays_on_one_branch_along_the_plan(plan, times):
    q = np.array([plan.joint_targets(float(t)) for t in times]).reshape(len(times), 4, 3)
    knee, roll = q[..., 2], q[..., 1]
    assert knee.max() < -0.5 and knee.min() > -GEOMETRY.knee_fold_limit_rad  # knees back
    assert np.abs(roll).max() < 0.1  # foot below the hip in the roll plane
    assert np.abs(np.diff(q, axis=0)).max() < 0.05  # no branch jump between 5 ms samples
    for t in times[::200]:
        rel = plan.feet_in_hips_m(float(t))
        for leg in range(4):
            qi = leg_inverse_kinematics(rel[leg], GEOMETRY)
            np.testing.assert_allclose(leg_forward_kinematics(qi, GEOMETRY), rel[leg], atol=1e-12)


def test_the_roll_first_chain_has_no_singularity_where_the_old_one_had(plan):
    # The pitch-first chain put the foot on the roll axis at a knee fold of
    # acos(-l1 / l2) = 2.30 rad; the roll-first one solves it, knee and all.
    q = np.array([0.9, 0.3, -np.arccos(-0.4 / 0.6)])
    p = leg_forward_kinematics(q, GEOMETRY)
    np.testing.assert_allclose(leg_inverse_kinematics(p, GEOMETRY), q, atol=1e-9)


@pytest.fixture(scope="module")
def moments(plan):
    return multibody_moments(plan), leg_gravity_moments(plan)


def test_the_mean_tumbling_moment_is_the_static_leg_gravity_moment(moments):
    total, legs = moments
    for a, b in ((total.m13_nm, legs.m13_nm), (total.m24_nm, legs.m24_nm)):
        assert np.nanmean(b) > 0.3  # knees back: the legs' mass lies behind the hips
        assert abs(np.nanmean(a - b)) < 0.02  # what is left averages out over the climb


def test_eq37_without_the_static_leg_moment_stays_in_fig12s_range(moments):
    total, legs = moments
    for m, (lo, hi) in ((total.m13_nm - legs.m13_nm, FIG12_M13_NM),
                        (total.m24_nm - legs.m24_nm, FIG12_M24_NM)):  # fmt: skip
        v = m[np.isfinite(m)]
        assert v.size > 1000 and lo <= v.min() and v.max() <= hi
