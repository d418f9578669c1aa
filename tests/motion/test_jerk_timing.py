"""Jerk-limited timing: ``time_path(..., timing="jerk")`` (:mod:`scara.motion.jerk`).

Each claim against a reference of its own:

* on every bundled plan (both plane maps in the hand and the joint space,
  both gravity choices, and a cell plan with its third axis) no limit (speed,
  acceleration, jerk, torque) is exceeded by more than 1 % at 1 kHz, with
  the jerk as the difference quotient of the 1 kHz accelerations (not the
  module's own central difference) and the torques from
  :func:`scara.inverse_dynamics`;
* the motion stays on the checked path: the hand on the planned polyline
  (shapely's distance), the joints on the planned joint-space segments;
* on straight joint edges the profile is ruckig's own multi-axis
  phase-synchronised one, where ruckig can phase-synchronise (same duration,
  same positions), and never faster than ruckig's time-synchronised one
  where it cannot (which leaves the straight line);
* the acceleration is continuous (the jerk is bounded) and the motion rests
  at every corner;
* torque limits close to what holding the arm still takes are met after a
  finite number of repair rounds (hypothesis), or refused where gravity
  alone exceeds them;
* the timing is homogeneous in time: limits scaled by ``c``, ``c^2``,
  ``c^3`` give the duration divided by ``c``;
* a jerk limit of 0, negative, NaN or infinite is refused by name.
"""

import math

import numpy as np
import pytest
import ruckig
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import scara
from scara.motion import InfeasibleLimitsError, JointPath, Limits
from scara.motion.jerk import DEFAULT_JERK_LIMITS
from scara.motion.trajectory import time_path
from scara.tasks.plan import robot_limits

CIRCLES = scara.load_scenario("circles")
ARM = CIRCLES.arm
RATE_HZ = 1000.0


@pytest.fixture(scope="module")
def plans():
    """The paper's maps in the hand and the joint space (n = 1000, seed 0), and a cell plan."""
    out = {}
    for name in ("circles", "squares"):
        sc = scara.load_scenario(name)
        for space in ("hand", "joint"):
            out[(name, space)] = scara.plan(sc, 1000, seed=0, space=space)
    out[("circles_cell", "cell")] = scara.plan(scara.load_scenario("circles_cell"), 300, seed=0, space="cell")
    assert all(r.found for r in out.values())
    return out


def _ratios_at_1khz(traj, limits):
    """Each limit's largest ratio on the 1 kHz table grid, the jerk from the accelerations' difference quotients."""
    t = traj.sample_times(RATE_HZ)
    q, qd, qdd = traj.joints(t)
    out = {"qd": np.max(np.abs(qd) / limits.qd_max), "qdd": np.max(np.abs(qdd) / limits.qdd_max),
           "qddd": np.max(np.abs(np.diff(qdd, axis=0)) / np.diff(t)[:, None] / limits.qddd_max)}
    if limits.tau_max is not None:
        out["tau"] = np.max(np.abs(scara.inverse_dynamics(q, qd, qdd, traj.arm, traj.gravity)) / limits.tau_max)
    return out


def _on_path_m(traj, result):
    """How far the motion leaves the planned path: the hand from the planned polyline [m] (hand space), the joints
    from the planned joint-space segments [rad, rad, m] (joint and cell spaces)."""
    t = np.linspace(0.0, traj.duration_s, 4001)
    vertices = traj.path.vertices
    if traj.path.unit == "m":  # the hand on its polyline
        line = shapely.LineString(vertices)
        hand = traj.hand(t)[0]
        return max(line.distance(shapely.Point(p)) for p in hand)
    q = traj.joints(t)[0]  # the joints on the planned joint-space segments: the least distance to any of them
    a, b = vertices[:-1], vertices[1:]
    d = b - a
    s = np.clip(np.einsum("nsk,sk->ns", q[:, None, :] - a[None], d) / np.sum(d * d, axis=1), 0.0, 1.0)
    return float(np.max(np.min(np.linalg.norm(q[:, None, :] - (a + s[..., None] * d), axis=2), axis=1)))


#: The plans and gravity choices checked; the cell's timing has no torque model, so gravity does not enter it.
TIMED = [(key, gravity) for key in (("circles", "hand"), ("squares", "hand"), ("circles", "joint"), ("squares", "joint"))
         for gravity in ("vertical", "horizontal")] + [(("circles_cell", "cell"), "vertical")]


@pytest.mark.parametrize("key, gravity", TIMED)
def test_every_limit_holds_within_1_percent_at_1_khz_and_the_path_is_kept(plans, key, gravity):
    result = plans[key]
    if key[1] == "cell":
        options = robot_limits(result.problem.scenario.cell.robot, "jerk")
        traj = time_path(result.problem.geometric_path(result.path), result.problem.scenario.arm, **options)
        limits = options["limits"]
    else:
        limits = DEFAULT_JERK_LIMITS
        traj = result.trajectory(timing="jerk", gravity=gravity)
    ratios = _ratios_at_1khz(traj, limits)
    assert max(ratios.values()) <= 1.01, ratios
    # a limit binds on every piece: the jerk-limited motion is as fast as its bounds allow
    assert max(ratios.values()) >= 0.9, ratios
    assert _on_path_m(traj, result) <= 1e-9


def test_the_acceleration_is_continuous_and_the_motion_rests_at_every_corner(plans):
    traj = plans[("circles", "hand")].trajectory(timing="jerk")
    t = np.linspace(0.0, traj.duration_s, 200_001)
    _, qd, qdd = traj.joints(t)
    dt = t[1] - t[0]
    # with |q'''| <= qddd_max, q'' moves by at most qddd_max dt between samples (1 % slack for the curvature terms)
    assert np.max(np.abs(np.diff(qdd, axis=0)) / dt / DEFAULT_JERK_LIMITS.qddd_max) <= 1.01
    _, qd_k, qdd_k = traj.joints(traj.times_s)
    assert np.max(np.abs(qd_k)) <= 1e-9 and np.max(np.abs(qdd_k)) <= 1e-6


def _ruckig_multi_axis(delta, v, a, j, synchronization):
    """Ruckig's own rest-to-rest motion of ``len(delta)`` axes from 0 to ``delta`` (the straight edge's reference)."""
    n = len(delta)
    inp = ruckig.InputParameter(n)
    inp.current_position, inp.target_position = [0.0] * n, list(delta)
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = list(v), list(a), list(j)
    inp.synchronization = synchronization
    traj = ruckig.Trajectory(n)
    assert ruckig.Ruckig(n).calculate(inp, traj) == ruckig.Result.Working
    return traj


@settings(max_examples=60, deadline=None)
@given(delta=st.lists(st.floats(-2.0, 2.0).filter(lambda x: abs(x) > 1e-3), min_size=2, max_size=3),
       v=st.lists(st.floats(0.5, 5.0), min_size=3, max_size=3),
       a=st.lists(st.floats(2.0, 50.0), min_size=3, max_size=3),
       j=st.lists(st.floats(20.0, 2000.0), min_size=3, max_size=3))
def test_a_straight_edge_is_ruckigs_phase_synchronised_motion(delta, v, a, j):
    d = len(delta)
    v, a, j = v[:d], a[:d], j[:d]
    path = JointPath.through(np.array([np.zeros(d), delta]), "box", axis_units=("rad",) * d)
    ours = time_path(path, ARM, timing="jerk", limits=Limits(qd_max=v, qdd_max=a, qddd_max=j))
    phase = _ruckig_multi_axis(delta, v, a, j, ruckig.Synchronization.Phase)
    t = np.linspace(0.0, phase.duration, 101)
    theirs = np.array([phase.at_time(x)[0] for x in t])
    u = theirs @ np.asarray(delta) / np.dot(delta, delta)
    straight = np.max(np.abs(theirs - u[:, None] * np.asarray(delta))) <= 1e-9
    if straight:  # ruckig phase-synchronised: the same motion
        assert ours.duration_s == pytest.approx(phase.duration, rel=1e-9)
        assert np.max(np.abs(ours.joints(t)[0] - theirs)) <= 1e-9
    else:  # ruckig fell back to time synchronisation, off the line: less constrained, so never slower than ours
        timed = _ruckig_multi_axis(delta, v, a, j, ruckig.Synchronization.Time)
        assert timed.duration <= ours.duration_s * (1 + 1e-9)


def test_ruckig_cannot_always_phase_synchronise_and_the_straight_line_is_kept_anyway():
    """Speed binding one joint and acceleration the other: ruckig leaves the line; ours keeps it, slower."""
    delta, v, a, j = [1.0, 1.0], [0.6, 100.0], [100.0, 1.0], [1e4, 1e4]
    phase = _ruckig_multi_axis(delta, v, a, j, ruckig.Synchronization.Phase)
    mid = np.array(phase.at_time(phase.duration / 4)[0])
    assert abs(mid[0] - mid[1]) > 0.01  # ruckig's motion is off the diagonal
    path = JointPath.through(np.array([[0.0, 0.0], delta]), "box")
    ours = time_path(path, ARM, timing="jerk", limits=Limits(qd_max=v, qdd_max=a, qddd_max=j))
    q = ours.joints(np.linspace(0.0, ours.duration_s, 101))[0]
    assert np.max(np.abs(q[:, 0] - q[:, 1])) <= 1e-12
    # the 1-D bounds: V = 0.6, A = 1 (the trapezoid takes L / V + V / A plus the jerk's ramps)
    assert ours.duration_s >= 1.0 / 0.6 + 0.6 / 1.0


@settings(max_examples=25, deadline=None)
@given(margin=st.floats(1.001, 1.5), seed=st.integers(0, 50))
def test_torque_limits_near_the_static_torque_are_met_after_finitely_many_rounds(margin, seed):
    """Torque limits a little above what holding the arm still needs on the path: the repair ends, and every limit
    holds at 1 kHz; limits below it are refused before any timing."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(-2.5, 2.5, size=(3, 2))
    path = JointPath.through(q, "box")
    dense = path.piece(np.repeat(np.arange(2), 200), np.tile(np.linspace(0, 1, 200), 2))[0]
    static = np.max(np.abs(scara.gravity_torque(dense, ARM, "vertical")), axis=0)
    tau = tuple(static * margin + 0.5)
    limits = Limits(qd_max=3.0, qdd_max=20.0, tau_max=tau, qddd_max=400.0)
    traj = time_path(path, ARM, timing="jerk", limits=limits)
    assert max(_ratios_at_1khz(traj, limits).values()) <= 1.01
    low = Limits(qd_max=3.0, qdd_max=20.0, tau_max=tuple(static * 0.9), qddd_max=400.0)
    with pytest.raises(InfeasibleLimitsError, match="holding the arm still"):
        time_path(path, ARM, timing="jerk", limits=low)


@pytest.mark.parametrize("c", [1e-2, 0.5, 3.0, 1e2])
def test_the_timing_is_homogeneous_in_time(plans, c):
    """No gravity torque (horizontal): speed x c, acceleration x c^2, jerk x c^3 divides the duration by c."""
    result = plans[("squares", "hand")]
    base = DEFAULT_JERK_LIMITS
    scaled = Limits(qd_max=tuple(x * c for x in base.qd_max), qdd_max=tuple(x * c**2 for x in base.qdd_max),
                    tau_max=tuple(x * c**2 for x in base.tau_max), qddd_max=tuple(x * c**3 for x in base.qddd_max))
    one = result.trajectory(timing="jerk", gravity="horizontal").duration_s
    assert result.trajectory(timing="jerk", gravity="horizontal", limits=scaled).duration_s == pytest.approx(
        one / c, rel=1e-6)


def test_extreme_jerk_limits_are_timed_or_refused_never_wrong():
    """A jerk limit far above what binds is timed (ruckig's numbers kept in range); one far below is refused."""
    path = JointPath.through(np.array([[0.2, 0.3], [0.9, -0.4]]), "box")
    huge = time_path(path, ARM, timing="jerk", limits=Limits(qd_max=3.0, qdd_max=20.0, qddd_max=1e300))
    bang = time_path(path, ARM, timing="optimal", limits=Limits(qd_max=3.0, qdd_max=20.0))
    assert huge.duration_s == pytest.approx(bang.duration_s, rel=1e-3)  # no jerk limit: TOPP-RA's trapezoid
    with pytest.raises(InfeasibleLimitsError):
        time_path(path, ARM, timing="jerk", limits=Limits(qd_max=3.0, qdd_max=20.0, qddd_max=1e-300))


def test_gravity_beyond_a_torque_limit_between_grid_points_is_refused():
    """Torque limits below what holding still takes somewhere on the path: refused, never a timing that breaks
    them (the check's samples lie between the bounds' grid points)."""
    path = JointPath.through(np.array([[0.0, 0.0], [1.2, 0.4]]), "box")
    dense = path.piece(np.zeros(5000, dtype=int), np.linspace(0, 1, 5000))[0]
    static = np.max(np.abs(scara.gravity_torque(dense, ARM, "vertical")), axis=0)
    for scale in (0.999, 0.95, 0.5):
        with pytest.raises(InfeasibleLimitsError, match="holding the arm still"):
            time_path(path, ARM, timing="jerk", limits=Limits(qd_max=3.0, qdd_max=20.0, qddd_max=400.0,
                                                              tau_max=tuple(static * scale)))


@pytest.mark.parametrize("bad", [0.0, -400.0, math.nan, math.inf])
def test_a_bad_jerk_limit_is_refused_by_name(bad):
    with pytest.raises(ValueError, match="qddd_max"):
        Limits(qd_max=3.0, qdd_max=20.0, qddd_max=bad)


def test_the_jerk_timing_needs_a_jerk_limit():
    path = np.array([[0.25, 0.55], [0.42, 0.62]])
    with pytest.raises(ValueError, match="needs limits qddd_max"):
        time_path(path, ARM, timing="jerk", limits=Limits(qd_max=3.0, qdd_max=20.0))
