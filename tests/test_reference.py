"""The exact shortest-path reference (scara.reference): closed-form answers on
simple maps, the paper's two maps, freeness of every returned path, exact arc
tests against dense sampling, and a brute-force grid comparison on random maps."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.csgraph
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import scara
from scara.model.arm import is_reachable
from scara.geometry.segments import segments_free
from scara.geometry.obstacles import Circle, Polygon, Rectangle
from scara.planning.reference import (
    Arc,
    ReferencePath,
    Segment,
    arc_enters_polygon,
    arc_extent,
    arc_is_free,
    arc_max_distance,
    arc_min_distance,
    shortest_path,
)
from scara.world.scenario import Bounds, Scenario

#: Base far away and links long enough that reach never matters in [-1, 1]^2:
#: the box is 2 to 4.2 m from the base, the arm reaches 0.01 to 9.99 m.
FAR_ARM = dataclasses.replace(scara.PAPER_ARM, l1_m=5.0, l2_m=4.99, base_xy_m=(-3.0, 0.0))
BOX = Bounds(-1.0, 1.0, -1.0, 1.0)


def make(obstacles, start, goal, bounds=BOX, arm=FAR_ARM) -> Scenario:
    return Scenario("test", "test map", bounds, tuple(start), tuple(goal), arm, "test", tuple(obstacles))


def one_circle_length(d: float, r: float) -> float:
    """Shortest path around a disc of radius ``r`` between two points at
    distance ``d > r`` on opposite sides of its centre, on one line.

    Each tangent from an end point has length sqrt(d^2 - r^2) (right angle at
    the tangent point). Seen from the centre, the tangent point makes the
    angle alpha = arccos(r / d) with the direction of its end point, so the two
    tangent points on one side are pi - 2 alpha apart and the arc between
    them is r (pi - 2 alpha). Checks: d -> r gives pi r (half the circle);
    d -> infinity gives alpha -> pi/2, arc -> 0, length -> 2 d.
    """
    return 2.0 * math.sqrt(d * d - r * r) + r * (math.pi - 2.0 * math.acos(r / d))


def assert_valid_path(sc: Scenario, ref: ReferencePath, start=None, goal=None) -> None:
    """Found, joined, starting at start and ending at goal, and free everywhere."""
    start = np.asarray(sc.start if start is None else start, dtype=float)
    goal = np.asarray(sc.goal if goal is None else goal, dtype=float)
    assert ref.found and math.isfinite(ref.length_m) and ref.pieces
    assert all(isinstance(p, (Segment, Arc)) for p in ref.pieces)
    np.testing.assert_allclose(ref.pieces[0].start, start, rtol=0, atol=1e-12)
    np.testing.assert_allclose(ref.pieces[-1].end, goal, rtol=0, atol=1e-12)
    for prev, nxt in zip(ref.pieces[:-1], ref.pieces[1:]):
        np.testing.assert_allclose(prev.end, nxt.start, rtol=0, atol=1e-9)
    assert math.isclose(ref.length_m, math.fsum(p.length_m for p in ref.pieces), rel_tol=1e-12)

    wp = ref.waypoints()
    assert wp.shape == (len(ref.pieces) + 1, 2)
    np.testing.assert_allclose(wp[[0, -1]], [start, goal], rtol=0, atol=1e-12)

    pts = ref.points(step_m=1e-4)
    np.testing.assert_allclose(pts[[0, -1]], [start, goal], rtol=0, atol=1e-12)
    for w in wp:  # every joint is in the dense polyline exactly
        assert np.min(np.abs(pts - w).sum(axis=1)) == 0.0
    assert np.max(np.linalg.norm(np.diff(pts, axis=0), axis=1)) <= 1e-4 + 1e-12
    polyline = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    assert abs(polyline - ref.length_m) <= 1e-6

    assert not np.any(sc.in_collision(pts)), "a sampled point lies inside an obstacle"
    assert np.all(is_reachable(pts, sc.arm)), "a sampled point is out of reach"
    b, tol = sc.bounds, 1e-12
    assert np.all((pts >= [b.xmin - tol, b.ymin - tol]) & (pts <= [b.xmax + tol, b.ymax + tol]))
    segs = [p for p in ref.pieces if isinstance(p, Segment)]
    if segs:
        assert np.all(segments_free([s.p for s in segs], [s.q for s in segs], sc.obstacles, sc.arm))


# ---- simple maps with a closed-form answer (every path also checked free) ------------


@pytest.mark.parametrize("d, r", [(0.5, 0.2), (0.3, 0.29), (0.9, 0.05)])
def test_one_circle_symmetric(d, r):
    sc = make([Circle((0.0, 0.0), r)], (-d, 0.0), (d, 0.0))
    ref = shortest_path(sc)
    assert abs(ref.length_m - one_circle_length(d, r)) <= 1e-12
    assert [type(p) for p in ref.pieces] == [Segment, Arc, Segment]
    # Tangent points, at angle alpha = arccos(r/d) from their end point's direction:
    # x = -+ r cos(alpha) = -+ r^2/d and |y| = r sin(alpha) = r sqrt(1 - r^2/d^2).
    wp = ref.waypoints()
    x, y = r * r / d, r * math.sqrt(1 - (r / d) ** 2)
    np.testing.assert_allclose(np.abs(wp[1:3]), [[x, y], [x, y]], atol=1e-12)
    assert wp[1, 0] < 0 < wp[2, 0] and np.sign(wp[1, 1]) == np.sign(wp[2, 1])
    assert_valid_path(sc, ref)


def test_square_via_two_corners():
    """Square [-0.1, 0.1]^2; start (-0.5, 0.02), goal (0.4, -0.03).

    Over the top: |s - (-0.1, 0.1)| + 0.2 + |(0.1, 0.1) - g|
    = sqrt(0.16 + 0.0064) + 0.2 + sqrt(0.09 + 0.0169) = 0.93488...
    Under it: sqrt(0.16 + 0.0144) + 0.2 + sqrt(0.09 + 0.0049) = 0.92567..., shorter.
    Both corners are needed: s -> (0.1, -0.1) is at y = -0.06 at x = -0.1 (inside),
    (-0.1, -0.1) -> g is at y = -0.072 at x = 0.1 (inside).
    """
    sc = make([Rectangle((0.0, 0.0), (0.2, 0.2))], (-0.5, 0.02), (0.4, -0.03))
    ref = shortest_path(sc)
    top = math.sqrt(0.16 + 0.0064) + 0.2 + math.sqrt(0.09 + 0.0169)
    bottom = math.sqrt(0.16 + 0.0144) + 0.2 + math.sqrt(0.09 + 0.0049)
    assert bottom < top
    assert abs(ref.length_m - bottom) <= 1e-12
    np.testing.assert_allclose(ref.waypoints(), [[-0.5, 0.02], [-0.1, -0.1], [0.1, -0.1], [0.4, -0.03]], atol=1e-12)
    assert_valid_path(sc, ref)


def test_rotated_square_via_one_vertex():
    """A square of side 0.2 turned 45 degrees is a diamond with vertices at
    distance a = 0.1 sqrt(2) from its centre; from (-0.5, 0) to (0.5, 0) the
    path goes over the top vertex (0, a): length 2 sqrt(0.25 + a^2)."""
    sc = make([Rectangle((0.0, 0.0), (0.2, 0.2), 45.0)], (-0.5, 0.0), (0.5, 0.0))
    ref = shortest_path(sc)
    a = 0.1 * math.sqrt(2.0)
    assert abs(ref.length_m - 2.0 * math.sqrt(0.25 + a * a)) <= 1e-12
    np.testing.assert_allclose(np.abs(ref.waypoints()[1]), [0.0, a], atol=1e-12)
    assert_valid_path(sc, ref)


def test_corridor_through_the_gap():
    """Two walls across the whole box leave a gap x in [-0.1, 0.1], y in [-0.02, 0.03].

    Every path crosses the slab |x| <= 0.1 through the gap, so it enters at
    P = (-0.1, y1) and leaves at Q = (0.1, y2) with y1, y2 in [-0.02, 0.03],
    and is at least |s - P| + |P - Q| + |Q - g|. Minimised by brute force over
    P and Q below, the minimum is at the corners c1 = (-0.1, 0.03) (of the
    upper wall) and c2 = (0.1, -0.02) (of the lower wall), and the polyline
    s, c1, c2, g is free, so it is the shortest path.
    """
    upper = Rectangle((0.0, (0.03 + 1.5) / 2), (0.2, 1.47))  # y from 0.03 to 1.5, beyond the box
    lower = Rectangle((0.0, (-1.5 - 0.02) / 2), (0.2, 1.48))  # y from -1.5 to -0.02
    s, g = np.array([-0.5, 0.4]), np.array([0.5, -0.3])
    c1, c2 = np.array([-0.1, 0.03]), np.array([0.1, -0.02])
    expected = np.linalg.norm(c1 - s) + np.linalg.norm(c2 - c1) + np.linalg.norm(g - c2)

    y = np.linspace(-0.02, 0.03, 501)
    y1, y2 = np.meshgrid(y, y, indexing="ij")
    brute = np.hypot(-0.1 - s[0], y1 - s[1]) + np.hypot(0.2, y2 - y1) + np.hypot(g[0] - 0.1, g[1] - y2)
    i, j = np.unravel_index(np.argmin(brute), brute.shape)
    assert (y[i], y[j]) == (0.03, -0.02)
    assert abs(brute.min() - expected) <= 1e-12

    sc = make([upper, lower], s, g)
    ref = shortest_path(sc)
    assert abs(ref.length_m - expected) <= 1e-12
    np.testing.assert_allclose(ref.waypoints(), [s, c1, c2, g], atol=1e-12)
    assert_valid_path(sc, ref)


def test_no_obstacle_is_a_straight_line():
    sc = make([], (-0.7, 0.1), (0.6, 0.9))
    ref = shortest_path(sc)
    assert ref.length_m == pytest.approx(math.hypot(1.3, 0.8), abs=1e-15)
    assert ref.pieces == (Segment((-0.7, 0.1), (0.6, 0.9)),)
    assert_valid_path(sc, ref)


def test_inner_reach_disc_in_the_way():
    """Base at the origin, r_min = 0.5 - 0.3 = 0.2 m, r_max = 0.8 m; start and
    goal 0.5 m from the base on opposite sides: the path wraps the inner disc
    exactly like a circular obstacle (formula of :func:`one_circle_length`)."""
    arm = dataclasses.replace(scara.PAPER_ARM, l1_m=0.5, l2_m=0.3, base_xy_m=(0.0, 0.0))
    sc = make([], (-0.5, 0.0), (0.5, 0.0), arm=arm)
    ref = shortest_path(sc)
    assert abs(ref.length_m - one_circle_length(0.5, 0.2)) <= 1e-12
    arc = ref.pieces[1]
    assert isinstance(arc, Arc) and arc.center == (0.0, 0.0) and arc.radius == pytest.approx(0.2, abs=1e-15)
    assert_valid_path(sc, ref)


@pytest.mark.parametrize("a", [0.3, 0.1], ids=["apart", "overlapping"])
def test_two_circles_joined_by_an_outer_tangent(a):
    """Discs of radius r = 0.2 centred at (-a, 0) and (a, 0); start (-0.8, 0),
    goal (0.8, 0). The path goes over both: tangent from the start to the left
    disc (length sqrt(D^2 - r^2), D = 0.8 - a), arc from angle pi - alpha to
    pi/2 (alpha = arccos(r / D)), the outer common tangent y = r from (-a, r)
    to (a, r) (length 2 a), and the mirror image. With a = 0.1 the discs
    overlap like the paper's: the arc along one must not run on into the other.
    """
    r, d = 0.2, 0.8 - a
    sc = make([Circle((-a, 0.0), r), Circle((a, 0.0), r)], (-0.8, 0.0), (0.8, 0.0))
    ref = shortest_path(sc)
    expected = 2 * math.sqrt(d * d - r * r) + 2 * r * (math.pi / 2 - math.acos(r / d)) + 2 * a
    assert abs(ref.length_m - expected) <= 1e-12
    assert [type(p) for p in ref.pieces] == [Segment, Arc, Segment, Arc, Segment]
    np.testing.assert_allclose(np.abs(ref.waypoints()[2:4]), [[a, r], [a, r]], atol=1e-12)
    assert_valid_path(sc, ref)


def test_two_circles_crossed_by_an_inner_tangent():
    """Discs of radius r = 0.28 at (-0.3, 0) and (0.3, 0); start (-0.3, -0.5)
    right below the left one, goal (0.3, 0.5) right above the right one. The
    straight line is blocked (it passes 0.3 * 0.5 / sqrt(0.34) = 0.257 m from
    each centre). By the point symmetry about the origin the path threads
    between the discs along the inner common tangent through the origin, and
    each half is the shortest way from the start to the origin around the left
    disc: tangent sqrt(0.5^2 - r^2), arc r (pi/2 - arccos(r/0.5) - arccos(r/0.3))
    (positive here, so it does wrap), tangent sqrt(0.3^2 - r^2).
    """
    r = 0.28
    sc = make([Circle((-0.3, 0.0), r), Circle((0.3, 0.0), r)], (-0.3, -0.5), (0.3, 0.5))
    sweep = math.pi / 2 - math.acos(r / 0.5) - math.acos(r / 0.3)
    assert sweep > 0
    expected = 2 * (math.sqrt(0.25 - r * r) + r * sweep + math.sqrt(0.09 - r * r))
    ref = shortest_path(sc)
    assert abs(ref.length_m - expected) <= 1e-12
    assert [type(p) for p in ref.pieces] == [Segment, Arc, Segment, Arc, Segment]
    np.testing.assert_allclose(ref.waypoints()[2] + ref.waypoints()[3], [0.0, 0.0], atol=1e-12)  # symmetric about 0
    assert_valid_path(sc, ref)


#: r_min = 0.1 m about (0, 0.35): overlaps the disc A below and pokes out of the box top y = 0.4.
INNER_WALL_ARM = dataclasses.replace(scara.PAPER_ARM, l1_m=1.05, l2_m=0.95, base_xy_m=(0.0, 0.35))


@pytest.mark.parametrize("wall", ["rectangle", "circle", "inner reach disc"])
def test_arc_through_an_overlapping_obstacle_is_rejected(wall):
    """Disc A (centre 0, r = 0.3); start (-0.5, 0.1), goal (0.5, 0.1). The short
    way over A is closed by a second obstacle that overlaps A and leaves the
    box (a wall x in [-0.05, 0.05], y >= 0.2; a disc at (0, 0.6) of radius
    0.35 poking out of the box top y = 0.9; or the arm's inner unreachable
    disc, radius 0.1 at (0, 0.35), poking out of the box top y = 0.4), so
    arcs along A through it must be rejected. The path goes under A: tangent
    lengths sqrt(d^2 - r^2) with d^2 = 0.26; the tangent points are at angles
    pi - atan(0.2) + alpha and atan(0.2) - alpha + 2 pi (alpha = arccos(r / d)),
    so the arc sweeps pi + 2 atan(0.2) - 2 alpha.
    """
    disc_a, box = Circle((0.0, 0.0), 0.3), Bounds(-1.0, 1.0, -1.0, 0.9)
    if wall == "rectangle":
        sc = make([disc_a, Rectangle((0.0, 0.85), (0.1, 1.3))], (-0.5, 0.1), (0.5, 0.1), bounds=box)
    elif wall == "circle":
        sc = make([disc_a, Circle((0.0, 0.6), 0.35)], (-0.5, 0.1), (0.5, 0.1), bounds=box)
    else:
        box = dataclasses.replace(box, ymax=0.4)
        sc = make([disc_a], (-0.5, 0.1), (0.5, 0.1), bounds=box, arm=INNER_WALL_ARM)
    ref = shortest_path(sc)
    d, r = math.sqrt(0.26), 0.3
    alpha = math.acos(r / d)
    expected = 2 * math.sqrt(d * d - r * r) + r * (math.pi + 2 * math.atan(0.2) - 2 * alpha)
    assert abs(ref.length_m - expected) <= 1e-12
    assert np.all(ref.waypoints()[1:3, 1] < 0)
    assert_valid_path(sc, ref)


@pytest.mark.parametrize("goal_deg, turn", [(300.0, -1), (80.0, 1)])
def test_start_and_goal_on_a_circle_take_the_short_arc(goal_deg, turn):
    """Start at 10 deg and goal at 300 (or 80) deg on a disc's boundary
    (touching is free): the chord is blocked, and of the two arcs between them
    the shorter, 70 deg, clockwise (or counter-clockwise), is the path. With
    l1 = l2 there is no inner reach disc, so start and goal are the only nodes
    on the circle, joined by both arcs; sorted by angle, the long one comes
    first (or second), and it must lose either way."""
    r = 0.3
    on_circle = [(r * math.cos(math.radians(t)), r * math.sin(math.radians(t))) for t in (10.0, goal_deg)]
    arm = dataclasses.replace(FAR_ARM, l2_m=5.0)
    assert arm.r_min_m == 0.0
    sc = make([Circle((0.0, 0.0), r)], *on_circle, arm=arm)
    ref = shortest_path(sc)
    assert abs(ref.length_m - r * math.radians(70.0)) <= 1e-12
    assert len(ref.pieces) == 1 and ref.pieces[0].sweep_rad == pytest.approx(turn * math.radians(70.0), abs=1e-12)
    assert_valid_path(sc, ref)


def test_tangent_segments_count_as_free():
    """segments_free must accept the exact tangents of the paper's circle path
    (they touch the circle) and reject the same segments 1 um deeper in."""
    sc = scara.load_scenario("circles")
    ref = shortest_path(sc)
    segs = [p for p in ref.pieces if isinstance(p, Segment)]
    a, b = np.array([s.p for s in segs]), np.array([s.q for s in segs])
    assert np.all(segments_free(a, b, sc.obstacles, sc.arm))
    inward = np.array([0.3, 0.4]) - b[0]  # from the first tangent point towards the left circle's centre
    shift = 1e-6 * inward / np.linalg.norm(inward)
    assert not np.any(segments_free(a[:1] + shift, b[:1] + shift, sc.obstacles, sc.arm))


def test_touching_corners_let_the_path_through():
    """Two squares meeting only at the origin close everything else: obstacles
    are open, so the straight line through the touching corners is free."""
    sc = make([Rectangle((-1.0, 1.0), (2.0, 2.0)), Rectangle((1.0, -1.0), (2.0, 2.0))], (-0.1, -0.1), (0.1, 0.1))
    ref = shortest_path(sc)
    assert abs(ref.length_m - 0.2 * math.sqrt(2.0)) <= 1e-15
    assert_valid_path(sc, ref)


def _ring_around(c, half, t):
    """Four walls of thickness ``t`` around the square of half-side ``half`` centred at ``c``, overlapping at the corners."""
    (x, y), w = c, 2 * (half + t)
    return [
        Rectangle((x, y + half + t / 2), (w, t)),
        Rectangle((x, y - half - t / 2), (w, t)),
        Rectangle((x + half + t / 2, y), (t, w)),
        Rectangle((x - half - t / 2, y), (t, w)),
    ]


NEAR_ARM = dataclasses.replace(scara.PAPER_ARM, l1_m=0.5, l2_m=0.3, base_xy_m=(0.0, 0.0))  # reach [0.2, 0.8] m


@pytest.mark.parametrize(
    "sc",
    [
        make(_ring_around((0.5, 0.5), 0.15, 0.05), (-0.5, -0.5), (0.5, 0.5)),
        make([Rectangle((0.0, 0.0), (0.1, 3.0))], (-0.5, 0.0), (0.5, 0.0)),
        # The inner reach disc joins two walls into one barrier from box edge to box edge.
        make([Rectangle((0.8, 0.0), (1.4, 0.04)), Rectangle((-0.8, 0.0), (1.4, 0.04))], (0.0, 0.5), (0.0, -0.5), arm=NEAR_ARM),
        # Goal beyond the outer reach (0.9 m > 0.8 m), start inside the inner disc, start inside an obstacle.
        make([], (0.0, 0.5), (0.9, 0.0), arm=NEAR_ARM),
        make([], (0.1, 0.0), (0.5, 0.0), arm=NEAR_ARM),
        make([Circle((0.0, 0.0), 0.2)], (0.05, 0.0), (0.5, 0.0)),
        # Goal outside the box.
        make([], (0.0, 0.0), (1.5, 0.0)),
    ],
    ids=[
        "walled-off goal",
        "wall across",
        "walls + inner disc",
        "goal out of reach",
        "start in inner disc",
        "start in obstacle",
        "goal off the box",
    ],
)
def test_blocked_or_invalid_queries_are_not_found(sc):
    ref = shortest_path(sc)
    assert not ref.found and ref.length_m == math.inf and ref.pieces == ()
    assert ref.points().shape == (0, 2) and ref.waypoints().shape == (0, 2)


def test_without_the_walls_the_same_queries_are_found():
    """Control for the test above: the barrier, not the method, blocks the way."""
    ref = shortest_path(make([], (-0.5, -0.5), (0.5, 0.5)))
    assert ref.found and ref.length_m == pytest.approx(math.sqrt(2.0), abs=1e-15)
    sc = make([Rectangle((0.8, 0.0), (1.4, 0.04))], (0.0, 0.5), (0.0, -0.5), arm=NEAR_ARM)
    ref = shortest_path(sc)  # the left wall removed: around the inner disc's left side
    assert ref.found and ref.length_m == pytest.approx(one_circle_length(0.5, 0.2), abs=1e-12)
    assert_valid_path(sc, ref)


def test_start_and_goal_arguments_override_the_scenario():
    sc = make([Circle((0.0, 0.0), 0.2)], (-0.5, 0.0), (0.5, 0.0))
    ref = shortest_path(sc, start=(-0.5, 0.5), goal=(0.5, 0.5))
    assert ref.length_m == pytest.approx(1.0, abs=1e-15)
    assert_valid_path(sc, ref, (-0.5, 0.5), (0.5, 0.5))


def test_start_equals_goal_is_a_path_of_length_zero():
    sc = make([Circle((0.0, 0.0), 0.2)], (0.3, 0.1), (0.3, 0.1))
    ref = shortest_path(sc)
    assert ref.found and ref.length_m == 0.0
    np.testing.assert_array_equal(ref.points(), [[0.3, 0.1], [0.3, 0.1]])


def test_points_validates_the_step():
    ref = shortest_path(make([], (0.0, 0.0), (0.5, 0.0)))
    with pytest.raises(ValueError):
        ref.points(0.0)
    assert len(ref.points(0.1)) == 6  # 0, 0.1, ..., 0.5


# ---- the paper's maps ----------------------------------------------------------------


def test_paper_circles_map():
    """Start (0.4, 0.7) is at d = sqrt(0.1) from the left centre (0.3, 0.4), in
    the direction phi = atan2(0.3, 0.1); its tangent point is at phi + alpha,
    alpha = arccos(0.2 / d), and the goal's is its mirror image in y = 0.4, so
    the arc sweeps 2 pi - 2 (phi + alpha) and the length is
    2 sqrt(d^2 - 0.2^2) + 0.2 (2 pi - 2 (phi + alpha))."""
    sc = scara.load_scenario("circles")
    ref = shortest_path(sc)
    assert abs(ref.length_m - 0.8924858515) <= 1e-9
    phi, alpha = math.atan2(0.3, 0.1), math.acos(0.2 / math.sqrt(0.1))
    assert abs(ref.length_m - (2 * math.sqrt(0.06) + 0.2 * (2 * math.pi - 2 * (phi + alpha)))) <= 1e-12
    # Around the LEFT circle: tangent, arc, tangent (the right route is out of reach).
    assert [type(p) for p in ref.pieces] == [Segment, Arc, Segment]
    assert ref.pieces[1].center == (0.3, 0.4)
    np.testing.assert_allclose(ref.waypoints(), [[0.4, 0.7], [0.19303, 0.56899], [0.19303, 0.23101], [0.4, 0.1]], atol=1e-5)
    t1 = (0.3 + 0.2 * math.cos(phi + alpha), 0.4 + 0.2 * math.sin(phi + alpha))
    np.testing.assert_allclose(ref.waypoints()[1], t1, atol=1e-12)
    np.testing.assert_allclose(ref.waypoints()[2], (t1[0], 0.8 - t1[1]), atol=1e-12)
    np.testing.assert_allclose(ref.waypoints()[1:3], [[0.193031, 0.568990], [0.193031, 0.231010]], atol=1e-6)
    assert_valid_path(sc, ref)


def test_paper_squares_map():
    sc = scara.load_scenario("squares")
    ref = shortest_path(sc)
    assert abs(ref.length_m - 0.8193327787) <= 1e-9
    assert all(isinstance(p, Segment) for p in ref.pieces)
    np.testing.assert_allclose(
        ref.waypoints(),
        [[0.2768, 0.781], [0.34841, 0.7], [0.366255, 0.45], [0.54671, 0.3], [0.672, 0.112]],
        rtol=0,
        atol=1e-6,
    )
    assert_valid_path(sc, ref)


def test_paper_circles_mirrored_base_takes_the_right_circle():
    """With the base moved to the mirror position (0.85, 0.4) the path goes around
    the right circle instead, with the same length: the reach decides the side."""
    sc = scara.load_scenario("circles")
    mirrored = dataclasses.replace(sc, arm=sc.arm.at((0.85, 0.4)))
    ref = shortest_path(mirrored)
    assert abs(ref.length_m - 0.8924858515) <= 1e-9
    np.testing.assert_allclose(ref.waypoints()[1], [0.8 - 0.19303062, 0.56898979], atol=1e-6)
    assert_valid_path(mirrored, ref)


# ---- the exact arc tests against dense sampling --------------------------------------


def floats(lo, hi):
    """Finite floats in [lo, hi], without subnormals (5e-324 m is not a length we plan with)."""
    return st.floats(lo, hi, allow_subnormal=False)


arcs = st.builds(
    Arc,
    center=st.tuples(floats(-1, 1), floats(-1, 1)),
    radius=floats(0.01, 1.0),
    theta0_rad=floats(-7, 7),
    sweep_rad=floats(-2 * math.pi, 2 * math.pi),
)
points = st.tuples(floats(-2, 2), floats(-2, 2))


def _dense(arc: Arc):
    """Samples of the arc and the largest arc-length gap between a point of the arc and the nearest sample."""
    n = 20000
    return arc.point_at(arc.theta0_rad + arc.sweep_rad * np.linspace(0, 1, n + 1)), 0.5 * arc.length_m / n + 1e-12


@settings(max_examples=60, deadline=None)
@given(arcs, points)
def test_arc_distances_match_sampling(arc, q):
    pts, gap = _dense(arc)
    dist = np.hypot(pts[:, 0] - q[0], pts[:, 1] - q[1])
    lo, hi = arc_min_distance(arc, q), arc_max_distance(arc, q)
    assert dist.min() - gap <= lo <= dist.min() + 1e-12
    assert dist.max() - 1e-12 <= hi <= dist.max() + gap
    ext = np.array(arc_extent(arc))
    sampled = np.array([pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max()])
    assert np.all(np.abs(ext - sampled) <= gap)


@settings(max_examples=60, deadline=None)
@given(
    arcs,
    st.tuples(floats(-1, 1), floats(-1, 1)),
    st.tuples(floats(0.01, 1.0), floats(0.01, 1.0)),
    floats(0, 90),
)
def test_arc_enters_polygon_matches_sampling(arc, center, size, rot):
    poly = Rectangle(center, size, rot).polygon
    pts, gap = _dense(arc)
    sd = poly.signed_distance(pts)
    hit = arc_enters_polygon(arc, poly)
    if sd.min() < -1e-6:
        assert hit
    if sd.min() > gap:
        assert not hit


def test_arc_enters_polygon_between_ends_and_midpoint():
    """The arc enters the square only near angle 0.5 rad, away from its ends
    (+-1 rad) and its midpoint (0 rad); a concave C-shape is handled too."""
    arc = Arc((0.0, 0.0), 1.0, -1.0, 2.0)
    square = Rectangle((math.cos(0.5), math.sin(0.5)), (0.05, 0.05)).polygon
    assert arc_enters_polygon(arc, square)
    assert not arc_enters_polygon(arc, Rectangle((math.cos(1.5), math.sin(1.5)), (0.05, 0.05)).polygon)
    # A concave C-shape open to the left: its notch |y| < 0.5 holds the arc's part near
    # angle 0, its upper arm (y in [0.5, 0.6]) crosses the circle at angles 0.52-0.64 rad.
    c_shape = Polygon(((0.5, -0.6), (2.0, -0.6), (2.0, 0.6), (0.5, 0.6), (0.5, 0.5), (1.5, 0.5), (1.5, -0.5), (0.5, -0.5)))
    assert not arc_enters_polygon(Arc((0.0, 0.0), 1.0, -0.4, 0.8), c_shape)
    assert arc_enters_polygon(Arc((0.0, 0.0), 1.0, -0.4, 1.8), c_shape)  # ends and midpoint (0.5 rad) outside
    assert arc_enters_polygon(Arc((0.0, 0.0), 1.0, 1.4, -1.8), c_shape)  # the same arc, clockwise


def test_arc_is_free_checks_reach_bounds_and_other_obstacles():
    sc = scara.load_scenario("circles")
    left, right = sc.obstacles
    top_left = Arc(left.center, left.radius, math.pi / 2, math.pi)  # the left half of the left circle
    assert arc_is_free(top_left, sc, own_obstacle=0)
    through_right = Arc(left.center, left.radius, -math.pi / 4, math.pi / 2)
    assert not arc_is_free(through_right, sc, own_obstacle=0)
    right_half = Arc(right.center, right.radius, -math.pi / 2, math.pi)
    assert not arc_is_free(right_half, sc, own_obstacle=1)  # (0.7, 0.4) is 0.75 m from the base
    mirrored = dataclasses.replace(sc, arm=sc.arm.at((0.85, 0.4)))
    assert arc_is_free(right_half, mirrored, own_obstacle=1)
    tight = dataclasses.replace(sc, bounds=Bounds(0.15, 0.8, 0.0, 0.8))
    assert not arc_is_free(top_left, tight, own_obstacle=0)  # reaches x = 0.1 < 0.15


# ---- random maps against a brute-force grid ------------------------------------------

UNIT = Bounds(0.0, 1.0, 0.0, 1.0)
OFFSETS = [(1, 0), (0, 1), (1, 1), (1, -1), (1, 2), (2, 1), (1, -2), (2, -1)]  # 16-connectivity, one way


def grid_shortest(sc: Scenario, n: int = 33) -> float:
    """Shortest path on an n x n grid over the box with 16-connected edges and
    start/goal linked to grid points within 2.5 cells, every edge checked
    exactly with segments_free. It is a collision-free path, so it can never
    be shorter than the true shortest path."""
    b = sc.bounds
    gx, gy = np.meshgrid(np.linspace(b.xmin, b.xmax, n), np.linspace(b.ymin, b.ymax, n), indexing="ij")
    pts = np.concatenate([[sc.start, sc.goal], np.stack([gx.ravel(), gy.ravel()], axis=1)])
    ii, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    pairs = [np.array([[0, 1]])]
    for di, dj in OFFSETS:
        ok = (ii + di < n) & (jj + dj >= 0) & (jj + dj < n)
        pairs.append(np.stack([2 + ii[ok] * n + jj[ok], 2 + (ii[ok] + di) * n + jj[ok] + dj], axis=1))
    h = (b.xmax - b.xmin) / (n - 1)
    for k in (0, 1):
        near = np.flatnonzero(np.linalg.norm(pts[2:] - pts[k], axis=1) <= 2.5 * h) + 2
        pairs.append(np.stack([np.full(len(near), k), near], axis=1))
    e = np.concatenate(pairs)
    free_node = sc.is_free(pts)
    e = e[free_node[e[:, 0]] & free_node[e[:, 1]]]
    e = e[segments_free(pts[e[:, 0]], pts[e[:, 1]], sc.obstacles, sc.arm)]
    w = np.linalg.norm(pts[e[:, 0]] - pts[e[:, 1]], axis=1)
    graph = scipy.sparse.coo_matrix((w + 1e-300, (e[:, 0], e[:, 1])), shape=(len(pts), len(pts))).tocsr()
    return float(scipy.sparse.csgraph.dijkstra(graph, directed=False, indices=0)[1])


unit = st.integers(0, 10**6).map(lambda k: k / 1e6)  # start and goal on a 1 um grid [m]


@st.composite
def random_maps(draw):
    """1-4 circles and (rotated) rectangles, overlapping or not, in the unit box;
    their centres lie near the straight line from start to goal, so that most
    maps force a detour. Half the maps place the base in the map, so that the
    inner reach disc (0.03-0.15 m) and the outer reach circle (0.7-1.3 m) matter."""
    start, goal = np.array([draw(unit), draw(unit)]), np.array([draw(unit), draw(unit)])
    along = goal - start
    across = np.array([-along[1], along[0]]) / max(float(np.linalg.norm(along)), 1e-9)
    obstacles = []
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["circle", "rectangle", "rotated"]))
        center = start + draw(floats(0.2, 0.8)) * along + draw(floats(-0.15, 0.15)) * across
        center = tuple(np.clip(center, 0.05, 0.95))
        if kind == "circle":
            obstacles.append(Circle(center, draw(floats(0.03, 0.25))))
        else:
            size = (draw(floats(0.03, 0.4)), draw(floats(0.03, 0.4)))
            obstacles.append(Rectangle(center, size, draw(floats(0.0, 90.0)) if kind == "rotated" else 0.0))
    if draw(st.booleans()):
        arm = dataclasses.replace(FAR_ARM, base_xy_m=(-3.0, 0.5))
    else:
        r_min, r_max = draw(floats(0.03, 0.15)), draw(floats(0.7, 1.3))
        base = (draw(floats(0.2, 0.8)), draw(floats(0.2, 0.8)))
        arm = dataclasses.replace(scara.PAPER_ARM, l1_m=(r_max + r_min) / 2, l2_m=(r_max - r_min) / 2, base_xy_m=base)
    sc = make(obstacles, tuple(start), tuple(goal), bounds=UNIT, arm=arm)
    assume(bool(np.all(sc.is_free(np.array([start, goal])))))
    return sc


@settings(max_examples=50, deadline=None)
@given(random_maps())
def test_random_maps_against_a_grid(sc):
    ref = shortest_path(sc)
    grid = grid_shortest(sc)
    if math.isfinite(grid):
        assert ref.found, "the grid found a free path but the reference did not"
        assert ref.length_m <= grid + 1e-9
    if ref.found:
        assert ref.length_m >= math.dist(sc.start, sc.goal) - 1e-12
        assert_valid_path(sc, ref)
    else:
        assert ref.length_m == math.inf and not math.isfinite(grid)
