"""Time-optimal timing under joint limits: ``time_path(..., timing="optimal")``.

Each claim against a reference of its own:

* no limit is exceeded by more than 1 % on a 1 kHz resampling, with the
  torques from :func:`scara.inverse_dynamics` (the paper's plans in both
  spaces, both gravity choices, and limits tight enough that the torques
  bind);
* at almost every instant a limit is active (within 2 %);
* the duration is optimal: a straight joint-space edge under speed and
  acceleration limits has a closed-form optimum (a trapezoid in the path
  speed), and a bisection on a uniformly scaled quintic, checked densely,
  gives an upper bound it must not exceed;
* the evaluation of toppra's output (constant ``s''`` between grid points)
  agrees with toppra's own ``ParametrizeConstAccel``, and the vectorised
  torque constraint with toppra's ``JointTorqueConstraint``;
* the torques reproduce the motion under the forward dynamics (the approach
  of ``tests/motion/test_trajectory.py``);
* where gravity alone needs more torque than the limit, the error names the
  joint, the limit and the place; bad limits are refused by name;
* random joint and hand paths under random limits (hypothesis) keep every
  limit within 1 % or are refused where gravity really exceeds a limit, and
  take no less than the closed-form optimum without torque limits.
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

import scara
from scara.motion import (DEFAULT_LIMITS, InfeasibleLimitsError, JointPath, Limits, active_limits, check_limits,
                          share_none_active)
from scara.motion.optimal import GRID_INTERVALS_PER_EDGE, GRID_LIMIT_TOLERANCE, optimal_scaling
from scara.motion.path import HandPath, wrap_angle
from scara.motion.trajectory import Trajectory, time_path

CIRCLES = scara.load_scenario("circles")
SQUARES = scara.load_scenario("squares")
ARM = CIRCLES.arm
GRAVITIES = ("vertical", "horizontal")


def _limits_tuple(limits):
    return limits.qd_max, limits.qdd_max, limits.tau_max


@pytest.fixture(scope="module")
def plans():
    """The paper's hand-space plans and the whole-arm joint-space plans, n = 1000, seed 0."""
    out = {}
    for sc in (CIRCLES, SQUARES):
        out[(sc.name, "hand")] = (sc, scara.plan(sc, 1000, seed=0))
        joint = scara.plan(sc, 1000, seed=0, space="joint")
        out[(sc.name, "joint")] = (joint.problem.scenario, joint)
    assert all(r.found for _, r in out.values())
    return out


# --- the limits hold, and one is active ---------------------------------------------------------------------------


@pytest.mark.parametrize("gravity", GRAVITIES)
@pytest.mark.parametrize("space", ["hand", "joint"])
@pytest.mark.parametrize("name", ["circles", "squares"])
def test_no_limit_is_exceeded_by_more_than_1_percent_at_1_khz(plans, name, space, gravity):
    sc, result = plans[(name, space)]
    traj = result.trajectory(gravity=gravity, timing="optimal")
    table = traj.table(1000.0)
    # The table's torques are the model's inverse dynamics of its own q, q', q''.
    q, qd, qdd = (table[c].to_numpy() for c in (["q1", "q2"], ["q1d", "q2d"], ["q1dd", "q2dd"]))
    np.testing.assert_allclose(table[["tau1", "tau2"]].to_numpy(), scara.inverse_dynamics(q, qd, qdd, sc.arm, gravity),
                               atol=1e-12)
    loose = [1.01 * np.array(v) for v in _limits_tuple(DEFAULT_LIMITS)]
    assert check_limits(table, *loose) == []
    # At rest at every corner.
    _, qd_knots, _ = traj.joints(traj.times_s)
    assert np.max(np.abs(qd_knots)) < 1e-12
    # Faster than the quintic timing of the same path.
    assert traj.duration_s < result.trajectory(gravity=gravity).duration_s


@pytest.mark.parametrize("gravity", GRAVITIES)
@pytest.mark.parametrize("name", ["circles", "squares"])
def test_a_limit_is_active_at_almost_every_instant(plans, name, gravity):
    """Measured at n = 1000, seed 0: no limit within 2 % for 1.0-1.4 % of the time (hand) and 0.4-1.0 % (joint)."""
    for space in ("hand", "joint"):
        sc, result = plans[(name, space)]
        table = result.trajectory(gravity=gravity, timing="optimal").table(1000.0)
        assert share_none_active(table, DEFAULT_LIMITS) < 0.03
        labels = active_limits(table, DEFAULT_LIMITS)
        assert set(labels) <= {"", "qd1", "qd2", "qdd1", "qdd2", "tau1", "tau2"}


def test_tight_torque_limits_bind_and_hold():
    """Torque limits near the static load: the torques reach them, and exceed them by less than 1 %."""
    result = scara.plan(CIRCLES, 300, seed=3)
    limits = Limits(qd_max=3.0, qdd_max=40.0, tau_max=(57.0, 14.0))
    traj = time_path(result.path, ARM, timing="optimal", limits=limits)
    table = traj.table(1000.0)
    assert check_limits(table, *[1.01 * np.array(v) for v in _limits_tuple(limits)]) == []
    labels = active_limits(table, limits)
    assert np.mean(np.isin(labels, ["tau1", "tau2"])) > 0.3
    assert share_none_active(table, limits) < 0.03


def test_active_limits_names_the_nearest_limit():
    import pandas as pd

    table = pd.DataFrame({"t": [0.0, 1.0, 2.0], "q1d": [2.99, 0.0, 0.0], "q2d": [0.0, 0.0, 0.0],
                          "q1dd": [0.0, 0.0, 5.0], "q2dd": [19.9, 0.0, 0.0], "tau1": [0.0, 10.0, 59.0],
                          "tau2": [0.0, 0.0, 0.0]})
    np.testing.assert_array_equal(active_limits(table, DEFAULT_LIMITS), ["qd1", "", "tau1"])
    assert math.isclose(share_none_active(table, DEFAULT_LIMITS), 0.5)


# --- the duration is optimal -------------------------------------------------------------------------------------


def _trapezoid_s(length, v_max, a_max):
    """Shortest rest-to-rest time over ``length`` with ``|s'| <= v_max``, ``|s''| <= a_max``."""
    if length >= v_max**2 / a_max:
        return length / v_max + v_max / a_max
    return 2.0 * math.sqrt(length / a_max)


@pytest.mark.parametrize("qd_max, qdd_max", [(3.0, 20.0), ((1.0, 2.5), (4.0, 30.0))])
def test_straight_joint_edges_take_the_closed_form_optimal_time(qd_max, qdd_max):
    """Without torque limits a straight joint edge ``q = q0 + (s / L) dq`` has path limits
    ``s' <= min_j qd_j L / |dq_j|`` and ``|s''| <= min_j qdd_j L / |dq_j|``: the optimum is a trapezoid."""
    q = np.array([[0.1, 0.2], [1.9, -0.4], [1.85, -0.35], [-0.6, 2.4]])
    limits = Limits(qd_max=qd_max, qdd_max=qdd_max)
    traj = time_path(JointPath.through(q, "box"), ARM, timing="optimal", limits=limits)
    qd, qdd = np.broadcast_to(qd_max, 2), np.broadcast_to(qdd_max, 2)
    for (a, b), t0, t1 in zip(zip(q[:-1], q[1:]), traj.times_s[:-1], traj.times_s[1:]):
        d = np.abs(b - a)
        length = float(np.hypot(*d))
        exact = _trapezoid_s(length, float(np.min(qd * length / d)), float(np.min(qdd * length / d)))
        assert t1 - t0 >= exact * (1 - 1e-9)  # no discrete solution beats the continuous optimum
        assert t1 - t0 <= exact * 1.005, (t1 - t0, exact)


@settings(max_examples=40, deadline=None)
@given(q=st.lists(st.tuples(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0)), min_size=2, max_size=3),
       qd=st.floats(0.5, 5.0), qdd=st.floats(2.0, 40.0), tau1=st.floats(30.0, 90.0), tau2=st.floats(8.0, 30.0),
       gravity=st.sampled_from(GRAVITIES))
@example(q=[(0.0, -0.875), (-1.75, -0.5)], qd=3.0, qdd=15.0, tau1=50.0, tau2=10.0, gravity="vertical")
@example(q=[(0.0, 0.0), (-2.0, 0.0)], qd=3.0, qdd=16.0, tau1=55.0, tau2=13.0, gravity="vertical")
def test_random_joint_paths_keep_their_limits_or_are_refused(q, qd, qdd, tau1, tau2, gravity):
    """Any joint path, any limits: either gravity alone exceeds a torque limit somewhere (refused, and the static
    torque there really is over the limit), or the motion keeps every limit within 1 % at 2 kHz and takes at
    least the closed-form optimum without torque limits (torque limits can only slow it down)."""
    q = np.array(q)
    if np.any(np.hypot(*np.diff(q, axis=0).T) < 1e-3):
        return  # a repeated configuration: nothing to time on that edge
    limits = Limits(qd_max=qd, qdd_max=qdd, tau_max=(tau1, tau2))
    try:
        traj = time_path(JointPath.through(q, "box"), ARM, gravity=gravity, timing="optimal", limits=limits)
    except InfeasibleLimitsError as exc:
        assert gravity == "vertical" and "against gravity" in str(exc)
        qs = np.concatenate([a + np.linspace(0, 1, 200)[:, None] * (b - a) for a, b in zip(q[:-1], q[1:])])
        static = scara.inverse_dynamics(qs, 0 * qs, 0 * qs, ARM, gravity)
        assert np.any(np.abs(static) > np.array([tau1, tau2]))
        return
    rate = max(2000.0, 5.0 / float(np.min(np.diff(traj.times_s))))
    table = traj.table(rate)
    assert check_limits(table, 1.01 * qd, 1.01 * qdd, (1.01 * tau1, 1.01 * tau2)) == []
    unbounded_torque = time_path(JointPath.through(q, "box"), ARM, gravity=gravity, timing="optimal",
                                 limits=Limits(qd_max=qd, qdd_max=qdd))
    # Torque limits can only slow the motion down, up to the solver's own resolution: where they do not bind, TOPP-RA
    # with and without them differs by about 1e-8 (relative; 1.2e-8 and 1.3e-8 measured), inside the 1e-6 it accepts
    # at its grid points (GRID_LIMIT_TOLERANCE).
    assert traj.duration_s >= unbounded_torque.duration_s * (1 - GRID_LIMIT_TOLERANCE)
    for (a, b), t0, t1 in zip(zip(q[:-1], q[1:]), unbounded_torque.times_s[:-1], unbounded_torque.times_s[1:]):
        d = np.abs(b - a)
        length = float(np.hypot(*d))
        exact = _trapezoid_s(length, float(np.min(qd * length / np.maximum(d, 1e-300))),
                             float(np.min(qdd * length / np.maximum(d, 1e-300))))
        assert exact * (1 - 1e-9) <= t1 - t0 <= exact * 1.005


@settings(max_examples=25, deadline=None)
@given(polar=st.lists(st.tuples(st.floats(0.12, 0.62), st.floats(-math.pi, math.pi)), min_size=2, max_size=3),
       tau1=st.floats(56.0, 90.0), gravity=st.sampled_from(GRAVITIES), elbow=st.sampled_from(["up", "down"]))
def test_random_hand_paths_keep_their_limits(polar, tau1, gravity, elbow):
    """Any hand path inside the reach (edges clear of the inner disc), either elbow: every limit within 1 % at
    2 kHz, at rest at every corner, and faster than the quintic timing whenever the quintic keeps the limits."""
    from hypothesis import assume

    r, angle = np.array(polar).T
    path = np.array(ARM.base_xy_m) + np.column_stack([r * np.cos(angle), r * np.sin(angle)])
    assume(np.all(np.hypot(*np.diff(path, axis=0).T) > 1e-3))
    limits = Limits(qd_max=3.0, qdd_max=20.0, tau_max=(tau1, 20.0))
    try:
        traj = time_path(path, ARM, elbow=elbow, gravity=gravity, timing="optimal", limits=limits)
    except scara.UnreachableError:
        assume(False)  # an edge crosses the unreachable disc around the base
    rate = max(2000.0, 5.0 / float(np.min(np.diff(traj.times_s))))
    table = traj.table(rate)
    assert check_limits(table, 3.03, 20.2, (1.01 * tau1, 20.2)) == []
    assert np.max(np.abs(traj.joints(traj.times_s)[1])) < 1e-9
    quintic = time_path(path, ARM, elbow=elbow, gravity=gravity)
    if not check_limits(quintic.table(rate), *_limits_tuple(limits)):
        assert traj.duration_s < quintic.duration_s


def _bisected_uniform_quintic(path, arm, gravity, limits, rate_hz=20_000.0):
    """The shortest total time T of the quintic timing scaled uniformly (every edge by one factor), found by
    bisection, at which a dense check (``rate_hz``) finds no limit exceeded: an upper bound on the optimum."""

    def feasible(duration_s):
        traj = time_path(path, arm, gravity=gravity, duration_s=duration_s)
        return check_limits(traj.table(rate_hz), *_limits_tuple(limits)) == []

    lo, hi = 0.01, 1.0
    while not feasible(hi):
        lo, hi = hi, 2 * hi
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if feasible(mid) else (mid, hi)
    return hi


@pytest.mark.parametrize("gravity", GRAVITIES)
def test_optimal_hand_motion_is_no_slower_than_the_best_uniformly_scaled_quintic(gravity):
    path = np.array([[0.25, 0.55], [0.42, 0.62], [0.50, 0.48]])
    limits = Limits(qd_max=3.0, qdd_max=20.0, tau_max=(60.0, 16.0))
    bound = _bisected_uniform_quintic(path, ARM, gravity, limits)
    optimal = time_path(path, ARM, gravity=gravity, timing="optimal", limits=limits)
    assert optimal.duration_s <= bound
    # Not a vacuous bound: the rest-to-rest optimum is well below it.
    assert optimal.duration_s < 0.9 * bound


@pytest.mark.parametrize("gravity", GRAVITIES)
def test_optimal_joint_motion_is_no_slower_than_the_best_uniformly_scaled_quintic(gravity):
    q = np.array([[0.3, 1.0], [1.2, 0.4], [1.5, 1.4]])
    limits = Limits(qd_max=2.0, qdd_max=15.0, tau_max=(58.0, 18.0))
    bound = _bisected_uniform_quintic(JointPath.through(q, "box"), ARM, gravity, limits)
    optimal = time_path(JointPath.through(q, "box"), ARM, gravity=gravity, timing="optimal", limits=limits)
    assert optimal.duration_s <= bound
    assert optimal.duration_s < 0.9 * bound


def test_a_finer_grid_converges_to_the_same_duration():
    """The grid's effect on the duration: the default grid against one at least four times finer, on a paper plan."""
    path = HandPath.through(scara.plan(SQUARES, 1000, seed=0).path)
    coarse = optimal_scaling(path, SQUARES.arm, "down", "vertical", DEFAULT_LIMITS)
    fine = optimal_scaling(path, SQUARES.arm, "down", "vertical", DEFAULT_LIMITS, grid_intervals=4 * GRID_INTERVALS_PER_EDGE)
    assert fine.duration_s <= coarse.duration_s * (1 + 1e-9)
    assert coarse.duration_s / fine.duration_s - 1 < 0.002


# --- against toppra's own pieces -------------------------------------------------------------------------------


class _StraightJointEdge:
    """A straight joint edge that toppra can evaluate anywhere (the test's own path class)."""

    def __new__(cls, q0, q1):
        import toppra

        class Edge(toppra.interpolator.AbstractGeometricPath):
            def __init__(self):
                self.q0, self.dq = np.asarray(q0, float), np.asarray(q1, float) - np.asarray(q0, float)
                self.length = float(np.hypot(*self.dq))

            @property
            def dof(self):
                return 2

            @property
            def path_interval(self):
                return np.array([0.0, self.length])

            def __call__(self, s, order=0):
                s = np.atleast_1d(np.asarray(s, float))
                if order == 0:
                    out = self.q0 + (s / self.length)[:, None] * self.dq
                elif order == 1:
                    out = np.broadcast_to(self.dq / self.length, (len(s), 2)).copy()
                else:
                    out = np.zeros((len(s), 2))
                return out

        return Edge()


def test_the_motion_agrees_with_toppras_constant_acceleration_parametrizer():
    import toppra

    q0, q1 = np.array([0.2, 0.5]), np.array([1.4, -0.3])
    traj = time_path(JointPath.through([q0, q1], "box"), ARM, timing="optimal", gravity="vertical")
    scaling = traj.scaling
    s, sd, _ = scaling.phase_plane()[0]
    reference = toppra.ParametrizeConstAccel(_StraightJointEdge(q0, q1), s, sd)
    assert math.isclose(reference.path_interval[1], traj.duration_s, rel_tol=1e-12)
    t = np.linspace(0.0, traj.duration_s, 777)
    q, qd, _ = traj.joints(t)
    np.testing.assert_allclose(q, reference(t), atol=1e-10)
    np.testing.assert_allclose(qd, reference(t, 1), atol=1e-8)


def test_the_vectorised_torque_constraint_equals_toppras():
    import toppra.constraint as tc

    from scara.motion.optimal import _torque_constraint, torque_coefficients

    edge = _StraightJointEdge([0.3, 1.1], [1.7, -0.2])
    grid = np.linspace(0.0, edge.length, 31)
    lim = np.array([[-60.0, 60.0], [-20.0, 20.0]])

    def inv_dyn(q, qd, qdd):
        return scara.inverse_dynamics(q, qd, qdd, ARM, "vertical")

    coefficients = torque_coefficients(edge.eval(grid), edge.evald(grid), edge.evaldd(grid), ARM, "vertical")
    ours = _torque_constraint(tc)(coefficients, lim)
    theirs = tc.JointTorqueConstraint(inv_dyn, lim, np.zeros(2), discretization_scheme=tc.DiscretizationType.Interpolation)
    for a, b in zip(ours.compute_constraint_params(edge, grid), theirs.compute_constraint_params(edge, grid)):
        if a is None:
            assert b is None
        else:
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)


# --- a motion of the arm ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("gravity", GRAVITIES)
def test_forward_dynamics_under_the_torques_reproduces_the_motion(gravity):
    """As for the quintic (tests/motion/test_trajectory.py): integrate ``q'' = M^-1 (tau(t) - C q' - G)`` edge by edge from
    the planned state at rest at each corner. ``q''`` jumps at TOPP-RA's grid points, so the integration restarts at
    each of them too (from the integrated state, not the planned one). One edge: one integration of about 200
    evaluations per grid interval; a short edge (5 cm), so that its grid has few intervals."""
    traj = time_path([[0.25, 0.55], [0.30, 0.57]], ARM, gravity=gravity, timing="optimal")
    sc = traj.scaling

    def rhs(t, x):
        tau = traj.torques(np.array([t]))[0]
        return np.concatenate([x[2:], scara.forward_dynamics(x[:2], x[2:], tau, ARM, gravity=gravity)])

    worst = 0.0
    for i, (t0, t1) in enumerate(zip(traj.times_s[:-1], traj.times_s[1:])):
        q0, qd0, _ = traj.joints(np.array([t0]))
        x = np.concatenate([q0[0], qd0[0]])
        bounds = np.append(sc.interval_t0_s[sc.interval_piece == i], t1)
        for a, b in zip(bounds[:-1], bounds[1:]):
            mid = np.array([0.5 * (a + b), b])
            sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=1e-9, atol=1e-9, t_eval=mid)
            assert sol.success
            x = sol.y[:, -1]
            worst = max(worst, float(np.max(np.abs(wrap_angle(sol.y[:2].T - traj.joints(mid)[0])))))
    assert worst < 1e-6


# --- no solution, bad input ---------------------------------------------------------------------------------------


def test_gravity_beyond_the_torque_limit_names_the_joint_the_limit_and_the_place():
    # The hand far out to the side: holding the arm still takes about 50 N m at joint 1 against vertical gravity.
    path = np.array(ARM.base_xy_m) + np.array([[0.55, 0.0], [0.60, 0.02]])
    limits = Limits(qd_max=3.0, qdd_max=20.0, tau_max=(40.0, 20.0))
    with pytest.raises(InfeasibleLimitsError, match=r"tau_max for joint 1 is 40 N m.*piece 0 of 1.*hand at "
                                                    r"\(0\.\d+, 0\.\d+\) m.*takes \d+\.?\d* N m against gravity"):
        time_path(path, ARM, timing="optimal", limits=limits)
    assert issubclass(InfeasibleLimitsError, ValueError)
    # Without gravity in the plane of motion the same limits admit a motion.
    traj = time_path(path, ARM, timing="optimal", limits=limits, gravity="horizontal")
    assert traj.duration_s > 0


@pytest.mark.parametrize("limits, match", [
    (dict(qd_max=0.0), r"qd_max .*positive"),
    (dict(qdd_max=-1.0), r"qdd_max .*positive"),
    (dict(tau_max=(60.0, math.nan)), r"tau_max .*positive"),
    (dict(tau_max=(60.0, 20.0, 5.0)), r"tau_max .*3 values"),
])
def test_bad_limits_are_refused_by_name(limits, match):
    with pytest.raises(ValueError, match=match):
        Limits(**limits)


@pytest.mark.parametrize("kwargs, match", [
    (dict(timing="optimal", duration_s=3.0), r"duration_s=3.0 cannot be combined with timing='optimal'"),
    (dict(limits=DEFAULT_LIMITS), r"limits apply to timing='optimal' or 'jerk' only"),
    (dict(timing="optimal", limits=Limits(qd_max=3.0, qdd_max=20.0, qddd_max=400.0)),
     r"qddd_max \(a jerk limit\) applies to timing='jerk' only"),
    (dict(timing="optimal", limits=(3.0, 20.0, 60.0)), r"limits must be a scara.motion.Limits"),
    (dict(timing="optimal", limits=Limits(qd_max=3.0)), r"limits must include qdd_max or tau_max"),
    (dict(timing="fastest"), r"timing must be one of \('quintic', 'optimal', 'jerk'\)"),
])
def test_time_path_refuses_what_does_not_apply(kwargs, match):
    path = np.array([[0.25, 0.55], [0.42, 0.62]])
    with pytest.raises(ValueError, match=match):
        time_path(path, ARM, **kwargs)


def test_a_start_on_the_reach_circle_is_timed_within_the_limits():
    """On the outer reach circle dq/ds is infinite (q2 goes like the square root of s), but from rest at constant
    s'' the joints move like t, at finite speed and acceleration: the limits hold at 20 kHz."""
    start = np.array(ARM.base_xy_m) + [ARM.r_max_m, 0.0]
    path = np.array([start, start + [-0.1, 0.05]])
    traj = time_path(path, ARM, timing="optimal")
    table = traj.table(20_000.0)
    assert check_limits(table, *[1.01 * np.array(v) for v in _limits_tuple(DEFAULT_LIMITS)]) == []
    assert np.all(np.isfinite(table.to_numpy()))


def test_a_path_of_zero_length_is_at_rest():
    traj = time_path([[0.3, 0.5], [0.3, 0.5]], ARM, timing="optimal")
    assert traj.duration_s == 0.0
    assert len(traj.table()) == 1


def test_a_joint_path_object_and_a_trajectory_built_by_hand_agree():
    q = np.array([[0.3, 1.0], [1.2, 0.4]])
    a = time_path(JointPath.through(q, "box"), ARM, timing="optimal")
    path = JointPath.through(q, "box")
    b = Trajectory(path, optimal_scaling(path, ARM, "down", "vertical", DEFAULT_LIMITS), ARM)
    np.testing.assert_array_equal(a.table().to_numpy(), b.table().to_numpy())
    assert dataclasses.replace(a.scaling, solve_time_s=0.0).duration_s == b.duration_s
