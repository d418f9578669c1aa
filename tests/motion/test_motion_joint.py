"""Joint-space motion and the links inside obstacles.

* ``time_path`` of a ``JointPath``: the joint limits hold and one is reached
  on every edge, the arm is on the straight joint-space edges (the short way
  on the torus, across q1 = +-pi and q2 = +-pi), the torques reproduce the
  motion under the forward dynamics (the approach of
  ``tests/motion/test_trajectory.py``), and bad input is refused by name.
* ``link_intrusion`` / ``link_contacts``: against shapely (GEOS) per sample on
  the papers' hand-space plans, against a closed-form sweep of one link
  through a disc, and a motion clear of every obstacle.
"""

import dataclasses
import math

import numpy as np
import pytest
import shapely
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import scara
from scara.geometry.links import link_points, segments_clearance
from scara.geometry.obstacles import Circle, Polygon
from scara.motion import JOINT_ACCEL_MAX_RADPS2, JOINT_SPEED_MAX_RADPS, HandPath, JointPath, check_limits
from scara.motion.link_intrusion import inside_intervals, link_contacts, link_intrusion, merged_length
from scara.motion.path import wrap_angle
from scara.motion.scaling import quintic
from scara.motion.trajectory import COLUMNS, time_path
from shapely_oracle import shapely_bracket

CIRCLES = scara.load_scenario("circles")
SQUARES = scara.load_scenario("squares")
ARM = CIRCLES.arm

#: Configurations [rad] whose torus edges cross q1 = +-pi (edge 0) and q2 = +-pi (edge 2, the folded arm);
#: edge 4 is short (acceleration-limited), the others long enough to be speed-limited on some joint.
Q = np.array([[2.6, 0.8], [-2.9, 1.4], [-2.2, 2.9], [-2.5, -2.9], [-1.0, -1.0], [-0.95, -1.04]])

LIMITS = [(JOINT_SPEED_MAX_RADPS, JOINT_ACCEL_MAX_RADPS2), ((1.2, 2.0), (4.0, 9.0))]


def pair(x):
    return np.broadcast_to(np.asarray(x, dtype=float), (2,))


def piece_of(traj, t):
    return np.clip(np.searchsorted(traj.times_s, t, side="right") - 1, 0, len(traj.times_s) - 2)


# --- time_path of a JointPath ----------------------------------------------------------------------------------


@pytest.mark.parametrize("qd_max, qdd_max", LIMITS, ids=["defaults", "pairs"])
def test_joint_limits_hold_and_one_is_reached_on_every_edge(qd_max, qdd_max):
    kw = {} if qd_max is JOINT_SPEED_MAX_RADPS else {"qd_max_radps": qd_max, "qdd_max_radps2": qdd_max}
    traj = time_path(JointPath.through(Q, "torus"), ARM, **kw)
    t = traj.sample_times(10_000.0)  # 10 kHz
    _, qd, qdd = traj.joints(t)
    qd_lim, qdd_lim = pair(qd_max), pair(qdd_max)
    assert np.all(np.max(np.abs(qd), axis=0) <= qd_lim * (1 + 1e-3))
    assert np.all(np.max(np.abs(qdd), axis=0) <= qdd_lim * (1 + 1e-3))
    piece = piece_of(traj, t)
    kinds = set()
    for i in range(len(traj.times_s) - 1):
        on = piece == i
        ratios = np.concatenate([np.max(np.abs(qd[on]), axis=0) / qd_lim, np.max(np.abs(qdd[on]), axis=0) / qdd_lim])
        assert np.max(ratios) >= 0.99, (i, ratios)
        kinds.add(int(np.argmax(ratios)) // 2)  # 0: a speed limit is the one reached, 1: an acceleration limit
    assert kinds == {0, 1}  # both kinds of edge occur, so both halves of the rule are tested


def test_duration_scales_every_edge_by_one_factor():
    natural = time_path(JointPath.through(Q, "torus"), ARM)
    slow = time_path(JointPath.through(Q, "torus"), ARM, duration_s=2.5 * natural.duration_s)
    np.testing.assert_allclose(np.diff(slow.times_s) / np.diff(natural.times_s), 2.5, rtol=1e-12)
    assert slow.duration_s == 2.5 * natural.duration_s


def test_the_arm_is_on_the_straight_joint_space_edges_the_short_way():
    traj = time_path(JointPath.through(Q, "torus"), ARM)
    q_knots = traj.joints(traj.times_s)[0]
    np.testing.assert_allclose(wrap_angle(q_knots - Q), 0.0, atol=1e-12)  # the vertices, modulo 2 pi
    short = wrap_angle(np.diff(Q, axis=0))
    assert np.all(np.abs(short) <= np.pi)
    t = traj.sample_times(2000.0)
    q = traj.joints(t)[0]
    piece = piece_of(traj, t)
    rel = q - q_knots[piece]
    d = short[piece]
    lam = np.einsum("ij,ij->i", rel, d) / np.einsum("ij,ij->i", d, d)
    assert np.max(np.abs(rel - lam[:, None] * d)) < 1e-12  # on the chord of its edge
    assert np.min(lam) > -1e-12 and np.max(lam) < 1 + 1e-12
    for i in range(len(Q) - 1):
        assert np.all(np.diff(lam[piece == i]) >= -1e-12)  # forwards only
    # Edge 0 crosses q1 = pi by 0.78 rad instead of turning 5.5 rad back through 0; edge 2 crosses q2 = pi.
    on0, on2 = piece == 0, piece == 2
    assert np.ptp(q[on0, 0]) == pytest.approx(abs(short[0, 0]), abs=1e-6) and np.max(q[on0, 0]) > np.pi
    assert np.max(q[on2, 1]) > np.pi
    box = time_path(JointPath.through(Q, "box"), ARM)
    q_box = box.joints(box.sample_times(2000.0))[0]
    assert np.min(q_box[:, 0]) < 0 < np.max(q_box[:, 0]) < np.pi  # the long way, through q1 = 0


@pytest.mark.parametrize("gravity", ["vertical", "horizontal"])
def test_table_has_the_columns_the_hand_by_forward_kinematics_and_check_limits_reads_it(gravity):
    traj = time_path(JointPath.through(Q, "torus"), ARM, gravity=gravity)
    tab = traj.table()
    assert list(tab.columns) == COLUMNS and np.all(np.isfinite(tab.to_numpy()))
    q = tab[["q1", "q2"]].to_numpy()
    np.testing.assert_allclose(tab[["x", "y"]].to_numpy(), link_points(q, ARM)[2], atol=1e-15)
    tau = scara.inverse_dynamics(q, tab[["q1d", "q2d"]].to_numpy(), tab[["q1dd", "q2dd"]].to_numpy(), ARM, gravity)
    np.testing.assert_array_equal(tab[["tau1", "tau2"]].to_numpy(), tau)
    assert check_limits(tab, qd_max=1.001 * JOINT_SPEED_MAX_RADPS, qdd_max=1.001 * JOINT_ACCEL_MAX_RADPS2) == []
    over = check_limits(tab, qd_max=0.9 * JOINT_SPEED_MAX_RADPS)
    assert over and all(v.quantity == "qd" for v in over)
    for col in ("q1d", "q2d", "q1dd", "q2dd"):
        assert abs(tab[col].iloc[0]) < 1e-12 and abs(tab[col].iloc[-1]) < 1e-12  # rest at both ends


def _integrate(traj, gravity, t0, t1, ts):
    """Forward dynamics under the trajectory's torques from its state at ``t0`` (as tests/motion/test_trajectory.py)."""

    def rhs(t, x):
        tau = traj.torques(np.array([t]))[0]
        return np.concatenate([x[2:], scara.forward_dynamics(x[:2], x[2:], tau, traj.arm, gravity=gravity)])

    q0, qd0, _ = traj.joints(np.array([t0]))
    sol = solve_ivp(rhs, (t0, t1), np.concatenate([q0[0], qd0[0]]), method="DOP853", rtol=1e-11, atol=1e-11,
                    t_eval=ts)
    assert sol.success
    return float(np.max(np.abs(wrap_angle(sol.y[:2].T - traj.joints(ts)[0]))))


def test_forward_dynamics_under_the_torques_reproduces_the_motion_vertical():
    """The vertical arm is an unstable double pendulum: per edge, from the planned state at rest at each corner."""
    traj = time_path(JointPath.through(Q, "torus"), ARM, gravity="vertical")
    worst = max(_integrate(traj, "vertical", t0, t1, np.linspace(t0, t1, 40))
                for t0, t1 in zip(traj.times_s[:-1], traj.times_s[1:]))
    assert worst < 1e-6


def test_forward_dynamics_under_the_torques_reproduces_the_motion_horizontal():
    traj = time_path(JointPath.through(Q, "torus"), ARM, gravity="horizontal")
    assert _integrate(traj, "horizontal", 0.0, traj.duration_s, np.linspace(0.0, traj.duration_s, 300)) < 1e-7


def test_a_hand_path_object_and_its_points_give_the_same_motion():
    path = np.array([SQUARES.start, [0.34841, 0.7], [0.366255, 0.45], [0.54671, 0.3], SQUARES.goal])
    a, b = time_path(path, SQUARES.arm), time_path(HandPath.through(path), SQUARES.arm)
    np.testing.assert_array_equal(a.table().to_numpy(), b.table().to_numpy())
    with pytest.raises(scara.UnreachableError, match=r"out of reach"):  # a HandPath is checked for reach too
        time_path(HandPath.through([[0.3, 0.4], [0.9, 0.4]]), ARM)


def test_the_limits_of_the_other_kind_of_path_are_not_used():
    """As documented: the hand limits do not time a joint path, nor the joint limits a hand path."""
    joint = time_path(JointPath.through(Q, "torus"), ARM)
    np.testing.assert_array_equal(time_path(JointPath.through(Q, "torus"), ARM, v_max_mps=1e-3, a_max_mps2=-1.0).times_s,
                                  joint.times_s)
    path = np.array([CIRCLES.start, [0.0, 0.6]])
    hand = time_path(path, ARM)
    np.testing.assert_array_equal(time_path(path, ARM, qd_max_radps=1e-3, qdd_max_radps2=None).times_s, hand.times_s)


@pytest.mark.parametrize("kwargs, match", [
    ({"qd_max_radps": 0.0}, r"qd_max_radps must be one positive"),
    ({"qd_max_radps": -1.0}, r"qd_max_radps must be one positive"),
    ({"qd_max_radps": math.nan}, r"qd_max_radps must be one positive"),
    ({"qd_max_radps": None}, r"qd_max_radps must be one positive"),
    ({"qd_max_radps": True}, r"qd_max_radps must be one positive"),
    ({"qd_max_radps": (1, 2, 3)}, r"qd_max_radps must be one positive"),
    ({"qdd_max_radps2": math.inf}, r"qdd_max_radps2 must be one positive"),
    ({"qdd_max_radps2": "fast"}, r"qdd_max_radps2 must be one positive"),
    ({"duration_s": 0}, r"duration_s must be a positive number"),
    ({"elbow": "sideways"}, r"elbow must be"),
    ({"timing": "topp"}, r"timing must be one of"),
])
def test_bad_joint_space_input_is_refused_by_name(kwargs, match):
    with pytest.raises(ValueError, match=match):
        time_path(JointPath.through(Q, "torus"), ARM, **kwargs)


@pytest.mark.parametrize("path, topology, match", [
    (np.array([[0.0, 1.0], [np.nan, 1.0]]), "box", r"configurations contains non-finite points: row 1"),
    (np.array([[0.0, 1.0], [0.5, np.inf], [1.0, 1.0]]), "box", r"configurations contains non-finite points: row 1"),
    (np.zeros((3, 3)), "box", r"configurations must have shape \(m, 2\)"),
    (np.zeros((0, 2)), "box", r"configurations needs at least one point"),
    ([[0.0, 1.0], [0.5]], "box", r"configurations must be an array of shape \(m, 2\) of numbers \[rad\]"),
    (Q, None, r"topology must be given for a joint-space path"),
    (Q, "sphere", r"topology must be 'box' or 'torus'"),
])
def test_bad_configurations_are_refused_by_name(path, topology, match):
    with pytest.raises(ValueError, match=match):
        JointPath.through(path, topology)


def test_a_joint_path_of_zero_length_is_at_rest():
    still = JointPath.through([[0.3, 0.2], [0.3, 0.2]], "box")
    with pytest.raises(ValueError, match=r"duration_s=1.0 cannot be met"):
        time_path(still, ARM, duration_s=1.0)
    rest = time_path(still, ARM)
    assert rest.duration_s == 0.0
    np.testing.assert_array_equal(rest.joints(np.array([0.0, 1.0]))[0], [[0.3, 0.2], [0.3, 0.2]])


# --- link intrusion: the oracle ----------------------------------------------------------------------------------


def _oracle(contacts, scenario, rows, radius_m=0.0):
    """Per sample in ``rows`` and link: (inside length, meets interior) under the inner and outer union."""
    base, elbow, hand = link_points(contacts.q_rad[rows], scenario.arm)
    inner, outer = shapely_bracket(scenario.obstacles, radius_m)
    out = {}
    for j, (a, b) in enumerate([(base, elbow), (elbow, hand)]):
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        # The interiors meet (for a capsule: its axis meets the interior of the obstacles dilated by its radius).
        meet_in = shapely.relate_pattern(lines, inner, "T********")
        meet_out = shapely.relate_pattern(lines, outer, "T********")
        out[j] = (shapely.length(shapely.intersection(lines, inner)), shapely.length(shapely.intersection(lines, outer)),
                  meet_in, meet_out)
    return out


@pytest.fixture(scope="module", params=["down", "up"])
def circles_motion(request):
    r = scara.plan(CIRCLES, 1000, seed=0)
    assert r.found
    return time_path(r.path, ARM, elbow=request.param)


def test_link_intrusion_matches_shapely_on_the_circles_plan(circles_motion):
    contacts = link_contacts(circles_motion, CIRCLES)
    n = len(contacts.t_s)
    assert n == len(circles_motion.sample_times(1000.0))
    rows = np.arange(n)
    oracle = _oracle(contacts, CIRCLES, rows)
    ambiguous = np.zeros(n, dtype=bool)
    for j in range(2):
        len_in, len_out, meet_in, meet_out = oracle[j]
        mine = contacts.inside_length_m[:, j]
        assert np.all(len_in <= mine + 1e-12) and np.all(mine <= len_out + 1e-12)
        assert np.median(len_out - len_in) < 1e-5  # the bracket is tight, so the check has teeth
        met = np.any(contacts.meets[:, j], axis=1)
        assert np.all(met[meet_in]) and not np.any(met[~meet_out])
        ambiguous |= meet_in != meet_out
        # Penetration: the disc's radius less GEOS's distance from its centre to the link, for the deeper disc.
        a, b = link_points(contacts.q_rad, ARM)[j:j + 2]
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        pen = np.max([ob.radius - shapely.distance(shapely.Point(ob.center), lines) for ob in CIRCLES.obstacles],
                     axis=0)
        np.testing.assert_allclose(contacts.penetration_m[:, j], np.maximum(pen, 0.0), atol=1e-12)
    # The time fraction against the oracle's, sample by sample with the same weights.
    w = contacts.weights_s()
    oracle_inside = oracle[0][2] | oracle[1][2]
    summary = contacts.summary(1000.0)
    assert abs(summary.fraction_of_time - np.sum(w[oracle_inside]) / np.sum(w)) <= np.sum(w[ambiguous]) / np.sum(w)
    assert 0.3 < summary.fraction_of_time < 0.7 and summary.obstacles_met == (0, 1)
    assert summary.max_inside_length_m == pytest.approx(np.max(oracle[0][0] + oracle[1][0]), abs=1e-4)
    assert summary.max_penetration_m == pytest.approx(0.2, abs=1e-4)  # a link passes (nearly) through a centre
    # The inside parts: their lengths add up per sample and link, and each lies inside the obstacles.
    lengths = np.hypot(*(contacts.part_end_m - contacts.part_start_m).T)
    total = np.zeros((n, 2))
    np.add.at(total, (contacts.part_sample, contacts.part_link - 1), lengths)
    np.testing.assert_allclose(total, contacts.inside_length_m, atol=1e-12)
    _, outer = shapely_bracket(CIRCLES.obstacles)
    parts = shapely.linestrings(np.stack([contacts.part_start_m, contacts.part_end_m], axis=1))
    assert np.all(shapely.covered_by(parts, outer))


def test_link_intrusion_matches_shapely_exactly_on_the_squares_plan():
    r = scara.plan(SQUARES, 1000, seed=0)
    for elbow in ("down", "up"):
        traj = time_path(r.path, SQUARES.arm, elbow=elbow)
        contacts = link_contacts(traj, SQUARES)
        n = len(contacts.t_s)
        oracle = _oracle(contacts, SQUARES, np.arange(n))
        for j in range(2):
            len_in, _, meet_in, _ = oracle[j]  # polygons: inner and outer are the same, exact
            np.testing.assert_allclose(contacts.inside_length_m[:, j], len_in, atol=1e-12)
            assert np.array_equal(np.any(contacts.meets[:, j], axis=1), meet_in)
        # Penetration against the depth of 1001 points along each link, every 100th sample: a lower bound within
        # half the spacing (the depth is 1-Lipschitz).
        rows = np.arange(0, n, 100)
        u = np.linspace(0.0, 1.0, 1001)
        ends = link_points(contacts.q_rad[rows], SQUARES.arm)
        for j, length in enumerate((SQUARES.arm.l1_m, SQUARES.arm.l2_m)):
            a, b = ends[j], ends[j + 1]
            pts = a[:, None, :] + u[None, :, None] * (b - a)[:, None, :]
            depth = np.zeros(pts.shape[:2])
            for ob in SQUARES.obstacles:
                poly = shapely.Polygon(ob.as_polygon().array)
                p = shapely.points(pts)
                depth = np.maximum(depth, np.where(shapely.contains(poly, p), shapely.distance(p, poly.exterior), 0.0))
            sampled = depth.max(axis=1)
            mine = contacts.penetration_m[rows, j]
            assert np.all(sampled <= mine + 1e-12) and np.all(mine <= sampled + length / 1000 / 2 + 1e-12)
            assert np.count_nonzero(mine > 0.01) > 10  # deep intrusions occur, so the check has teeth


@pytest.mark.parametrize("scenario", [CIRCLES, SQUARES], ids=["circles", "squares"])
def test_capsules_of_a_radius_match_the_dilated_obstacles(scenario):
    r = scara.plan(scenario, 300, seed=2)
    traj = time_path(r.path, scenario.arm)
    thick = dataclasses.replace(scenario, link_radius_m=0.02)
    contacts = link_contacts(traj, thick, rate_hz=200.0)
    oracle = _oracle(contacts, thick, np.arange(len(contacts.t_s)), radius_m=0.02)
    thin = link_contacts(traj, scenario, rate_hz=200.0)
    for j in range(2):
        len_in, len_out, meet_in, meet_out = oracle[j]
        mine = contacts.inside_length_m[:, j]
        assert np.all(len_in <= mine + 1e-12) and np.all(mine <= len_out + 1e-12)
        met = np.any(contacts.meets[:, j], axis=1)
        assert np.all(met[meet_in]) and not np.any(met[~meet_out])
        assert np.all(mine >= thin.inside_length_m[:, j] - 1e-12)  # a thicker link is inside at least as much
    assert np.all(contacts.penetration_m >= 0) and np.all(
        (contacts.penetration_m - thin.penetration_m)[thin.penetration_m > 0] == pytest.approx(0.02, abs=1e-12))


def test_inside_intervals_of_a_non_convex_polygon_match_shapely():
    ell = Polygon(((0.0, 0.0), (0.4, 0.0), (0.4, 0.1), (0.1, 0.1), (0.1, 0.4), (0.0, 0.4)))
    assert not ell.is_convex
    rng = np.random.default_rng(3)
    a, b = rng.uniform(-0.1, 0.5, (4000, 2)), rng.uniform(-0.1, 0.5, (4000, 2))
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    shape = shapely.Polygon(ell.array)
    for radius in (0.0, 0.03):
        frac = merged_length(*inside_intervals(a, b, [ell], radius))
        mine = frac * np.hypot(*(b - a).T)
        inner = shape.buffer(radius, quad_segs=256) if radius else shape
        outer = shape.buffer(radius / math.cos(math.pi / 1024), quad_segs=256) if radius else shape
        len_in, len_out = shapely.length(shapely.intersection(lines, inner)), shapely.length(
            shapely.intersection(lines, outer))
        assert np.all(len_in <= mine + 1e-12) and np.all(mine <= len_out + 1e-12)
        assert np.count_nonzero(mine > 0.01) > 500  # many segments cross it


# --- link intrusion: closed-form cases ---------------------------------------------------------------------------


def test_a_link_swept_through_a_disc_is_inside_for_the_time_the_quintic_says():
    """Both links along one ray (q2 = pi) sweep a disc of radius 0.05 m centred 0.2 m from the base, at angle phi.

    The links meet its interior while |q1 - phi| < asin(r / D) (the tangent point, 0.194 m out, lies on both
    links: link 1 covers 0 to 0.35 m of the ray, the folded link 2 0.05 to 0.35 m); the instants follow from
    inverting the quintic. At q1 = phi each link holds a chord of 2 r and reaches r deep.
    """
    phi, dist, rad = 0.3, 0.2, 0.05
    centre = np.asarray(ARM.base_xy_m) + dist * np.array([np.cos(phi), np.sin(phi)])
    disc = dataclasses.replace(CIRCLES, obstacles=(Circle(tuple(centre), rad),))
    q_a, q_b = -0.4, 1.1
    traj = time_path(JointPath.through([[q_a, np.pi], [q_b, np.pi]], "box"), ARM)
    half = math.asin(rad / dist)
    tau = [brentq(lambda x, q=q: q_a + (q_b - q_a) * quintic(np.array(x))[0] - q, 0.0, 1.0, xtol=1e-15)
           for q in (phi - half, phi + half)]
    expected = (tau[1] - tau[0])
    res = link_intrusion(traj, disc)
    assert res.fraction_of_time == pytest.approx(expected, abs=1.5e-3 / traj.duration_s)
    assert res.fraction_of_time_per_link[0] == pytest.approx(expected, abs=1.5e-3 / traj.duration_s)
    assert res.first_inside_t_s == pytest.approx(tau[0] * traj.duration_s, abs=1.5e-3)
    assert res.last_inside_t_s == pytest.approx(tau[1] * traj.duration_s, abs=1.5e-3)
    assert res.max_inside_length_m == pytest.approx(4 * rad, rel=1e-4)  # both links: a diameter each
    # The depth r - D |sin(q1 - phi)| peaks sharply: a sample lands within 0.5 ms of the peak, where q1 moves at
    # most 1 rad/s, so within D * 5e-4 rad = 1e-4 m of it.
    assert res.max_penetration_m == pytest.approx(rad, abs=1e-4) and res.obstacles_met == (0,)
    t_mid = brentq(lambda x: q_a + (q_b - q_a) * quintic(np.array(x))[0] - phi, 0.0, 1.0) * traj.duration_s
    assert res.max_penetration_t_s == pytest.approx(t_mid, abs=2e-3)
    # The same from the table, at its own samples.
    tab = traj.table()
    from_table = link_intrusion(tab, disc)
    assert dataclasses.replace(from_table, rate_hz=1000.0) == res


def test_a_motion_clear_of_every_obstacle_reports_no_intrusion():
    """The hand on the far side of the base from the circles: both links stay at least 5 cm clear."""
    path = np.array([[-0.35, 0.62], [-0.42, 0.4], [-0.3, 0.15]])
    for elbow in ("down", "up"):
        traj = time_path(path, ARM, elbow=elbow)
        q = traj.joints(traj.sample_times(1000.0))[0]
        base, elbow_xy, hand = link_points(q, ARM)
        for a, b in ((base, elbow_xy), (elbow_xy, hand)):
            assert np.min(segments_clearance(a, b, CIRCLES.obstacles)[0]) > 0.05
        res = link_intrusion(traj, CIRCLES)
        assert res.fraction_of_time == 0.0 and res.time_inside_s == 0.0 and res.obstacles_met == ()
        assert res.max_inside_length_m == 0.0 and res.max_penetration_m == 0.0
        assert res.first_inside_t_s is None and res.max_inside_length_t_s is None and res.max_penetration_t_s is None
        assert len(link_contacts(traj, CIRCLES).part_sample) == 0
        assert set(res.as_dict()) >= {"fraction_of_time", "max_inside_length_m", "max_penetration_m"}


def test_link_intrusion_refuses_bad_input_by_name():
    traj = time_path(np.array([[-0.35, 0.62], [-0.3, 0.15]]), ARM)
    with pytest.raises(ValueError, match=r"rate_hz applies to a Trajectory"):
        link_intrusion(traj.table(), CIRCLES, rate_hz=500.0)
    with pytest.raises(ValueError, match=r"rate_hz must be a positive number"):
        link_intrusion(traj, CIRCLES, rate_hz=-1.0)
    with pytest.raises(ValueError, match=r"motion must be a scara.motion.Trajectory"):
        link_intrusion(np.zeros((3, 2)), CIRCLES)
    with pytest.raises(ValueError, match=r"motion.arm .* differs from scenario.arm"):
        link_intrusion(traj, SQUARES)
    with pytest.raises(ValueError, match=r"scenario must be a scara Scenario"):
        link_intrusion(traj, None)
    with pytest.raises(ValueError, match=r"scenario.link_radius_m must be a finite number >= 0"):
        link_intrusion(traj, dataclasses.replace(CIRCLES, link_radius_m=-0.01))
    with pytest.raises(ValueError, match=r"motion lacks the columns \['q1'"):
        link_intrusion(traj.table().drop(columns=["q1"]), CIRCLES)
