"""The singular arm: moves that start or end on a reach circle (det J = l1 l2 sin q2 = 0).

Fully stretched (outer circle, q2 = 0) or fully folded (inner circle,
q2 = pi), the Jacobian has rank one, and a start on the outer circle must
not make ``table()`` solve a singular system. The joint rates are finite
everywhere; q'' is unbounded like t^(-1/2) near the
instant of rest, and these tests show it rather than hide it, beside the same
move started 1 mm away from the circle.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import scara
from scara.geometry.polyline import distance_to_polyline
from scara.motion.rates import SINGULAR_SIN_Q2, singular, solve_jacobian
from scara.motion import time_path

ARM = scara.load_scenario("circles").arm
BASE = np.array(ARM.base_xy_m)
GOAL = BASE + np.array([0.25, 0.2])  # 0.32 m from the base, well inside both circles
EAST = np.array([1.0, 0.0])

# (name, start on the circle, the same start 1 mm inside the reachable annulus)
CIRCLES = [("outer", BASE + ARM.r_max_m * EAST, BASE + (ARM.r_max_m - 1e-3) * EAST),
           ("inner", BASE + ARM.r_min_m * EAST, BASE + (ARM.r_min_m + 1e-3) * EAST)]


def _stretched_start():
    """A start computed by forward kinematics of the stretched arm, as a caller might."""
    return scara.forward_kinematics([0.3, 0.0], ARM)


@pytest.mark.parametrize("name, start, _", CIRCLES, ids=[c[0] for c in CIRCLES])
def test_start_on_a_reach_circle_gives_a_finite_table_that_follows_the_path(name, start, _):
    q0 = scara.inverse_kinematics(start, ARM)
    assert singular(q0)  # the test exercises the singular case
    for gravity in ("vertical", "horizontal"):
        traj = time_path([start, GOAL], ARM, gravity=gravity)
        tab = traj.table()  # raised LinAlgError for the outer circle before
        assert np.all(np.isfinite(tab.to_numpy()))
        # At the singular instant the hand is at rest: q' = 0 and (x'' = 0 there) q'' = 0.
        assert np.all(tab[["q1d", "q2d", "q1dd", "q2dd"]].iloc[0].to_numpy() == 0.0)
        hand = scara.forward_kinematics(tab[["q1", "q2"]].to_numpy(), ARM)
        assert np.max(distance_to_polyline(hand, [start, GOAL])) < 1e-9
        np.testing.assert_allclose(hand, tab[["x", "y"]].to_numpy(), atol=1e-9)


@pytest.mark.parametrize("start", [_stretched_start(), CIRCLES[0][1]], ids=["fk-stretched", "outer"])
def test_goal_and_corner_on_the_outer_circle(start):
    """The same at the end of a move and at a corner, where the arm is at rest too."""
    for path in ([GOAL, start], [GOAL, start, BASE + np.array([0.3, -0.2])]):
        traj = time_path(path, ARM)
        tab = traj.table()
        assert np.all(np.isfinite(tab.to_numpy()))
        q, qd, qdd = traj.joints(traj.times_s)
        assert np.all(qd == 0.0) and np.all(np.isfinite(qdd))
        hand = scara.forward_kinematics(tab[["q1", "q2"]].to_numpy(), ARM)
        assert np.max(distance_to_polyline(hand, path)) < 1e-9


@pytest.mark.parametrize("name, start, inside", CIRCLES, ids=[c[0] for c in CIRCLES])
def test_qdd_grows_like_one_over_root_t_on_the_circle_and_stays_bounded_inside(name, start, inside):
    """Leaving the circle, the hand's distance from it grows like t^3 (quintic), q2 like t^(3/2):
    q' ~ t^(1/2) -> 0 and q'' ~ t^(-1/2) -> infinity. From 1 mm inside, q'' ~ t -> 0."""
    t = np.array([1e-4, 1e-3, 1e-2])
    on = time_path([start, GOAL], ARM)
    _, qd, qdd = on.joints(t)
    peak_qd, peak_qdd = np.max(np.abs(qd), axis=1), np.max(np.abs(qdd), axis=1)
    # Exponents over each decade of t: q'' ~ t^(-1/2), q' ~ t^(+1/2) (the leading terms; 0.512 at worst).
    np.testing.assert_allclose(np.log10(peak_qdd[1:] / peak_qdd[:-1]), -0.5, atol=0.015)
    np.testing.assert_allclose(np.log10(peak_qd[1:] / peak_qd[:-1]), 0.5, atol=0.015)
    off = time_path([inside, GOAL], ARM)
    _, qd_in, qdd_in = off.joints(t)
    qdd_in = np.max(np.abs(qdd_in), axis=1)
    np.testing.assert_allclose(np.log10(qdd_in[1:] / qdd_in[:-1]), 1.0, atol=0.01)  # q'' ~ t: bounded, zero at t = 0
    # The numbers of the report: q'' at 1 ms on the circle against the whole 1 mm-inside move.
    tab_on, tab_in = on.table(), off.table()
    peak_on = tab_on[["q1dd", "q2dd"]].abs().max().max()
    peak_in = tab_in[["q1dd", "q2dd"]].abs().max().max()
    assert peak_on == pytest.approx(peak_qdd[1], rel=1e-12)  # the table's peak is its second sample, t = 1 ms
    assert {"outer": 27.0, "inner": 63.0}[name] < peak_on < {"outer": 27.3, "inner": 63.6}[name]
    assert peak_in < {"outer": 3.3, "inner": 5.7}[name]
    # ... and it grows with the sampling rate (another sample nearer t = 0), by sqrt(10) for 10x.
    peak_10k = on.table(1e4)[["q1dd", "q2dd"]].abs().max().max()
    assert peak_10k == pytest.approx(np.sqrt(10.0) * peak_on, rel=0.02)
    assert off.table(1e4)[["q1dd", "q2dd"]].abs().max().max() == pytest.approx(peak_in, rel=1e-3)


@pytest.mark.parametrize("name, start, _", CIRCLES, ids=[c[0] for c in CIRCLES])
def test_rates_match_finite_differences_after_the_singular_start(name, start, _):
    traj = time_path([start, GOAL], ARM)
    t = np.linspace(0.02, traj.duration_s, 20001)
    q, qd, qdd = traj.joints(t)
    h = t[1] - t[0]
    assert np.max(np.abs((q[2:] - q[:-2]) / (2 * h) - qd[1:-1])) < 1e-4 * np.max(np.abs(qd))
    assert np.max(np.abs((q[2:] - 2 * q[1:-1] + q[:-2]) / h**2 - qdd[1:-1])) < 1e-3 * np.max(np.abs(qdd))


@pytest.mark.parametrize("name, start, _", CIRCLES, ids=[c[0] for c in CIRCLES])
def test_forward_dynamics_reproduces_the_motion_after_the_singular_start(name, start, _):
    """Horizontal arm: integrating q'' = M^-1 (tau - C q') from the planned state at t = 10 ms
    (after the unbounded, integrable spike of q'') follows the planned joints to 1e-7 rad."""
    traj = time_path([start, GOAL], ARM, gravity="horizontal")

    def rhs(t, x):
        tau = traj.torques(np.array([t]))[0]
        return np.concatenate([x[2:], scara.forward_dynamics(x[:2], x[2:], tau, ARM, gravity="horizontal")])

    t0 = 0.01
    q0, qd0, _ = traj.joints(np.array([t0]))
    ts = np.linspace(t0, traj.duration_s, 200)
    sol = solve_ivp(rhs, (t0, traj.duration_s), np.concatenate([q0[0], qd0[0]]), method="DOP853", rtol=1e-11,
                    atol=1e-11, t_eval=ts)
    q_ref, _, _ = traj.joints(ts)
    assert sol.success and np.max(np.abs(sol.y[:2].T - q_ref)) < 1e-7


def test_singular_solve_is_the_least_norm_least_squares_solution():
    """At the stretched and folded arm: against numpy's lstsq (SVD, tiny singular value cut)."""
    rng = np.random.default_rng(3)
    for q2 in (0.0, np.pi, 1e-9, np.pi - 1e-9):
        q = np.array([rng.uniform(-np.pi, np.pi), q2])
        assert singular(q)
        jac = scara.model.arm.jacobian(q, ARM)
        for rhs in (rng.normal(size=2), jac @ rng.normal(size=2)):  # any direction; one J can reach
            ref = np.linalg.lstsq(jac, rhs, rcond=1e-6)[0]
            np.testing.assert_allclose(solve_jacobian(jac, rhs, singular(q)), ref, atol=1e-12)
    # Away from the threshold the plain solve is used, exactly as numpy's.
    q = np.array([[0.3, 10 * SINGULAR_SIN_Q2], [0.3, 1.0]])
    jac = scara.model.arm.jacobian(q, ARM)
    rhs = rng.normal(size=(2, 2))
    assert not np.any(singular(q))
    assert np.array_equal(solve_jacobian(jac, rhs, singular(q)), np.linalg.solve(jac, rhs[..., None])[..., 0])


def test_an_edge_touching_the_inner_circle_makes_the_joint_rates_jump():
    """Not a crash but a limit of the fixed elbow branch (documented in scara.motion.rates): passing the
    folded arm at speed, q2 reflects at pi and q' jumps; the table stays finite and on the path."""
    a, b = BASE + np.array([-0.3, ARM.r_min_m]), BASE + np.array([0.3, ARM.r_min_m])  # tangent at the middle
    traj = time_path([a, b], ARM, gravity="horizontal")
    tab = traj.table()
    assert np.all(np.isfinite(tab.to_numpy()))
    hand = scara.forward_kinematics(tab[["q1", "q2"]].to_numpy(), ARM)
    assert np.max(distance_to_polyline(hand, [a, b])) < 1e-9
    mid = traj.duration_s / 2  # the hand passes the tangent point at the middle of the edge, at full speed
    _, before, _ = traj.joints(np.array([mid - 1e-6]))
    _, after, _ = traj.joints(np.array([mid + 1e-6]))
    assert before[0, 1] > 0.7 and after[0, 1] < -0.7  # q2' changes sign: q2 = pi - k |t - mid|
    assert abs(after[0, 0] - before[0, 0]) > 9.0  # and q1' jumps by more than 9 rad/s
