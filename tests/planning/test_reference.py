"""The exact shortest-path reference (scara.planning.hand.reference): closed-form answers on
simple maps, the paper's two maps, freeness of every returned path, exact arc
tests against dense sampling, a brute-force grid comparison on random maps, and
the tangent-segment graph against an all-pairs graph (a test-only oracle
below): the same length on random maps, the same path to the bit on the
bundled maps; and 200 small circles in bounded memory, with a path that an
independent check finds free."""

import dataclasses
import math
import tracemalloc

import networkx as nx
import numpy as np
import pytest
import scipy.sparse
import scipy.sparse.csgraph
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import scara
from scara.world.generators import random_circles
from scara.geometry.arcs import ArcBatch, arcs_enter_polygon, arcs_extent, arcs_max_distance, arcs_min_distance
from scara.model.arm import REACH_TOL_M, is_reachable
from scara.geometry.segments import segments_free
from scara.geometry.obstacles import CONTACT_TOL_M, Circle, Polygon, Rectangle
from scara.planning.hand.reference import (
    Arc,
    ReferencePath,
    Segment,
    _nodes_free,
    _segments_free,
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
def random_arms(draw):
    """An arm far away (reach irrelevant), or one whose reach annulus (0.03-0.15 m to 0.7-1.3 m) cuts the map."""
    if draw(st.booleans()):
        return dataclasses.replace(FAR_ARM, base_xy_m=(-3.0, 0.5))
    r_min, r_max = draw(floats(0.03, 0.15)), draw(floats(0.7, 1.3))
    base = (draw(floats(0.2, 0.8)), draw(floats(0.2, 0.8)))
    return dataclasses.replace(scara.PAPER_ARM, l1_m=(r_max + r_min) / 2, l2_m=(r_max - r_min) / 2, base_xy_m=base)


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
    arm = draw(random_arms())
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


# ---- the all-pairs construction, kept as a brute-force oracle ------------------------
#
# A second construction of the reference, without the tangent-segment restriction: every
# node pair is a candidate straight edge, arcs join consecutive free nodes, and every arc
# is tested with scalar code, one obstacle at a time, in a Python loop. It needs
# memory quadratic in the number of nodes (quartic in the number of circles), so
# it only runs on small maps. Its arc tests are scalar, independent of the
# vectorised tests of scara.geometry.arcs that the package uses.


def oracle_arc_min_distance(arc: Arc, point) -> float:
    q = np.asarray(point, dtype=float)
    rel = q - np.asarray(arc.center)
    d = math.hypot(rel[0], rel[1])
    if d == 0.0:
        return arc.radius
    if arc.contains_angle(math.atan2(rel[1], rel[0])):
        return abs(d - arc.radius)
    return float(min(np.linalg.norm(arc.start - q), np.linalg.norm(arc.end - q)))


def oracle_arc_max_distance(arc: Arc, point) -> float:
    q = np.asarray(point, dtype=float)
    rel = q - np.asarray(arc.center)
    d = math.hypot(rel[0], rel[1])
    if d == 0.0:
        return arc.radius
    if arc.contains_angle(math.atan2(rel[1], rel[0]) + math.pi):
        return d + arc.radius
    return float(max(np.linalg.norm(arc.start - q), np.linalg.norm(arc.end - q)))


def oracle_arc_extent(arc: Arc):
    ends = np.array([arc.start, arc.end])
    (cx, cy), r = arc.center, arc.radius
    xmax = cx + r if arc.contains_angle(0.0) else ends[:, 0].max()
    ymax = cy + r if arc.contains_angle(0.5 * math.pi) else ends[:, 1].max()
    xmin = cx - r if arc.contains_angle(math.pi) else ends[:, 0].min()
    ymin = cy - r if arc.contains_angle(1.5 * math.pi) else ends[:, 1].min()
    return float(xmin), float(xmax), float(ymin), float(ymax)


def oracle_arc_enters_polygon(arc: Arc, polygon: Polygon, tol: float = CONTACT_TOL_M) -> bool:
    lo, span = arc.ccw_range
    v = polygon.array
    e = np.roll(v, -1, axis=0) - v
    f = v - np.asarray(arc.center)
    a = np.einsum("ij,ij->i", e, e)
    b = 2.0 * np.einsum("ij,ij->i", e, f)
    c = np.einsum("ij,ij->i", f, f) - arc.radius**2
    disc = b * b - 4.0 * a * c
    real = disc >= 0
    root = np.sqrt(np.where(real, disc, 0.0))
    u = np.concatenate([(-b - root) / (2 * a), (-b + root) / (2 * a)])
    on_edge = np.concatenate([real, real]) & (u >= -1e-12) & (u <= 1 + 1e-12)
    pts = np.concatenate([v, v])[on_edge] + u[on_edge, None] * np.concatenate([e, e])[on_edge]
    rel = pts - np.asarray(arc.center)
    inward = np.stack([-e[:, 1], e[:, 0]], axis=1)
    angles = np.concatenate(
        [np.arctan2(rel[:, 1], rel[:, 0]), np.arctan2(f[:, 1], f[:, 0]), np.arctan2(inward[:, 1], inward[:, 0])]
    )
    offsets = np.mod(angles - lo, 2 * math.pi)
    cuts = np.sort(np.concatenate([[0.0, span], offsets[offsets <= span]]))
    test = np.concatenate([cuts, 0.5 * (cuts[1:] + cuts[:-1])])
    return bool(np.any(polygon.signed_distance(arc.point_at(lo + test)) < -tol))


def oracle_arc_is_free(arc: Arc, sc: Scenario, own_obstacle=None, on_inner_disc=False) -> bool:
    for i, ob in enumerate(sc.obstacles):
        if i == own_obstacle:
            continue
        if any(oracle_arc_min_distance(arc, center) < radius - CONTACT_TOL_M for center, radius in ob.discs):
            return False
        if len(ob.corners) and oracle_arc_enters_polygon(arc, ob.as_polygon()):
            return False
    arm = sc.arm
    if not on_inner_disc and arm.r_min_m > 0 and oracle_arc_min_distance(arc, arm.base_xy_m) < arm.r_min_m - REACH_TOL_M:
        return False
    if oracle_arc_max_distance(arc, arm.base_xy_m) > arm.r_max_m + REACH_TOL_M:
        return False
    xmin, xmax, ymin, ymax = oracle_arc_extent(arc)
    b, tol = sc.bounds, 1e-12
    return xmin >= b.xmin - tol and xmax <= b.xmax + tol and ymin >= b.ymin - tol and ymax <= b.ymax + tol


def _oracle_tangents(p, center, radius):
    dx, dy = p[0] - center[0], p[1] - center[1]
    d = math.hypot(dx, dy)
    if d <= radius + 1e-9:
        return []
    phi, alpha = math.atan2(dy, dx), math.acos(radius / d)
    return [phi - alpha, phi + alpha]


def _oracle_bitangents(c1, r1, c2, r2):
    dx, dy = c2[0] - c1[0], c2[1] - c1[1]
    dist, beta = math.hypot(dx, dy), math.atan2(dy, dx)
    out = []
    if dist > abs(r1 - r2):
        a = math.acos((r1 - r2) / dist)
        out += [(beta + a, beta + a), (beta - a, beta - a)]
    if dist >= r1 + r2:
        a = math.acos(min(1.0, (r1 + r2) / dist))
        out += [(beta + a, beta + a + math.pi), (beta - a, beta - a + math.pi)]
    return out


def oracle_shortest_path(sc: Scenario) -> ReferencePath:
    """The all-pairs reference: all node pairs as candidate segments, networkx Dijkstra."""
    start, goal = tuple(map(float, sc.start)), tuple(map(float, sc.goal))
    if not np.all(sc.is_free(np.array([start, goal]))):
        return ReferencePath(False, math.inf, ())
    discs = [(center, radius, i) for i, ob in enumerate(sc.obstacles) for center, radius in ob.discs]
    if sc.arm.r_min_m > 0:
        discs.append((sc.arm.base_xy_m, sc.arm.r_min_m, None))
    xy, on_disc = [], [[] for _ in discs]

    def add_on_disc(k, theta):
        (cx, cy), r, _ = discs[k]
        xy.append((cx + r * math.cos(theta), cy + r * math.sin(theta)))
        on_disc[k].append((len(xy) - 1, theta))

    base_points = [start, goal]
    for ob in sc.obstacles:
        verts = ob.corners
        if len(verts):
            base_points += [tuple(map(float, v)) for v in verts[sc.is_free(verts)]]
    xy += base_points
    for node, p in enumerate(base_points):
        for k, (c, r, _) in enumerate(discs):
            dx, dy = p[0] - c[0], p[1] - c[1]
            if abs(math.hypot(dx, dy) - r) <= 1e-9:
                on_disc[k].append((node, math.atan2(dy, dx)))
            for theta in _oracle_tangents(p, c, r):
                add_on_disc(k, theta)
    for i in range(len(discs)):
        for j in range(i + 1, len(discs)):
            for th_i, th_j in _oracle_bitangents(discs[i][0], discs[i][1], discs[j][0], discs[j][1]):
                add_on_disc(i, th_i)
                add_on_disc(j, th_j)
    xy_all = np.array(xy)
    keep = sc.is_free(xy_all)
    keep[:2] = True
    new_index = np.cumsum(keep) - 1
    pts = xy_all[keep]

    graph = nx.Graph()
    graph.add_nodes_from(range(len(pts)))

    def add_edge(u, v, piece):
        if graph.has_edge(u, v) and graph[u][v]["weight"] <= piece.length_m:
            return
        graph.add_edge(u, v, weight=piece.length_m, piece=piece, tail=u)

    i, j = np.triu_indices(len(pts), 1)
    free = segments_free(pts[i], pts[j], sc.obstacles, sc.arm)
    for u, v in zip(i[free].tolist(), j[free].tolist()):
        add_edge(u, v, Segment(pts[u], pts[v]))
    for k, (c, r, own) in enumerate(discs):
        members = sorted((float(np.mod(th, 2 * math.pi)), int(new_index[n])) for n, th in on_disc[k] if keep[n])
        if len(members) < 2:
            continue
        for (th_a, a), (th_b, b) in zip(members, members[1:] + members[:1]):
            arc = Arc(c, r, th_a, np.mod(th_b - th_a, 2 * math.pi))
            if a != b and oracle_arc_is_free(arc, sc, own_obstacle=own, on_inner_disc=own is None):
                add_edge(a, b, arc)
    try:
        _, route = nx.single_source_dijkstra(graph, 0, 1, weight="weight")
    except nx.NetworkXNoPath:
        return ReferencePath(False, math.inf, ())
    pieces = []
    for u, v in zip(route[:-1], route[1:]):
        data = graph[u][v]
        pieces.append(data["piece"] if data["tail"] == u else data["piece"].reversed())
    kept = [p for p in pieces if p.length_m > 1e-12] or pieces[:1]
    out = []
    for piece in kept:
        prev = out[-1] if out else None
        if isinstance(piece, Arc) and isinstance(prev, Arc) and (prev.center, prev.radius) == (piece.center, piece.radius) \
                and (prev.sweep_rad > 0) == (piece.sweep_rad > 0):
            out[-1] = Arc(prev.center, prev.radius, prev.theta0_rad, prev.sweep_rad + piece.sweep_rad)
        else:
            out.append(piece)
    return ReferencePath(True, float(math.fsum(p.length_m for p in out)), tuple(out))


# ---- the tangent-segment graph against the all-pairs oracle -------------------------

HUGE_ARM = scara.Arm(l1_m=100.0, l2_m=99.0, base_xy_m=(-10.0, -10.0))  # reaches 1 m to 199 m: the whole map
MOVED_BASES = [(0.0, 0.0), (0.4, 0.4), (0.4, 0.0), (0.0, 0.4), (0.8, 0.4), (0.4, 0.8), (0.85, 0.4), (0.4744, 0.4465)]


def bundled_variants() -> dict[str, Scenario]:
    """The bundled maps as the notebooks and tests use them: our base, the
    bases of notebook 06 and the mirror base, the huge arm, and the circles
    shrunk to 0.1 m and 0.1001 m (notebook 06)."""
    out = {}
    for name in ("circles", "squares"):
        sc = scara.load_scenario(name)
        out[name] = sc
        for base in MOVED_BASES:
            out[f"{name} base {base}"] = dataclasses.replace(sc, arm=sc.arm.at(base))
        out[f"{name} huge arm"] = dataclasses.replace(sc, arm=HUGE_ARM)
    circles = out["circles"]
    for radius in (0.1, 0.1001):
        thin = dataclasses.replace(circles, obstacles=tuple(Circle(c.center, radius) for c in circles.obstacles))
        out[f"circles r {radius}"] = thin
        out[f"circles r {radius} huge arm"] = dataclasses.replace(thin, arm=HUGE_ARM)
    return out


BUNDLED = bundled_variants()


@pytest.mark.parametrize("key", list(BUNDLED))
def test_bundled_maps_give_the_all_pairs_path_to_the_bit(key):
    """The committed results depend on these numbers: the same length and the
    same pieces (every float of every piece) as the all-pairs graph. The
    circles map is symmetric, so its two optima differ only by rounding; with
    the base at (0.4, 0.4) the squares' path touches the inner reach disc where
    the tangents of two corners meet it (one point, two nodes a rounding apart)."""
    sc = BUNDLED[key]
    new, old = shortest_path(sc), oracle_shortest_path(sc)
    assert repr(new) == repr(old)
    if new.found:
        assert_valid_path(sc, new)


def test_the_bundled_variants_cover_found_and_not_found_and_both_optima():
    """Control for the test above: it sees paths around either circle, arcs on
    the inner reach disc, and queries without a path."""
    refs = {k: shortest_path(sc) for k, sc in BUNDLED.items()}
    assert sum(not r.found for r in refs.values()) >= 4
    circle_centres = {p.center for r in refs.values() for p in r.pieces if isinstance(p, Arc)}
    assert {(0.3, 0.4), (0.5, 0.4), (0.4, 0.4)} <= circle_centres


def _star(center, radius, ratio, k, turn):
    """A star-shaped (non-convex) polygon: 2 k vertices at increasing angles, alternately at ``radius`` and ``ratio * radius``."""
    angles = turn + np.pi * np.arange(2 * k) / k
    rho = np.where(np.arange(2 * k) % 2 == 0, radius, ratio * radius)
    return Polygon(tuple(map(tuple, np.asarray(center) + rho[:, None] * np.stack([np.cos(angles), np.sin(angles)], axis=1))))


def _convex(center, radius, k, turn, stretch):
    """A convex polygon: a regular k-gon, turned and stretched along x."""
    angles = turn + 2 * np.pi * np.arange(k) / k
    pts = np.stack([stretch * radius * np.cos(angles), radius * np.sin(angles)], axis=1)
    return Polygon(tuple(map(tuple, np.asarray(center) + pts)))


@st.composite
def oracle_maps(draw):
    """1-6 obstacles of every kind (circles, three times as often as each of
    rectangles, rotated rectangles, convex and non-convex polygons) near the
    line from start to goal, so that they overlap and force detours; start or goal on a circle in a third of
    the maps; the base in the map (inner and outer reach matter) in half."""
    start, goal = np.array([draw(unit), draw(unit)]), np.array([draw(unit), draw(unit)])
    along = goal - start
    across = np.array([-along[1], along[0]]) / max(float(np.linalg.norm(along)), 1e-9)
    obstacles = []
    for _ in range(draw(st.integers(1, 6))):
        kind = draw(st.sampled_from(["circle", "circle", "circle", "rectangle", "rotated", "convex", "star"]))
        center = start + draw(floats(0.15, 0.85)) * along + draw(floats(-0.15, 0.15)) * across
        center = tuple(np.clip(center, 0.05, 0.95))
        size = draw(floats(0.03, 0.25))
        if kind == "circle":
            obstacles.append(Circle(center, size))
        elif kind in ("rectangle", "rotated"):
            rot = draw(floats(0.0, 90.0)) if kind == "rotated" else 0.0
            obstacles.append(Rectangle(center, (2 * size, draw(floats(0.03, 0.4))), rot))
        elif kind == "convex":
            obstacles.append(_convex(center, size, draw(st.integers(3, 7)), draw(floats(0, 2 * math.pi)), draw(floats(0.5, 2.0))))
        else:
            obstacles.append(_star(center, size, draw(floats(0.3, 0.8)), draw(st.integers(3, 5)), draw(floats(0, 2 * math.pi))))
    on_circle = draw(st.sampled_from(["no", "no", "start", "goal"]))
    discs = [disc for ob in obstacles for disc in ob.discs]
    if on_circle != "no" and discs:
        center, radius = discs[draw(st.integers(0, len(discs) - 1))]
        t = draw(floats(0, 2 * math.pi))
        p = np.asarray(center) + radius * np.array([math.cos(t), math.sin(t)])
        if on_circle == "start":
            start = p
        else:
            goal = p
    arm = draw(random_arms())
    sc = make(obstacles, tuple(start), tuple(goal), bounds=UNIT, arm=arm)
    assume(bool(np.all(sc.is_free(np.array([start, goal])))))
    return sc


@settings(max_examples=150, deadline=None)
@given(oracle_maps())
def test_random_maps_have_the_all_pairs_length(sc):
    new, old = shortest_path(sc), oracle_shortest_path(sc)
    assert new.found == old.found
    if new.found:
        assert math.isclose(new.length_m, old.length_m, rel_tol=1e-12, abs_tol=1e-15)
        assert_valid_path(sc, new)


def test_the_oracle_maps_reach_what_they_claim():
    """Control: a start on a circle is a node of that circle (an arc starts
    right there), and the map kinds make paths through polygon corners and
    along arcs."""
    r = 0.2
    start = (0.5 + r * math.cos(2.0), 0.5 + r * math.sin(2.0))
    sc = make([Circle((0.5, 0.5), r), _star((0.75, 0.3), 0.1, 0.4, 4, 0.3)], start, (0.75, 0.75), bounds=UNIT,
              arm=dataclasses.replace(FAR_ARM, base_xy_m=(-3.0, 0.5)))
    new, old = shortest_path(sc), oracle_shortest_path(sc)
    assert isinstance(new.pieces[0], Arc) and new.pieces[0].center == (0.5, 0.5)
    assert math.isclose(new.length_m, old.length_m, rel_tol=1e-12)
    assert_valid_path(sc, new)


@pytest.mark.parametrize("seed", range(4))
def test_many_overlapping_circles_have_the_all_pairs_length(seed):
    """12 circles of 2.5-6 cm around the straight line (they overlap and block
    it): many discs, inner tangents between near ones, arcs cut by neighbours."""
    rng = np.random.default_rng(seed)
    sc = scara.load_scenario("circles")
    centres = np.stack([rng.uniform(0.25, 0.55, 12), rng.uniform(0.15, 0.65, 12)], axis=1)
    circles = [Circle(tuple(c), r) for c, r in zip(centres, rng.uniform(0.025, 0.06, 12))]
    ends = np.array([sc.start, sc.goal])
    sc = dataclasses.replace(sc, obstacles=tuple(c for c in circles if not np.any(c.contains(ends))))
    assert len(sc.obstacles) >= 10 and np.all(sc.is_free(ends))
    new, old = shortest_path(sc), oracle_shortest_path(sc)
    assert new.found and old.found
    assert math.isclose(new.length_m, old.length_m, rel_tol=1e-12)
    assert new.length_m > math.dist(sc.start, sc.goal) + 1e-3  # a real detour
    assert_valid_path(sc, new)


# ---- 200 circles of 8 mm ------------------------------------------------------------


@pytest.fixture(scope="module")
def two_hundred_circles():
    """200 random circles of radius 8 mm, solved once under tracemalloc: (scenario, path, peak bytes)."""
    sc = random_circles(200, seed=0, radius_m=0.008)
    was_tracing = tracemalloc.is_tracing()
    if not was_tracing:
        tracemalloc.start()
    tracemalloc.reset_peak()
    try:
        ref = shortest_path(sc)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        if not was_tracing:
            tracemalloc.stop()
    return sc, ref, peak


def test_200_circles_stay_under_1_gb(two_hundred_circles):
    """The all-pairs graph would index 4 x 10^9 node pairs here (65 GiB); the
    tangent segments need far less (no wall-clock bound: this machine's speed
    swings too much for one; timing belongs in a benchmark)."""
    sc, ref, peak = two_hundred_circles
    assert ref.found
    assert peak < 2**30, f"tracemalloc peak {peak / 2**20:.0f} MiB"


def test_200_circle_path_is_free_by_an_independent_check(two_hundred_circles):
    """Dense points along the path against every obstacle's signed distance,
    the reach annulus and the box; every straight piece against every circle
    by shapely's (GEOS) segment-point distance; and optimality against a
    checked grid path, which can only be longer."""
    sc, ref, _ = two_hundred_circles
    assert ref.found and any(isinstance(p, Arc) for p in ref.pieces)
    pts = ref.points(step_m=1e-4)
    assert np.min(sc.clearance(pts)) >= -CONTACT_TOL_M
    r = np.hypot(*(pts - np.asarray(sc.arm.base_xy_m)).T)
    assert r.min() >= sc.arm.r_min_m - REACH_TOL_M and r.max() <= sc.arm.r_max_m + REACH_TOL_M
    b = sc.bounds
    assert np.all((pts >= [b.xmin, b.ymin]) & (pts <= [b.xmax, b.ymax]))
    centres = shapely.points([ob.center for ob in sc.obstacles])
    radii = np.array([ob.radius for ob in sc.obstacles])
    for seg in (p for p in ref.pieces if isinstance(p, Segment)):
        assert np.all(shapely.distance(shapely.LineString([seg.p, seg.q]), centres) >= radii - CONTACT_TOL_M)
    grid = grid_shortest(sc, n=81)
    assert math.isfinite(grid) and math.dist(sc.start, sc.goal) < ref.length_m <= grid + 1e-9
    assert_valid_path(sc, ref)


# ---- the vectorised pieces against their references ---------------------------------


@settings(max_examples=60, deadline=None)
@given(st.lists(arcs, min_size=1, max_size=6), points)
def test_arc_batches_match_the_scalar_oracle(batch, q):
    """Each row of a batch gives what the scalar oracle gives for that arc alone."""
    b = ArcBatch.of(batch)
    lo, hi, ext = arcs_min_distance(b, q), arcs_max_distance(b, q), arcs_extent(b)
    for k, arc in enumerate(batch):
        assert abs(lo[k] - oracle_arc_min_distance(arc, q)) <= 1e-12
        assert abs(hi[k] - oracle_arc_max_distance(arc, q)) <= 1e-12
        np.testing.assert_allclose(ext[k], oracle_arc_extent(arc), rtol=0, atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.lists(arcs, min_size=1, max_size=6), st.tuples(floats(-1, 1), floats(-1, 1)), floats(0.05, 1.0),
       floats(0.3, 0.8), st.integers(3, 6), floats(0, 2 * math.pi))
def test_arc_batches_enter_a_star_as_sampling_says(batch, center, radius, ratio, k, turn):
    star = _star(center, radius, ratio, k, turn)
    hit = arcs_enter_polygon(ArcBatch.of(batch), star)
    for arc, h in zip(batch, hit):
        pts, gap = _dense(arc)
        sd = star.signed_distance(pts)
        if sd.min() < -1e-6:
            assert h
        if sd.min() > gap:
            assert not h


obstacle_lists = st.lists(
    st.one_of(
        st.builds(Circle, st.tuples(floats(-1, 1), floats(-1, 1)), floats(0.02, 0.5)),
        st.builds(Rectangle, st.tuples(floats(-1, 1), floats(-1, 1)), st.tuples(floats(0.02, 0.8), floats(0.02, 0.8)),
                  floats(0, 90)),
        st.builds(_star, st.tuples(floats(-1, 1), floats(-1, 1)), floats(0.05, 0.5), floats(0.3, 0.8), st.integers(3, 5),
                  floats(0, 2 * math.pi)),
        st.builds(_convex, st.tuples(floats(-1, 1), floats(-1, 1)), floats(0.05, 0.5), st.integers(3, 7),
                  floats(0, 2 * math.pi), floats(0.5, 2.0)),
    ),
    max_size=6,
)


@settings(max_examples=60, deadline=None)
@given(obstacle_lists, st.integers(0, 2**32 - 1))
def test_pruned_segment_and_node_tests_equal_the_full_ones(obstacles, seed):
    """The bounding-box and KD-tree pruning never changes an answer: the same
    masks as segments_free and Scenario.is_free on random segments and points,
    among them segments from the obstacles' own vertices and tangent-ish ones."""
    rng = np.random.default_rng(seed)
    sc = make(obstacles, (0.0, 0.0), (0.0, 0.0), arm=NEAR_ARM)
    corners = [v for ob in obstacles for v in ob.corners]
    pool = np.concatenate([rng.uniform(-1.1, 1.1, (300, 2)), np.array(corners).reshape(-1, 2)])
    a, b = pool[rng.integers(0, len(pool), 400)], pool[rng.integers(0, len(pool), 400)]
    np.testing.assert_array_equal(_segments_free(sc, a, b), segments_free(a, b, sc.obstacles, sc.arm))
    np.testing.assert_array_equal(_nodes_free(sc, pool), sc.is_free(pool))
