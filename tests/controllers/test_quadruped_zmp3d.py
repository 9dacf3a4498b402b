"""Paper 002 (3D-ZMP trot): planner properties and the MuJoCo scene."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from optobal.controllers.quadruped_zmp3d import (
    TERRAINS,
    FootstepPlan,
    GaitParams,
    RobotGeometry,
    Timeline,
    cart_table_matrices,
    clamped_spline,
    leg_forward_kinematics,
    leg_inverse_kinematics,
    make_terrain,
    max_step_length_m,
    optimal_zmp_tracking,
    plan_cog,
    plan_swing,
    plan_trot,
    plan_trot_footholds,
    point_mass_tumbling_moment,
    stance_pair,
    swing_waypoints,
    switching_point,
    zmp_from_cog,
    zmp_reference,
)
from optobal.controllers.quadruped_zmp3d.controller import FeedForwardTrot, joint_targets
from optobal.controllers.quadruped_zmp3d.experiment import run_experiment
from optobal.controllers.quadruped_zmp3d.footholds import foothold_on_edge, foothold_too_steep
from optobal.controllers.quadruped_zmp3d.job import run as run_job
from optobal.controllers.quadruped_zmp3d.moments import (
    multibody_moments,
    plan_with_roll_adjustment,
    point_mass_moments,
)
from optobal.controllers.quadruped_zmp3d.scenario import TrotConfig, make_plan
from optobal.controllers.quadruped_zmp3d.scene import build_terrain_spec, load_model, ray_height
from optobal.controllers.quadruped_zmp3d.simulate import run_trot
from optobal.controllers.quadruped_zmp3d.swing import (
    constant_velocity_warp,
    required_clearance_m,
    swing_clearance_m,
)
from optobal.controllers.quadruped_zmp3d.zmp import condensed_prediction, tracking_cost
from optobal.errors import ConfigError
from optobal.robots.quadruped_zmp3d import (
    BALL_MASS_KG,
    BASE_BODY,
    DEFAULT_DROP_HEIGHT_M,
    DEFAULT_PUSH_IMPULSE_N_S,
    HOME_KEY,
    SCENE_FLAT_XML,
    foot_site_name,
    joint_name,
)

OMEGA = GaitParams().omega_s2
GEOMETRY = RobotGeometry()


# --- eq. 14-15: ZMP relation and the discrete cart-table model ---------------------


def test_discrete_cart_table_reproduces_the_triple_integrator_under_piecewise_constant_jerk():
    t_s = 0.02
    a_d, b_d, c_d = cart_table_matrices(t_s, OMEGA)
    rng = np.random.default_rng(1)
    jerk = rng.normal(0.0, 5.0, 25)
    x = np.array([0.3, -0.2, 0.5])
    for u in jerk:
        cont = solve_ivp(
            lambda _t, s, u=u: [s[1], s[2], u], (0.0, t_s), x, rtol=1e-12, atol=1e-12
        ).y[:, -1]
        x = a_d @ x + b_d * u
        np.testing.assert_allclose(x, cont, atol=1e-10)
    # Output row is the cart-table ZMP p = P - omega P'' (eq. 14).
    assert c_d @ x == pytest.approx(x[0] - OMEGA * x[2])


def test_zmp_of_eq14_is_a_point_about_which_gravity_and_inertia_have_no_moment():
    rng = np.random.default_rng(2)
    g = 9.81
    for _ in range(20):
        cog = rng.uniform([-1, -1, 0.5], [1, 1, 1.0])
        acc = rng.normal(0.0, 2.0, 3)
        zmp = zmp_from_cog(cog, acc, OMEGA, g)
        force = acc + np.array([0.0, 0.0, g])  # eq. 6: m (P'' + g)
        np.testing.assert_allclose(np.cross(cog - zmp, force), 0.0, atol=1e-12)
        assert zmp[2] == pytest.approx(cog[2] - OMEGA * (g + acc[2]))  # eq. 11


# --- eq. 25-28: optimal tracking -----------------------------------------------------


def _step_reference(n: int = 300) -> np.ndarray:
    return np.where(np.arange(n) > 120, 0.12, 0.0)


def test_optimal_tracking_meets_its_initial_state_and_terminal_zmp_exactly():
    a_d, b_d, c_d = cart_table_matrices(0.01, OMEGA)
    x0 = np.array([0.05, 0.1, -0.3])
    y_final = 0.2  # deliberately off the reference's last value (0.12)
    sol = optimal_zmp_tracking(x0, _step_reference(), y_final, a_d, b_d, c_d, 1.0, 1e-6)
    np.testing.assert_allclose(sol.states[0], x0, atol=1e-12)
    assert sol.output[-1] == pytest.approx(y_final, abs=1e-9)
    # States obey eq. 15 step by step.
    pred = sol.states[:-1] @ a_d.T + sol.jerk[:-1, None] * b_d[None, :]
    np.testing.assert_allclose(sol.states[1:], pred, atol=1e-9)


def test_optimal_tracking_is_the_minimum_among_all_inputs_meeting_the_terminal_condition():
    n = 200
    a_d, b_d, c_d = cart_table_matrices(0.01, OMEGA)
    ref = _step_reference(n)
    x0 = np.zeros(3)
    sol = optimal_zmp_tracking(x0, ref, 0.12, a_d, b_d, c_d, 1.0, 1e-6)
    phi, gamma = condensed_prediction(a_d, b_d, c_d, n)
    u = sol.jerk[:-1]
    np.testing.assert_allclose(phi @ x0 + gamma @ u, sol.output, atol=1e-10)
    # Perturb within the terminal constraint's null space: cost never decreases.
    c_last = gamma[-1] / np.linalg.norm(gamma[-1])
    rng = np.random.default_rng(3)
    for _ in range(10):
        du = rng.normal(0.0, 1.0, n - 1)
        du -= (du @ c_last) * c_last
        for scale in (1e-3, 1.0):
            u2 = u + scale * du
            y2 = phi @ x0 + gamma @ u2
            assert y2[-1] == pytest.approx(0.12, abs=1e-9)
            assert tracking_cost(y2, ref, u2, 1.0, 1e-6) > sol.cost


# --- footholds, switching points, ZMP reference, CoG path ---------------------------


def test_switching_point_of_a_flat_rectangle_is_its_centre_and_not_skew():
    lf, lh, rh, rf = np.array(
        [[0.4, 0.15, 0], [-0.4, 0.15, 0], [-0.4, -0.15, 0], [0.4, -0.15, 0]], float
    )
    sw = switching_point(lf, rh, lh, rf)
    np.testing.assert_allclose(sw.xy, [0.0, 0.0], atol=1e-12)
    assert not sw.skew and sw.z_a == pytest.approx(0.0)


def test_switching_point_of_staggered_flat_footholds_is_the_diagonals_intersection():
    # Legs 2 and 4 stepped 0.08 m ahead: diagonal 1-3 y = (0.15/0.4) x meets diagonal
    # 2-4 y = -(0.15/0.4) (x - 0.08) at x = 0.04, y = 0.015.
    lf, rh = np.array([0.4, 0.15, 0.0]), np.array([-0.4, -0.15, 0.0])
    lh, rf = np.array([-0.32, 0.15, 0.0]), np.array([0.48, -0.15, 0.0])
    sw = switching_point(lf, rh, lh, rf)
    np.testing.assert_allclose(sw.xy, [0.04, 0.015], atol=1e-12)


def test_switching_point_of_intersecting_3d_diagonals_is_their_common_point():
    common = np.array([0.1, 0.02, 0.3])
    d1, d2 = np.array([0.8, 0.3, 0.2]), np.array([-0.8, 0.3, 0.05])
    sw = switching_point(common + 0.5 * d1, common - 0.5 * d1, common - 0.4 * d2, common + 0.6 * d2)
    np.testing.assert_allclose(sw.point_a, common, atol=1e-12)
    np.testing.assert_allclose(sw.point_b, common, atol=1e-12)
    assert not sw.skew


def test_switching_point_of_skew_diagonals_has_one_xy_and_two_heights():
    # Diagonal 1-3 rises from 0 to 0.2 m (0.1 m above the crossing); diagonal 2-4 is
    # level at 0.15 m: same x-y crossing, two heights.
    lf, rh = np.array([0.4, 0.15, 0.0]), np.array([-0.4, -0.15, 0.2])
    lh, rf = np.array([-0.4, 0.15, 0.15]), np.array([0.4, -0.15, 0.15])
    sw = switching_point(lf, rh, lh, rf)
    np.testing.assert_allclose(sw.xy, [0.0, 0.0], atol=1e-12)
    assert sw.skew
    assert sw.z_a == pytest.approx(0.1)
    assert sw.z_b == pytest.approx(0.15)
    # Lowering 2-4 to 0.1 m makes the lines meet: no longer skew.
    assert not switching_point(lf, rh, lh - [0, 0, 0.05], rf - [0, 0, 0.05]).skew


def test_parallel_diagonals_have_no_switching_point():
    with pytest.raises(ValueError, match="parallel"):
        switching_point([0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0])


def _distance_to_line(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    e = (b - a) / np.linalg.norm(b - a)
    d = p - a
    return float(np.linalg.norm(d - (d @ e) * e))


@pytest.mark.parametrize("terrain_name", ["flat", "step", "rough"])
def test_zmp_reference_lies_on_the_supporting_diagonal_during_every_step(terrain_name):
    gait = GaitParams()
    plan = plan_trot_footholds(make_terrain(terrain_name), GEOMETRY, gait)
    tl = Timeline(gait.dwell_s, gait.step_time_s, plan.n_steps)
    ref = zmp_reference(plan, tl)
    for k in range(1, plan.n_steps + 1):
        a, b = stance_pair(plan.swing_pairs[k - 1])
        t0 = tl.step_start_s(k)
        ts = np.linspace(t0 + 1e-6, t0 + gait.step_time_s - 1e-6, 15)
        for p in ref.sample(ts):
            assert _distance_to_line(p, plan.footholds[k, a], plan.footholds[k, b]) < 1e-9


def test_zmp_reference_is_continuous_in_x_y_and_jumps_in_z_only_for_skew_diagonals():
    gait = GaitParams()
    plan = plan_trot_footholds(make_terrain("step"), GEOMETRY, gait)
    ref = zmp_reference(plan, Timeline(gait.dwell_s, gait.step_time_s, plan.n_steps))
    kt, kp = ref.knot_times_s, ref.knot_points
    jumps = np.flatnonzero(np.diff(kt) == 0.0)
    np.testing.assert_allclose(kp[jumps, :2], kp[jumps + 1, :2], atol=1e-12)
    dz = np.abs(kp[jumps, 2] - kp[jumps + 1, 2])
    assert dz.max() > 0.01  # one foot on the step, one below: skew diagonals
    flat = plan_trot_footholds(make_terrain("flat"), GEOMETRY, gait)
    fref = zmp_reference(flat, Timeline(gait.dwell_s, gait.step_time_s, flat.n_steps))
    assert np.all(fref.knot_points[:, 2] == 0.0)


@pytest.mark.parametrize("terrain_name", ["flat", "step", "rough"])
def test_point_mass_tumbling_moment_about_the_supporting_diagonal_is_zero_along_the_plan(
    terrain_name,
):
    # Massless legs: the robot is its 10 kg body at the CoG. Bound: 1 % of m g times
    # the half width, i.e. the planned ZMP within 1.5 mm of the diagonal.
    gait = GaitParams()
    terrain = make_terrain(terrain_name)
    plan = plan_trot_footholds(terrain, GEOMETRY, gait)
    cog = plan_cog(plan, gait)
    tl = Timeline(gait.dwell_s, gait.step_time_s, plan.n_steps)
    mg_half_width = GEOMETRY.body_mass_kg * 9.81 * 0.5 * GEOMETRY.body_width_m
    worst = 0.0
    for i, t in enumerate(cog.t_s):
        k = tl.step_index(t)
        if k == 0:
            continue
        a, b = stance_pair(plan.swing_pairs[k - 1])
        m = point_mass_tumbling_moment(
            cog.position_m[i],
            cog.acceleration_m_s2[i],
            GEOMETRY.body_mass_kg,
            plan.footholds[k, a],
            plan.footholds[k, b],
        )
        worst = max(worst, abs(float(m)))
    assert worst < 0.01 * mg_half_width
    # The same CoG held still over the footholds' centroid would tumble.
    k = 3
    a, b = stance_pair(plan.swing_pairs[k - 1])
    still = plan.footholds[k].mean(axis=0) + [0, 0, 0.7]
    m_still = point_mass_tumbling_moment(
        still, np.zeros(3), GEOMETRY.body_mass_kg, plan.footholds[k, a], plan.footholds[k, b]
    )
    assert abs(float(m_still)) > 10 * worst


def test_cog_height_follows_the_terrain_at_omega_g_above_the_zmp():
    gait = GaitParams()
    plan = plan_trot_footholds(make_terrain("step"), GEOMETRY, gait)
    cog = plan_cog(plan, gait)
    assert cog.position_m[0, 2] == pytest.approx(0.7)
    end_zmp = cog.zmp_reference_m[-1, 2]
    assert cog.position_m[-1, 2] == pytest.approx(end_zmp + gait.omega_s2 * 9.81, abs=1e-3)
    assert end_zmp > 0.03  # front feet on the 0.1 m step at the end


def test_cog_state_between_samples_continues_the_constant_jerk_exactly():
    gait = GaitParams()
    cog = plan_cog(plan_trot_footholds(make_terrain("flat"), GEOMETRY, gait), gait)
    i = 150
    p, v, a = cog.state_at(cog.t_s[i + 1] - 1e-12)
    np.testing.assert_allclose(p, cog.position_m[i + 1], atol=1e-9)
    np.testing.assert_allclose(v, cog.velocity_m_s[i + 1], atol=1e-7)
    np.testing.assert_allclose(a, cog.acceleration_m_s2[i + 1], atol=1e-6)


# --- swing splines (eq. 29-34) -----------------------------------------------------


def test_clamped_spline_passes_its_waypoints_with_continuous_position_velocity_acceleration():
    times = np.linspace(1.0, 1.4, 5)
    wps = swing_waypoints(np.array([0.2, 0.1, 0.0]), np.array([0.36, 0.1, 0.15]), 0.1)
    s = clamped_spline(times, wps)
    np.testing.assert_allclose(s(times), wps, atol=1e-12)
    eps = 1e-9
    for t in times[1:-1]:
        for nu in (0, 1, 2):
            np.testing.assert_allclose(s(t - eps, nu), s(t + eps, nu), atol=1e-5)
    np.testing.assert_allclose(s(times[0], 1), 0.0, atol=1e-12)
    np.testing.assert_allclose(s(times[-1], 1), 0.0, atol=1e-12)
    # Jerk differs across the waypoints: genuinely piecewise cubic.
    assert not np.allclose(s(times[1] - 1e-3, 3), s(times[1] + 1e-3, 3))


def test_swing_apex_is_the_swing_height_above_the_chord_midpoint_along_its_normal():
    p0, p1 = np.array([0.0, 0.0, 0.0]), np.array([0.3, 0.0, 0.3])
    wps = swing_waypoints(p0, p1, 0.1)
    theta = np.pi / 4  # eq. 31
    np.testing.assert_allclose(
        wps[2], [0.15 - 0.1 * np.sin(theta), 0.0, 0.15 + 0.1 * np.cos(theta)], atol=1e-12
    )
    np.testing.assert_allclose(wps[1], 0.5 * (p0 + wps[2]))  # eq. 32
    np.testing.assert_allclose(wps[3], 0.5 * (wps[2] + p1))


@pytest.mark.parametrize(
    ("terrain_name", "x0", "x1"),
    [
        ("eq35", 1.0, 1.16),
        ("eq35", 1.9, 2.06),
        ("step", 0.42, 0.58),
        ("rough", 1.2, 1.36),
        ("flat", 0.0, 0.16),
    ],
)
def test_swing_paths_clear_the_terrain(terrain_name, x0, x1):
    terrain = make_terrain(terrain_name)
    y = 0.15
    p0 = np.array([x0, y, float(terrain.height(x0, y))])
    p1 = np.array([x1, y, float(terrain.height(x1, y))])
    path = plan_swing(p0, p1, 2.0, 2.4, terrain, swing_height_m=0.1, clearance_m=0.02)
    ts = np.linspace(2.0, 2.4, 400)[1:-1]
    gap = swing_clearance_m(path, terrain, 400)[1:-1]
    assert np.all(gap >= required_clearance_m(ts, 2.0, 2.4, 0.02) - 1e-9)
    assert np.all(gap > 0.0)
    middle = (ts > 2.1) & (ts < 2.3)
    assert gap[middle].min() >= 0.02 - 1e-9
    np.testing.assert_allclose(path(2.0), p0, atol=1e-12)
    np.testing.assert_allclose(path(2.4), p1, atol=1e-12)
    assert path.height_m >= 0.1


def test_swing_over_a_bump_raises_its_apex_above_the_table_height():
    # eq. 35 from 1.3 to 1.6 m: the rising flank at lift-off pokes through a 0.1 m apex.
    terrain = make_terrain("eq35")
    p0 = np.array([1.3, 0.0, float(terrain.height(1.3, 0.0))])
    p1 = np.array([1.6, 0.0, float(terrain.height(1.6, 0.0))])
    ts = np.linspace(0.0, 0.4, 200)[1:-1]
    required = required_clearance_m(ts, 0.0, 0.4, 0.02)
    default = clamped_spline(np.linspace(0.0, 0.4, 5), swing_waypoints(p0, p1, 0.1))(ts)
    assert np.any(default[:, 2] - terrain.height(default[:, 0], default[:, 1]) < required)
    path = plan_swing(p0, p1, 0.0, 0.4, terrain, swing_height_m=0.1, clearance_m=0.02)
    assert path.height_m == 0.1 and path.lift_m > 0.0
    p = path(ts)
    assert np.all(p[:, 2] - terrain.height(p[:, 0], p[:, 1]) >= required - 1e-9)


# --- inverse kinematics -----------------------------------------------------------


def test_leg_inverse_kinematics_inverts_forward_kinematics_with_the_knee_bent_back():
    # The IK's branch: knee back, foot below the hip (roll-first chain); a foot above
    # its hip is refused, not solved on another branch.
    rng = np.random.default_rng(4)
    solved = 0
    for _ in range(200):
        q = np.array([rng.uniform(-1.4, 2.4), rng.uniform(-0.7, 0.7), rng.uniform(-2.2, -0.05)])
        p = leg_forward_kinematics(q, GEOMETRY)
        if p[2] >= 0.0:
            with pytest.raises(ValueError, match="not below its hip"):
                leg_inverse_kinematics(p, GEOMETRY)
            continue
        np.testing.assert_allclose(leg_inverse_kinematics(p, GEOMETRY), q, atol=1e-9)
        solved += 1
    assert solved > 100


def test_leg_kinematics_agrees_with_the_mujoco_foot_sites():
    model = mujoco.MjModel.from_xml_path(str(SCENE_FLAT_XML))
    data = mujoco.MjData(model)
    rng = np.random.default_rng(5)
    hips = GEOMETRY.hip_offsets_m()
    for _ in range(5):
        q = rng.uniform([-1.0, -0.5, -2.0], [2.0, 0.5, -0.2], (4, 3))
        for leg in range(4):
            for role, value in zip(("hip_pitch", "hip_roll", "knee"), q[leg], strict=True):
                data.joint(joint_name(leg, role)).qpos = value
        mujoco.mj_kinematics(model, data)
        rot = data.body(BASE_BODY).xmat.reshape(3, 3)
        for leg in range(4):
            local = rot.T @ (data.site(foot_site_name(leg)).xpos - data.body(BASE_BODY).xpos)
            np.testing.assert_allclose(
                local - hips[leg], leg_forward_kinematics(q[leg], GEOMETRY), atol=1e-9
            )


def test_leg_inverse_kinematics_rejects_a_foot_out_of_reach():
    with pytest.raises(ValueError, match="out of reach"):
        leg_inverse_kinematics(np.array([0.0, 0.0, -1.05]), GEOMETRY)


# --- validation -----------------------------------------------------------------


def test_unknown_terrain_name_raises_and_lists_the_valid_names():
    with pytest.raises(ValueError) as err:
        make_terrain("lunar")
    for name in TERRAINS:
        assert name in str(err.value)


def test_a_step_longer_than_the_leg_reach_is_an_infeasible_plan():
    gait = GaitParams(stride_m=2.0 * max_step_length_m(GEOMETRY, GaitParams()) + 0.1)
    with pytest.raises(ValueError, match="infeasible footstep plan"):
        plan_trot_footholds(make_terrain("flat"), GEOMETRY, gait)


def test_footholds_the_legs_cannot_reach_along_the_plan_are_an_infeasible_plan():
    gait = GaitParams(n_steps=2)
    good = plan_trot_footholds(make_terrain("flat"), GEOMETRY, gait)
    far = np.array(good.footholds)
    far[1:, 1, 1] += 0.8  # left hind foot lands 0.8 m to the side
    with pytest.raises(ValueError, match="infeasible footstep plan"):
        plan_trot(make_terrain("flat"), GEOMETRY, gait, FootstepPlan(far, good.swing_pairs))


def test_a_footstep_plan_that_moves_a_stance_foot_is_rejected():
    good = plan_trot_footholds(make_terrain("flat"), GEOMETRY, GaitParams(n_steps=2))
    bad = np.array(good.footholds)
    bad[1, 0, 0] += 0.05  # leg 1 is in stance during step 1
    with pytest.raises(ValueError, match="stance feet"):
        FootstepPlan(bad, good.swing_pairs)


@pytest.mark.parametrize(
    ("field", "value"),
    [("step_time_s", 0.0), ("n_steps", 1), ("r_weight", -1.0), ("sample_time_s", 0.03)],
)
def test_bad_gait_parameters_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        GaitParams(**{field: value})


def test_bad_geometry_names_the_field():
    with pytest.raises(ValueError, match="thigh_com_m"):
        RobotGeometry(thigh_com_m=0.5)


# --- the MuJoCo scene ------------------------------------------------------------


def _step_without_warnings(model: mujoco.MjModel, seconds: float) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(HOME_KEY).id)
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
    assert [w.number for w in data.warning] == [0] * len(data.warning)
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
    return data


def test_flat_scene_stands_at_its_planned_height_without_warnings():
    # The model's masses, names and lengths: tests/world/test_robot_facts_quadruped_zmp3d.py
    model = mujoco.MjModel.from_xml_path(str(SCENE_FLAT_XML))
    data = _step_without_warnings(model, 2.0)
    assert data.body(BASE_BODY).xpos[2] == pytest.approx(0.7, abs=0.03)


@pytest.mark.parametrize("terrain_name", ["eq35", "rough", "step"])
def test_terrain_scene_compiles_steps_and_its_height_field_matches_the_terrain(terrain_name):
    terrain = make_terrain(terrain_name)
    model = load_model(terrain)
    data = _step_without_warnings(model, 0.2)
    rng = np.random.default_rng(6)
    pts = rng.uniform([-1.0, -1.0], [5.0, 1.0], (50, 2))
    if terrain_name == "step":  # the edge is a one-cell ramp in the height field
        pts = pts[np.abs(pts[:, 0] - 0.5) > 0.02]
    for x, y in pts:
        assert ray_height(model, data, x, y) == pytest.approx(float(terrain.height(x, y)), abs=2e-3)


def test_build_terrain_spec_accepts_names_and_rejects_unknown_ones():
    assert build_terrain_spec("step").compile().nhfield == 1
    with pytest.raises(ValueError, match="valid names"):
        build_terrain_spec("moon")


# --- feed-forward trot in MuJoCo ---------------------------------------------------


def test_feed_forward_trot_on_flat_ground_walks_one_metre_without_falling():
    plan = plan_trot(make_terrain("flat"), GEOMETRY, GaitParams(n_steps=16))
    run = run_trot(plan, extra_time_s=0.3, record_every=20)
    assert not run.fell, run.reason
    assert run.warnings == 0
    travelled = run.base_pos_m[-1, 0] - run.base_pos_m[0, 0]
    assert travelled >= 1.0
    assert abs(run.base_pos_m[-1, 1]) < 0.05
    assert run.tilt_rad.max() < 0.1


# --- step traversal fixes, zmp-ground, moments, reductions, experiment ----------------


def test_footholds_with_an_edge_margin_keep_off_the_step_edge():
    terrain = make_terrain("step")
    assert foothold_on_edge(terrain, 0.48, 0.15, 0.06)
    assert not foothold_on_edge(terrain, 0.40, 0.15, 0.06)
    plan = plan_trot_footholds(terrain, GEOMETRY, GaitParams(n_steps=16, edge_margin_m=0.06))
    x = plan.footholds[1:, :, 0]
    assert np.min(np.abs(x - terrain.edge_x_m)) >= 0.06 - 1e-9
    regular = plan_trot_footholds(terrain, GEOMETRY, GaitParams(n_steps=16))
    assert np.min(np.abs(regular.footholds[1:, :, 0] - terrain.edge_x_m)) < 0.06


def test_vertical_landing_puts_the_last_waypoint_straight_above_the_foothold():
    p0, p1 = np.array([0.0, 0.1, 0.0]), np.array([0.16, 0.1, 0.1])
    wps = swing_waypoints(p0, p1, 0.1, vertical_landing=True)
    np.testing.assert_allclose(wps[3, :2], p1[:2])
    assert wps[3, 2] > p1[2] + 0.01
    np.testing.assert_allclose(wps[[0, 1, 2, 4]], swing_waypoints(p0, p1, 0.1)[[0, 1, 2, 4]])


def test_constant_velocity_swing_keeps_its_ends_and_has_constant_phase_speed_mid_swing():
    tau = np.linspace(0.0, 1.0, 401)
    s, ds, dds = constant_velocity_warp(tau)
    assert s[0] == 0.0 and abs(s[-1] - 1.0) < 1e-12 and ds[0] == 0.0 and ds[-1] == 0.0
    mid = (tau > 0.26) & (tau < 0.74)
    np.testing.assert_allclose(ds[mid], 4.0 / 3.0)
    np.testing.assert_allclose(dds[mid], 0.0)
    path = plan_swing(
        np.zeros(3), np.array([0.16, 0.0, 0.0]), 0.0, 0.4, make_terrain("flat"),
        profile="constant_velocity",
    )  # fmt: skip
    t = np.linspace(0.01, 0.39, 50)
    fd = (path(t + 1e-6) - path(t - 1e-6)) / 2e-6
    np.testing.assert_allclose(path(t, 1), fd, atol=1e-5)
    np.testing.assert_allclose(path(0.4), [0.16, 0.0, 0.0], atol=1e-12)


def test_joint_targets_do_not_jump_when_a_foot_passes_over_the_step_edge():
    plan = plan_trot(make_terrain("step"), GEOMETRY, GaitParams(n_steps=16, edge_margin_m=0.06))
    t = np.arange(0.0, plan.timeline.duration_s, 0.002)
    q = np.array([plan.joint_targets(float(ti)) for ti in t])
    assert np.max(np.abs(np.diff(q, axis=0))) < 0.01  # < 5 rad/s at every sample


def test_zmp_ground_plans_the_zmp_on_z0_and_tumbles_more_than_zmp3d_on_the_step():
    terrain = make_terrain("step")
    gait = GaitParams(n_steps=16, edge_margin_m=0.06)
    p3 = plan_trot(terrain, GEOMETRY, gait)
    pg = plan_trot(terrain, GEOMETRY, gait, method="zmp-ground")
    assert np.all(pg.cog.zmp_reference_m[:, 2] == 0.0)
    np.testing.assert_allclose(pg.cog.zmp_reference_m[:, :2], p3.cog.zmp_reference_m[:, :2])
    s3, sg = point_mass_moments(p3).stats(), point_mass_moments(pg).stats()
    assert sg["m13_rms_nm"] + sg["m24_rms_nm"] > 1.5 * (s3["m13_rms_nm"] + s3["m24_rms_nm"])


def test_multibody_moment_of_the_planned_trot_is_small_and_larger_than_the_point_mass_one():
    plan = plan_trot(make_terrain("flat"), GEOMETRY, GaitParams(n_steps=4))
    mb, pm = multibody_moments(plan).stats(), point_mass_moments(plan).stats()
    assert pm["m13_max_abs_nm"] < 0.15
    assert 0.2 < mb["m13_max_abs_nm"] < 3.0


def test_doubling_the_step_time_reduces_the_planned_multibody_moment():
    fast = plan_trot(make_terrain("flat"), GEOMETRY, GaitParams(n_steps=4))
    slow = plan_trot(make_terrain("flat"), GEOMETRY, GaitParams(n_steps=4, step_time_s=0.8))
    f, s = multibody_moments(fast).stats(), multibody_moments(slow).stats()
    # The swing-driven (dynamic) part: std. The mean is the static offset of the legs'
    # CoM from the planned point mass, the same at any speed.
    assert s["m13_std_nm"] < 0.6 * f["m13_std_nm"]


def test_roll_adjustment_does_not_increase_the_planned_multibody_moment():
    plan = plan_trot(make_terrain("flat"), GEOMETRY, GaitParams(n_steps=2, dwell_s=0.2))
    rolled = plan_with_roll_adjustment(plan)
    assert any(abs(r) > 1e-3 for r in rolled.roll_rad)
    m0, m1 = multibody_moments(plan), multibody_moments(rolled)
    before = np.nansum(m0.m13_nm**2) + np.nansum(m0.m24_nm**2)
    after = np.nansum(m1.m13_nm**2) + np.nansum(m1.m24_nm**2)
    assert after <= 1.01 * before


def test_sag_compensation_removes_the_knee_deflection_of_a_standing_robot():
    plan = plan_trot(make_terrain("flat"), GEOMETRY, GaitParams(n_steps=2, dwell_s=0.5))
    plain = run_trot(plan, extra_time_s=0.0, record_every=100)
    compensated = FeedForwardTrot(plan, sag_compensation=True)
    comp = run_trot(plan, controller=compensated, extra_time_s=0.0, record_every=100)
    i = np.searchsorted(plain.t_s, 0.4)
    sag_plain = plain.planned_base_pos_m[i, 2] - plain.base_pos_m[i, 2]
    sag_comp = comp.planned_base_pos_m[i, 2] - comp.base_pos_m[i, 2]
    assert sag_comp < 0.6 * sag_plain


def test_trot_config_names_a_bad_field_and_hashes_stably():
    with pytest.raises(ConfigError, match="terrain"):
        TrotConfig(terrain="moon")
    with pytest.raises(ConfigError, match="controller"):
        TrotConfig(controller="zmp2d")
    with pytest.raises(ConfigError, match="body_feedback_gain"):
        TrotConfig(body_feedback_gain=2.0)
    with pytest.raises(ConfigError, match="unknown parameter"):
        TrotConfig.from_dict({"speed": 1})
    with pytest.raises(ConfigError, match="unknown parameter"):
        TrotConfig.from_dict({"method": "zmp3d"})  # the controller is the axis now
    assert TrotConfig().hash() == TrotConfig.from_dict(TrotConfig().to_dict()).hash()
    assert TrotConfig().hash() != TrotConfig(controller="zmp-ground").hash()
    assert TrotConfig.from_dict({"n_steps": "2", "body_feedback_gain": "0.5"}, coerce=True) == (
        TrotConfig(n_steps=2, body_feedback_gain=0.5)
    )


def test_run_job_returns_the_common_summary_row_for_a_short_flat_trot():
    row = run_job(TrotConfig(terrain="flat", n_steps=2).to_dict())
    assert set(row) >= {"robot", "controller", "scenario", "scenario_hash", "outcome",
                        "reason", "metrics", "wall_time_s", "sim_time_s"}  # fmt: skip
    assert row["robot"] == "quadruped_zmp3d" and row["outcome"] == "survived"
    assert row["controller"] == "zmp3d" and row["scenario"]["controller"] == "zmp3d"
    assert row["metrics"]["peak_tumbling_moment_nm"] == max(
        row["metrics"]["sim_m13_max_abs_nm"], row["metrics"]["sim_m24_max_abs_nm"]
    )
    assert all(isinstance(v, float) for v in row["metrics"].values())


def test_a_push_from_the_right_pushes_the_trotting_body_toward_the_left():
    quiet = run_experiment(TrotConfig(terrain="flat", n_steps=4))
    pushed = run_experiment(
        TrotConfig(terrain="flat", n_steps=4, disturbance="push", azimuth_deg=-90.0, onset_s=1.2)
    )
    assert pushed.config.push_impulse_n_s == DEFAULT_PUSH_IMPULSE_N_S
    assert pushed.run.base_pos_m[-1, 1] - quiet.run.base_pos_m[-1, 1] > 0.01


def test_the_pendulum_ball_hits_the_trunk_from_the_left_and_the_run_says_so_deterministically():
    config = TrotConfig(
        terrain="flat",
        n_steps=4,
        disturbance="ball",
        azimuth_deg=90.0,
        drop_height_m=0.01,
        onset_s=1.2,
    )
    a, b = run_experiment(config), run_experiment(config)
    m = a.metrics
    assert m["ball_hit_base"] == 1.0 and m["ball_contact_time_s"] > 0.0
    # At least the ball's momentum at impact reaches the robot (more if it bounces).
    assert m["ball_impulse_n_s"] >= BALL_MASS_KG * m["ball_impact_speed_m_s"]
    assert m["ball_impact_speed_m_s"] == pytest.approx((2 * 9.81 * 0.01) ** 0.5)
    # The ball comes from +y: it pushes the body toward -y of its plan.
    i = np.searchsorted(a.run.t_s, 1.3)
    assert a.run.base_pos_m[i, 1] - a.run.planned_base_pos_m[i, 1] < -0.002
    assert a.summary()["metrics"] == b.summary()["metrics"]
    assert np.array_equal(a.run.base_pos_m, b.run.base_pos_m)


def test_ball_and_onset_errors_name_the_parameter():
    with pytest.raises(ConfigError, match="drop_height_m"):
        TrotConfig(disturbance="ball", drop_height_m=1.5)
    with pytest.raises(ConfigError, match="onset_s"):
        TrotConfig(n_steps=4, disturbance="ball", azimuth_deg=90.0, onset_s=5.0)
    with pytest.raises(ConfigError, match="disturbance"):
        TrotConfig(disturbance="ball_lateral")  # the old kinds are an azimuth now
    with pytest.raises(ConfigError, match="push_impulse_n_s"):
        TrotConfig(disturbance="push", push_impulse_n_s=1.0, push_force_n=10.0)
    with pytest.raises(ConfigError, match="release_jitter"):
        TrotConfig(disturbance="ball", release_jitter=True)
    ball = TrotConfig(disturbance="ball")
    assert ball.drop_height_m == DEFAULT_DROP_HEIGHT_M and ball.ball_mass_kg == BALL_MASS_KG
    assert ball.push_impulse_n_s is None
    assert TrotConfig(disturbance="push", push_force_n=20.0).push_impulse_n_s is None


def test_the_slope_rule_puts_profile_footholds_on_its_gentle_patches_only():
    terrain = make_terrain("eq35")
    assert foothold_too_steep(terrain, 0.7, 0.15, 0.02, np.radians(25.0))  # a ripple flank
    assert not foothold_too_steep(terrain, 0.56, 0.15, 0.02, np.radians(25.0))  # a patch
    gait = GaitParams(
        n_steps=16, edge_margin_m=0.02, max_foothold_slope_deg=25.0, foothold_search_m=0.3
    )
    plan = plan_trot_footholds(terrain, GEOMETRY, gait, start_xy_m=(-0.1, 0.0))
    f = plan.footholds
    xs = f[..., 0].ravel()
    assert xs.max() > 0.8  # the front feet reach the ripples
    for x, y in f[..., :2].reshape(-1, 2):
        window = x + np.linspace(-0.02, 0.02, 9)
        slope = np.abs(terrain.gradient(window, np.full_like(window, y))[:, 0])
        assert np.degrees(np.arctan(slope.max())) <= 25.0
    # Never a step backwards, and the heights are the terrain's.
    assert np.all(np.diff(f[..., 0], axis=0) >= -1e-9)
    np.testing.assert_allclose(f[..., 2], terrain.height(f[..., 0], f[..., 1]))
    with pytest.raises(ValueError, match="max_foothold_slope_deg"):
        GaitParams(max_foothold_slope_deg=0.0)


def test_body_feedback_acts_on_the_height_only():
    # Horizontal body feedback on point feet cannot move the CoM off the diagonal
    # support line, it only rolls the body; it made the flat trot fall (docs).
    plan = make_plan(TrotConfig(terrain="flat", n_steps=2))
    t = 1.2
    p, _ = plan.base_pose(t)
    q_ff = plan.joint_targets(t)
    shifted = p + np.array([-0.02, 0.03, 0.0])
    assert np.allclose(joint_targets(plan, t, shifted, 0.5), q_ff)
    sagged = p - np.array([0.0, 0.0, 0.01])
    assert not np.allclose(joint_targets(plan, t, sagged, 0.5), q_ff)


def test_a_flat_trot_with_body_feedback_does_not_fall():
    r = run_experiment(TrotConfig(terrain="flat", n_steps=12, body_feedback_gain=0.5))
    assert r.outcome == "survived", r.reason
    assert r.metrics["max_tilt_rad"] < 0.05
