"""Path geometry and time scaling, apart and together: the hand path by arc length, the quintic
scaling, a joint-space path as the second implementation of the same protocol, and the import cost."""

import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import scara
from scara.geometry.polyline import distance_to_polyline, polyline_length
from scara.motion.path import HandPath, JointPath, PathGeometry, at_arc_length, joint_geometry, knots, locate
from scara.motion.scaling import QuinticScaling, TimeScaling, quintic, quintic_durations
from scara.motion.trajectory import Trajectory, time_path

SQUARES = scara.load_scenario("squares")
ARM = SQUARES.arm
PATH = np.array([SQUARES.start, [0.34841, 0.7], [0.366255, 0.45], [0.54671, 0.3], SQUARES.goal])


def test_the_implementations_satisfy_the_protocols():
    hp, jp = HandPath.through(PATH), JointPath.through(scara.inverse_kinematics(PATH, ARM), "box")
    for path in (hp, jp):
        assert isinstance(path, PathGeometry)
        assert isinstance(QuinticScaling.for_path(path, 1.0, 1.0), TimeScaling)
    assert not isinstance(PATH, PathGeometry)  # an array of points is not a path geometry (time_path makes one)
    assert (hp.unit, jp.unit) == ("m", "rad")


def test_each_path_says_where_the_hand_is_and_how_long_its_path_is():
    """The same waypoints joined straight in the map and in joint space: the hand passes them both ways; the hand
    path's length is its polyline's, the joint path's the trace of the hand samples it is given."""
    hp, jp = HandPath.through(PATH), JointPath.through(scara.inverse_kinematics(PATH, ARM), "box")
    np.testing.assert_array_equal(hp.hand_vertices(ARM), PATH)
    np.testing.assert_allclose(jp.hand_vertices(ARM), PATH, atol=1e-12)
    u = np.linspace(0.0, 1.0, 201)
    i = np.repeat(np.arange(len(jp.lengths)), len(u))
    trace = scara.forward_kinematics(jp.piece(i, np.tile(u, len(jp.lengths)))[0], ARM)
    assert hp.hand_length_m(trace) == polyline_length(PATH)  # the samples do not matter: the hand is on the polyline
    assert jp.hand_length_m(trace) == pytest.approx(np.sum(np.hypot(*np.diff(trace, axis=0).T)), rel=1e-14)
    assert jp.hand_length_m(trace) > 1.001 * polyline_length(PATH)  # the hand leaves the chords


def test_each_path_is_timed_within_its_own_limits():
    """Quintic knot times against the closed form: an edge of the hand path takes
    ``max(1.875 L / v, sqrt(10 / sqrt(3) L / a))``, an edge of the joint path the largest such time over the joints."""
    hp, jp = HandPath.through(PATH), JointPath.through(scara.inverse_kinematics(PATH, ARM), "box")
    lim = hp.quintic_limits(v_max_mps=0.3, a_max_mps2=2.0, qd_max_radps=None, qdd_max_radps2="unused")
    assert lim == {"v_max_mps": 0.3, "a_max_mps2": 2.0}
    lengths = np.hypot(*np.diff(PATH, axis=0).T)
    edge = np.maximum(1.875 * lengths / 0.3, np.sqrt(10 / np.sqrt(3) * lengths / 2.0))
    np.testing.assert_allclose(np.diff(hp.quintic_knot_times(lim)), edge, rtol=1e-14)
    lim = jp.quintic_limits(qd_max_radps=(1.0, 0.5), qdd_max_radps2=4.0, v_max_mps=None, a_max_mps2=None)
    dq = np.abs(np.diff(jp.vertices, axis=0))
    edge = np.max(np.maximum(1.875 * dq / [1.0, 0.5], np.sqrt(10 / np.sqrt(3) * dq / 4.0)), axis=1)
    times = jp.quintic_knot_times(lim, duration_s=2.0)
    np.testing.assert_allclose(np.diff(times), edge * 2.0 / edge.sum(), rtol=1e-13)
    assert times[-1] == 2.0
    # Peak joint speed and acceleration of a quintic edge: each within its limit, one of the four reached.
    _, s1, s2 = quintic(np.linspace(0.0, 1.0, 20001))
    t_edge = np.diff(jp.quintic_knot_times(lim))
    ratios = np.concatenate([dq * np.max(s1) / t_edge[:, None] / [1.0, 0.5],
                             dq * np.max(np.abs(s2)) / t_edge[:, None] ** 2 / 4.0], axis=1)
    assert np.all(ratios <= 1 + 1e-9) and np.allclose(np.max(ratios, axis=1), 1.0, rtol=1e-6)
    with pytest.raises(ValueError, match="v_max_mps must be a positive number"):
        hp.quintic_limits(v_max_mps=0.0, a_max_mps2=1.0)
    with pytest.raises(ValueError, match="qdd_max_radps2 must be one positive finite number"):
        jp.quintic_limits(qd_max_radps=1.0, qdd_max_radps2=(1.0, -1.0))


def test_a_hand_path_must_be_in_reach_and_a_joint_path_need_not():
    outside = np.add(ARM.base_xy_m, [[0.3, 0.0], [ARM.r_max_m + 0.01, 0.0]])  # the end beyond the reach
    with pytest.raises(scara.UnreachableError, match="out of reach"):
        HandPath.through(outside).check_arm(ARM)
    with pytest.raises(scara.UnreachableError, match="passes within"):
        HandPath.through([np.add(ARM.base_xy_m, [0.0, 0.2]), np.add(ARM.base_xy_m, [0.0, -0.2])]).check_arm(ARM)
    JointPath.through([[3.0, 3.1], [-3.0, -3.1]], "torus").check_arm(ARM)  # every configuration is a pose


def test_hand_path_by_arc_length():
    hp = HandPath.through(np.vstack([PATH[:2], PATH[1:2], PATH[2:]]))  # a repeated point is dropped
    assert np.array_equal(hp.vertices, PATH)
    s_k = hp.knots_s
    assert s_k[0] == 0 and s_k[-1] == pytest.approx(polyline_length(PATH), abs=1e-15) and hp.length_m == polyline_length(PATH)
    x, dx, ddx = hp.at(s_k)
    np.testing.assert_allclose(x, PATH, atol=1e-15)
    np.testing.assert_allclose(np.hypot(*dx.T), 1.0)  # unit speed in arc length
    assert not np.any(ddx)
    # Inside the pieces: x(s) against finite differences and the distance to the polyline.
    s = np.linspace(0, s_k[-1], 2001)
    s = s[np.min(np.abs(s[:, None] - s_k[None, :]), axis=1) > 1e-6]
    h = 1e-7
    np.testing.assert_allclose((hp.at(s + h)[0] - hp.at(s - h)[0]) / (2 * h), hp.at(s)[1], atol=1e-7)
    assert np.max(distance_to_polyline(hp.at(s)[0], PATH)) < 1e-15
    # A corner belongs to the piece that starts there; the path has a kink there (two one-sided directions).
    i, u = locate(hp, s_k[1])
    assert i == 1 and u == 0
    assert not np.allclose(hp.at(s_k[1] - 1e-9)[1], hp.at(s_k[1])[1], atol=1e-3)


def test_quintic_scaling_is_rest_to_rest_and_its_rates_are_derivatives():
    times = quintic_durations([0.1, 0.3, 0.02], 0.25, 1.0)
    sc = QuinticScaling(times)
    i, u, ud, udd = sc.at(times)
    assert i.tolist() == [0, 1, 2, 2] and u.tolist() == [0, 0, 0, 1] and not np.any(ud) and not np.any(udd)
    t = np.linspace(0, sc.duration_s, 40001)
    i, u, ud, udd = sc.at(t)
    h = t[1] - t[0]
    same = (i[2:] == i[:-2]) & (i[1:-1] == i[2:])
    s_total = np.concatenate([[0.0], np.cumsum([0.1, 0.3, 0.02])])[i] + u * np.array([0.1, 0.3, 0.02])[i]
    np.testing.assert_allclose(((u[2:] - u[:-2]) / (2 * h))[same], ud[1:-1][same], atol=1e-5 * np.max(ud))
    np.testing.assert_allclose(((ud[2:] - ud[:-2]) / (2 * h))[same], udd[1:-1][same], atol=1e-4 * np.max(np.abs(udd)))
    assert np.all(np.diff(s_total) >= 0)  # the path coordinate never goes back
    with pytest.raises(ValueError, match="knot_times_s"):
        QuinticScaling(np.array([0.0, 1.0, 1.0]))


def test_arc_length_of_the_trajectory_is_the_hand_speed():
    traj = time_path(PATH, ARM)
    t = np.linspace(0, traj.duration_s, 3001)
    s, sd, sdd = traj.arc_length(t)
    _, xd, xdd = traj.hand(t)
    np.testing.assert_allclose(np.abs(sd), np.hypot(*xd.T), atol=1e-14)
    np.testing.assert_allclose(traj.arc_length(traj.times_s)[0], knots(traj.path), atol=1e-15)
    x_s = traj.path.at(s)[0]
    np.testing.assert_allclose(x_s, traj.hand(t)[0], atol=1e-12)  # x(s(t)) is the hand at t
    assert np.all(sd >= 0) and np.max(sd) <= 0.25 + 1e-12 and np.max(np.abs(sdd)) <= 1.0 + 1e-9


def test_joint_geometry_matches_finite_differences_of_inverse_kinematics():
    hp = HandPath.through(PATH)
    u = np.linspace(0.05, 0.95, 19)
    h = 1e-5
    for i in range(len(hp.lengths)):
        piece = np.full(u.shape, i)
        q, q_u, q_uu = joint_geometry(hp, ARM, "down", piece, u)
        ik = lambda uu: scara.inverse_kinematics(hp.piece(piece, uu)[0], ARM)  # noqa: E731  (in (-pi, pi])
        wrap = lambda a: np.angle(np.exp(1j * a))  # noqa: E731  (q1 is unwrapped along u, IK's is not)
        np.testing.assert_allclose(wrap(q - ik(u)), 0.0, atol=1e-15)
        np.testing.assert_allclose(wrap(ik(u + h) - ik(u - h)) / (2 * h), q_u, rtol=1e-7, atol=1e-9)
        np.testing.assert_allclose(wrap(ik(u + h) - ik(u)) / h**2 - wrap(ik(u) - ik(u - h)) / h**2, q_uu, rtol=1e-4,
                                   atol=1e-4)


def test_joint_geometry_of_a_joint_path_is_its_straight_edge():
    jp = JointPath.through([[0.2, 0.5], [1.4, -0.3], [1.0, 2.0]], "box")
    u = np.linspace(0.0, 1.0, 11)
    for i, (a, b) in enumerate(zip(jp.vertices[:-1], jp.vertices[1:])):
        q, q_u, q_uu = joint_geometry(jp, ARM, "up", np.full(u.shape, i), u)
        np.testing.assert_allclose(q, a + u[:, None] * (b - a), atol=1e-15)
        np.testing.assert_array_equal(q_u, np.broadcast_to(b - a, q_u.shape))
        assert not np.any(q_uu)


def test_torus_joint_path_turns_the_short_way():
    box = JointPath.through([[3.0, 1.0], [-3.0, 1.0]], "box")
    torus = JointPath.through([[3.0, 1.0], [-3.0, 1.0]], "torus")
    assert box.lengths[0] == pytest.approx(6.0) and torus.lengths[0] == pytest.approx(2 * np.pi - 6.0)
    np.testing.assert_allclose(torus.vertices[-1], [2 * np.pi - 3.0, 1.0])  # -3 rad, lifted past pi
    with pytest.raises(ValueError, match="topology"):
        JointPath.through([[0, 0], [1, 1]], "sphere")


@pytest.fixture(scope="module")
def joint_move():
    """The squares path's waypoints joined straight in joint space (not what time_path does)."""
    jp = JointPath.through(scara.inverse_kinematics(PATH, ARM), "box")
    return Trajectory(jp, QuinticScaling.for_path(jp, 1.0, 2.0), ARM, gravity="horizontal")


def test_joint_path_hand_is_forward_kinematics_with_consistent_rates(joint_move):
    traj = joint_move
    t = np.linspace(0, traj.duration_s, 20001)
    x, xd, xdd = traj.hand(t)
    q, qd, qdd = traj.joints(t)
    np.testing.assert_allclose(x, scara.forward_kinematics(q, ARM), atol=1e-15)
    h = t[1] - t[0]
    assert np.max(np.abs((x[2:] - x[:-2]) / (2 * h) - xd[1:-1])) < 1e-4 * np.max(np.abs(xd))
    assert np.max(np.abs((x[2:] - 2 * x[1:-1] + x[:-2]) / h**2 - xdd[1:-1])) < 2e-3 * np.max(np.abs(xdd))
    np.testing.assert_allclose(traj.waypoints, PATH, atol=1e-12)  # the hand passes the waypoints, at rest
    assert np.max(np.abs(traj.joints(traj.times_s)[1])) == 0.0


def test_joint_path_leaves_the_checked_edges_and_the_hand_path_does_not(joint_move):
    """The README's reason for timing the hand: straight joint motion bends the hand off the edges."""
    rep_joint = scara.motion.report(joint_move, joint_move.table(), SQUARES)
    hand = time_path(PATH, ARM, gravity="horizontal")
    rep_hand = scara.motion.report(hand, hand.table(), SQUARES)
    assert rep_hand.hand_chord_deviation_m < 1e-9 < 1e-3 < rep_joint.hand_chord_deviation_m


def test_joint_path_torques_reproduce_the_motion(joint_move):
    traj = joint_move

    def rhs(t, x):
        tau = traj.torques(np.array([t]))[0]
        return np.concatenate([x[2:], scara.forward_dynamics(x[:2], x[2:], tau, ARM, gravity="horizontal")])

    ts = np.linspace(0.0, traj.duration_s, 300)
    q0, qd0, _ = traj.joints(np.array([0.0]))
    sol = solve_ivp(rhs, (0.0, traj.duration_s), np.concatenate([q0[0], qd0[0]]), method="DOP853", rtol=1e-11,
                    atol=1e-11, t_eval=ts)
    assert sol.success and np.max(np.abs(sol.y[:2].T - traj.joints(ts)[0])) < 1e-7


def test_trajectory_checks_its_parts():
    hp = HandPath.through(PATH)
    with pytest.raises(ValueError, match="3 knot times for a path of 5 vertices"):
        Trajectory(hp, QuinticScaling(np.array([0.0, 1.0, 2.0])), ARM)
    with pytest.raises(ValueError, match="elbow"):
        Trajectory(hp, QuinticScaling.for_path(hp, 1.0, 1.0), ARM, elbow="sideways")
    with pytest.raises(ValueError, match="path must be a scara.motion.PathGeometry"):
        Trajectory(PATH, QuinticScaling.for_path(hp, 1.0, 1.0), ARM)


def test_at_arc_length_on_a_joint_path():
    jp = JointPath.through([[0.0, 0.5], [0.3, 0.9], [0.3, 1.2]], "box")
    q, dq, ddq = at_arc_length(jp, [0.25, 0.5, 0.6])
    np.testing.assert_allclose(q, [[0.15, 0.7], [0.3, 0.9], [0.3, 1.0]], atol=1e-15)
    np.testing.assert_allclose(dq, [[0.6, 0.8], [0.0, 1.0], [0.0, 1.0]], atol=1e-15)
    assert not np.any(ddq)


def test_import_scara_does_not_import_pandas():
    code = "import scara, scara.motion, sys; assert 'pandas' not in sys.modules, 'pandas imported'"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
