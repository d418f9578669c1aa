"""Forward and inverse kinematics (paper eqs. (1)-(2), corrected)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import scara
from scara.model.arm import elbow_position, paper_eq1_q1

ARMS = [scara.PAPER_ARM, scara.PAPER_ARM.at((-0.05, 0.4)), scara.PAPER_ARM.at((0.75, 0.6))]

unit = st.floats(0.0, 1.0, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


def point_at(arm, frac, phi):
    """A point at fraction ``frac`` of the way from the inner to the outer reach circle."""
    r = arm.r_min_m + frac * (arm.r_max_m - arm.r_min_m)
    bx, by = arm.base_xy_m
    return np.array([bx + r * math.cos(phi), by + r * math.sin(phi)])


@settings(max_examples=500, deadline=None)
@given(arm_i=st.sampled_from(range(len(ARMS))), frac=unit, phi=angle, elbow=st.sampled_from(["up", "down"]))
def test_ik_then_fk_returns_the_point(arm_i, frac, phi, elbow):
    arm = ARMS[arm_i]
    p = point_at(arm, frac, phi)
    q = scara.inverse_kinematics(p, arm, elbow=elbow)
    assert np.all(np.isfinite(q)) and q.dtype == float
    assert np.linalg.norm(scara.forward_kinematics(q, arm) - p) < 1e-12
    if elbow == "down":
        assert 0.0 <= q[1] <= math.pi
    else:
        assert -math.pi <= q[1] <= 0.0


@settings(max_examples=300, deadline=None)
@given(q1=angle, q2=st.floats(1e-3, math.pi - 1e-3))
def test_fk_then_ik_returns_the_angles_on_the_matching_branch(q1, q2):
    arm = ARMS[1]
    for sign, elbow in ((1.0, "down"), (-1.0, "up")):
        q = np.array([q1, sign * q2])
        back = scara.inverse_kinematics(scara.forward_kinematics(q, arm), arm, elbow=elbow)
        dq = np.angle(np.exp(1j * (back - q)))  # wrap to (-pi, pi]
        assert np.max(np.abs(dq)) < 1e-9


def test_ik_is_vectorised_over_leading_axes():
    arm = ARMS[2]
    rng = np.random.default_rng(0)
    frac, phi = rng.uniform(size=(4, 5)), rng.uniform(-np.pi, np.pi, size=(4, 5))
    r = arm.r_min_m + frac * (arm.r_max_m - arm.r_min_m)
    pts = np.asarray(arm.base_xy_m) + np.stack([r * np.cos(phi), r * np.sin(phi)], -1)
    q = scara.inverse_kinematics(pts, arm, elbow="up")
    assert q.shape == (4, 5, 2)
    np.testing.assert_allclose(scara.forward_kinematics(q, arm), pts, atol=1e-12, rtol=0)
    # Each element agrees with the scalar call.
    np.testing.assert_array_equal(q[2, 3], scara.inverse_kinematics(pts[2, 3], arm, elbow="up"))


def test_elbow_sits_at_link1_length_from_base_and_link2_from_hand():
    arm = ARMS[1]
    p = np.array([0.3, 0.6])
    for elbow in ("up", "down"):
        q = scara.inverse_kinematics(p, arm, elbow=elbow)
        e = elbow_position(q, arm)
        assert math.isclose(np.linalg.norm(e - arm.base_xy_m), arm.l1_m, abs_tol=1e-12)
        assert math.isclose(np.linalg.norm(p - e), arm.l2_m, abs_tol=1e-12)


def test_points_exactly_on_the_reach_circles_are_reachable():
    arm = scara.PAPER_ARM
    for q in ([0.3, 0.0], [1.1, math.pi], [-2.0, -math.pi]):  # stretched and folded arm
        p = scara.forward_kinematics(q, arm)
        back = scara.inverse_kinematics(p, arm)
        assert np.all(np.isfinite(back))
        assert np.linalg.norm(scara.forward_kinematics(back, arm) - p) < 1e-12


@pytest.mark.parametrize(
    "point, r",
    [
        ((0.4, 0.7), 0.806226),  # the paper's circle start, base at the origin
        ((0.2768, 0.7810), 0.828601),  # the paper's squares start
        ((0.672, 0.112), 0.681269),  # the paper's squares goal
        ((0.03, 0.0), 0.03),  # inside the inner disc
        ((0.0, 0.0), 0.0),  # the base itself
    ],
)
def test_unreachable_points_raise_with_distance_and_interval(point, r):
    with pytest.raises(scara.UnreachableError) as info:
        scara.inverse_kinematics(point, scara.PAPER_ARM)
    msg = str(info.value)
    assert isinstance(info.value, ValueError)
    assert f"{r:.6g} m from the base" in msg
    assert "[0.05, 0.65] m" in msg
    assert f"({point[0]:.6g}, {point[1]:.6g})" in msg


def test_one_unreachable_point_in_an_array_raises_and_names_it():
    pts = np.array([[0.3, 0.3], [0.3, 0.3], [0.9, 0.0], [0.3, 0.1]])
    with pytest.raises(scara.UnreachableError, match=r"\(0\.9, 0\) m is 0\.9 m .* \(1 of 4 points out of reach\)"):
        scara.inverse_kinematics(pts)


def test_reach_slack_is_tiny():
    arm = scara.PAPER_ARM
    with pytest.raises(scara.UnreachableError):
        scara.inverse_kinematics([arm.r_max_m + 1e-9, 0.0], arm)
    with pytest.raises(scara.UnreachableError):
        scara.inverse_kinematics([arm.r_min_m - 1e-9, 0.0], arm)


@pytest.mark.parametrize("bad", [[np.nan, 0.3], [np.inf, 0.3], [0.3], [[0.1, 0.2, 0.3]]])
def test_malformed_input_raises_value_error(bad):
    with pytest.raises(ValueError):
        scara.inverse_kinematics(bad)
    with pytest.raises(ValueError):
        scara.forward_kinematics(bad)


def test_unknown_elbow_raises():
    with pytest.raises(ValueError, match="elbow"):
        scara.inverse_kinematics([0.3, 0.3], elbow="left")


def test_printed_eq1_loses_the_angle():
    """README, discrepancy 2: t = (0.7, 0.9) rad; printed eq. (1) gives 1.50 rad."""
    q = np.array([0.7, 0.9])
    p = scara.forward_kinematics(q)
    assert math.isclose(float(paper_eq1_q1(p, q[1])), 1.50096, abs_tol=1e-5)
    np.testing.assert_allclose(scara.inverse_kinematics(p), q, atol=1e-12)


@pytest.mark.parametrize(
    "kwargs",
    [{"l1_m": 0.0}, {"l2_m": -0.3}, {"m1_kg": float("nan")}, {"g_mps2": -9.8}, {"base_xy_m": (0.0, float("inf"))}],
)
def test_arm_rejects_bad_parameters(kwargs):
    with pytest.raises(ValueError):
        scara.Arm(**kwargs)


def test_paper_arm_values_and_reach():
    arm = scara.PAPER_ARM
    assert (arm.l1_m, arm.l2_m, arm.m1_kg, arm.m2_kg, arm.g_mps2) == (0.35, 0.30, 7.872, 4.277, 9.8)
    assert arm.base_xy_m == (0.0, 0.0)
    assert math.isclose(arm.r_min_m, 0.05) and math.isclose(arm.r_max_m, 0.65)
    with pytest.raises(AttributeError):
        arm.l1_m = 1.0  # frozen
