"""Paper 003 eq. 12-14: elastic-collision impact model and CoM target."""

from __future__ import annotations

import math

import numpy as np
import pytest

from optobal.balance import (
    com_acceleration,
    com_target,
    com_velocity_after_impact,
    compression,
    contact_time,
    double_support_selection,
    impact_point_stiffness,
    link_side_stiffness,
    predict_impact,
)
from optobal.runs.units import GRAVITY_M_S2 as GRAVITY

POLYGON = (-0.07, 0.13)  # heel and toe from the ankle along +x [m] (DESIGN.md)


def test_compression_stores_the_ball_kinetic_energy_in_the_spring():
    rng = np.random.default_rng(4)
    for m, v, k in rng.uniform([0.5, 0.0, 1e2], [10.0, 3.0, 1e5], size=(50, 3)):
        x = compression(m, v, k)
        assert 0.5 * m * v**2 == pytest.approx(0.5 * k * x**2, rel=1e-12)


def test_contact_time_is_compression_over_speed_without_acceleration():
    assert contact_time(0.02, 2.0) == pytest.approx(0.01)


def test_contact_time_solves_eq13_with_the_ball_acceleration():
    x, v, a = 0.02, 1.5, -3.0
    t = contact_time(x, v, a)
    assert v * t + 0.5 * a * t**2 == pytest.approx(x)
    assert t > x / v  # decelerating: longer than at constant speed


def test_com_velocity_conserves_momentum_and_energy_of_an_elastic_impact():
    m_o, v, robot = 6.0, 2.0, 31.2
    v_robot = com_velocity_after_impact(m_o, v, robot)
    v_ball = (m_o - robot) / (m_o + robot) * v  # the ball's rebound
    assert m_o * v == pytest.approx(m_o * v_ball + robot * v_robot)
    assert 0.5 * m_o * v**2 == pytest.approx(0.5 * m_o * v_ball**2 + 0.5 * robot * v_robot**2)


def test_com_acceleration_is_velocity_over_contact_time_and_zero_without_impact():
    assert com_acceleration(0.6, 0.02) == pytest.approx(30.0)
    assert com_acceleration(0.0, math.inf) == 0.0
    assert com_acceleration(0.6, math.inf) == 0.0


def test_com_target_follows_eq14_toward_the_ball_when_inside_the_polygon():
    target = com_target(0.0, 0.54, 1.0, POLYGON, 0.02)
    assert target.x_com == pytest.approx(0.54 * 1.0 / GRAVITY)
    assert not target.clamped


def test_com_target_is_clamped_inside_the_polygon_with_the_margin():
    rng = np.random.default_rng(5)
    margin = 0.02
    for x_cop, a in zip(rng.uniform(*POLYGON, 100), rng.uniform(0.0, 50.0, 100), strict=True):
        target = com_target(x_cop, 0.54, a, POLYGON, margin)
        assert POLYGON[0] + margin <= target.x_com <= POLYGON[1] - margin
        assert target.x_com_unclamped == pytest.approx(x_cop + 0.54 * a / GRAVITY)
        assert target.clamped == (target.x_com != target.x_com_unclamped)
    assert com_target(0.0, 0.54, 50.0, POLYGON, margin).x_com == pytest.approx(0.11)


def test_zero_ball_speed_gives_no_lean():
    pred = predict_impact(6.0, 0.0, 0.0, 31.2, 2000.0, 0.01, 0.54, POLYGON, 0.02)
    assert pred.com_acceleration_mps2 == 0.0
    assert pred.target.x_com == 0.01


def test_a_faster_ball_asks_for_a_larger_lean():
    leans = [
        predict_impact(6.0, v, 0.0, 31.2, 2000.0, 0.0, 0.54, (-1.0, 1.0), 0.0).target.x_com
        for v in (0.5, 1.0, 2.0)
    ]
    assert 0.0 < leans[0] < leans[1] < leans[2]


def test_impact_point_stiffness_of_a_torsion_spring_is_k_over_lever_squared():
    k, h = 400.0, 0.5
    jac = np.array([[h], [0.0]])  # point h above a joint, sagittal (x, z)
    assert impact_point_stiffness(jac, [[k]], [1.0, 0.0]) == pytest.approx(k / h**2)
    assert impact_point_stiffness(jac, [[k]], [0.0, 2.0]) == math.inf


def test_impact_point_stiffness_inverts_the_compliance_seen_by_a_force_along_the_approach():
    s_m = double_support_selection()
    k_q = link_side_stiffness(s_m, np.full(6, 395.0), np.full(6, 300.0))
    jac = np.array([[0.54, 0.3, 0.1], [0.02, -0.05, 0.0]])
    u = np.array([1.0, 0.0])
    force = 10.0  # [N] along u
    joint_deflection = np.linalg.solve(k_q, jac.T @ (force * u))
    displacement = u @ jac @ joint_deflection
    assert impact_point_stiffness(jac, k_q, u) == pytest.approx(force / displacement)


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"margin_m": 0.2}, "polygon_extent_m"),
        ({"margin_m": -0.01}, "margin_m"),
        ({"z_com_m": 0.0}, "z_com_m"),
    ],
)
def test_com_target_rejects_bad_geometry_naming_the_parameter(kwargs, word):
    args = {"x_cop_m": 0.0, "z_com_m": 0.54, "com_acceleration_mps2": 1.0}
    args |= {"polygon_extent_m": POLYGON, "margin_m": 0.02} | kwargs
    with pytest.raises(ValueError, match=word):
        com_target(**args)


def test_impact_functions_reject_non_physical_masses_and_speeds():
    with pytest.raises(ValueError, match="ball_mass_kg"):
        compression(0.0, 1.0, 100.0)
    with pytest.raises(ValueError, match="ball_speed_mps"):
        com_velocity_after_impact(6.0, -1.0, 31.2)
